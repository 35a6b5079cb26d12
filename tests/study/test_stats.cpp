// The study's statistics against closed forms, published tables and Monte
// Carlo coverage (src/sandfish/study/stats.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sandfish/study/stats.hpp"

using namespace sandfish::study;

TEST(StudyStats, IncompleteBetaClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(incomplete_beta(1, 1, x), x, 1e-14);                           // uniform
    EXPECT_NEAR(incomplete_beta(3, 1, x), std::pow(x, 3), 1e-14);              // x^a
    EXPECT_NEAR(incomplete_beta(1, 2.5, x), 1 - std::pow(1 - x, 2.5), 1e-14);  // 1 - (1-x)^b
  }
  // I_x(a, b) = 1 - I_{1-x}(b, a).
  EXPECT_NEAR(incomplete_beta(2.5, 4, 0.3), 1 - incomplete_beta(4, 2.5, 0.7), 1e-14);
}

TEST(StudyStats, StudentTAgainstTables) {
  // Two-sided 95 % critical values t_{0.975, df} (e.g. Abramowitz & Stegun
  // table 26.10; NIST/SEMATECH e-Handbook 1.3.6.7.2).
  const std::pair<double, double> table[] = {{1, 12.7062047}, {2, 4.3026527},  {3, 3.1824463},
                                             {4, 2.7764451},  {7, 2.3646243},  {10, 2.2281389},
                                             {30, 2.0422725}, {100, 1.9839715}};
  for (auto [df, t] : table) EXPECT_NEAR(student_t_quantile(0.975, df), t, 1e-6) << "df " << df;
  // df = 1 is the Cauchy distribution: F(t) = 1/2 + atan(t)/pi.
  for (double t : {-3.0, -0.5, 0.0, 0.8, 10.0})
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-13);
  // df = 2: F(t) = 1/2 + t / (2 sqrt(2 + t^2)).
  for (double t : {-2.0, 0.3, 4.0})
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-13);
  // The 99.5 % point of df 5 (4.0321430) and a non-integer df from Welch.
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.0321430, 1e-6);
  EXPECT_NEAR(student_t_cdf(student_t_quantile(0.9, 3.7), 3.7), 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 3), -student_t_quantile(0.975, 3));
}

TEST(StudyStats, EstimateOfKnownSample) {
  const Estimate e = estimate({1, 2, 3, 4});
  EXPECT_EQ(e.n, 4);
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_NEAR(e.sd, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(e.se, std::sqrt(5.0 / 3.0) / 2, 1e-15);
  EXPECT_NEAR(e.half_width(), 3.1824463 * std::sqrt(5.0 / 3.0) / 2, 1e-6);
  const Estimate one = estimate({7});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.lo, 7);
  EXPECT_EQ(one.hi, 7);
}

// The interval holds the true mean in 95 % of samples: 20,000 samples of 3
// normal values (the binomial standard error of the rate is 0.0015).
TEST(StudyStats, IntervalCoverageMonteCarlo) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(1.5, 0.3);
  int hit = 0;
  const int trials = 20000;
  for (int i = 0; i < trials; ++i) {
    const Estimate e = estimate({g(rng), g(rng), g(rng)});
    hit += e.lo <= 1.5 && 1.5 <= e.hi;
  }
  EXPECT_NEAR(hit / double(trials), 0.95, 0.006);
}

// Welch's interval for a difference of means with unequal variances and
// sizes covers the true difference in about 95 % of samples (the
// Satterthwaite approximation keeps it within a point of 95 % here).
TEST(StudyStats, WelchCoverageMonteCarlo) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> ga(2.0, 0.1), gb(1.7, 0.4);
  int hit = 0;
  const int trials = 20000;
  for (int i = 0; i < trials; ++i) {
    std::vector<double> a, b;
    for (int k = 0; k < 4; ++k) a.push_back(ga(rng));
    for (int k = 0; k < 6; ++k) b.push_back(gb(rng));
    const Difference d = welch(a, b);
    ASSERT_TRUE(d.defined);
    EXPECT_GE(d.df, 3.0 - 1e-12);  // between min(n) - 1 and n_a + n_b - 2
    EXPECT_LE(d.df, 8.0 + 1e-12);
    hit += d.lo <= 0.3 && 0.3 <= d.hi;
  }
  EXPECT_NEAR(hit / double(trials), 0.95, 0.01);
}

TEST(StudyStats, WelchUndefinedWithoutSpread) {
  const Difference d = welch({1.0}, {2.0, 3.0});
  EXPECT_FALSE(d.defined);
  EXPECT_DOUBLE_EQ(d.diff, -1.5);
  EXPECT_DOUBLE_EQ(d.relative, -0.6);
}

TEST(StudyStats, PairedDifference) {
  // d = {1, 2, 3}: mean 2, sd 1, half width t_{0.975,2} / sqrt(3).
  const Difference d = paired_difference({3, 5, 8}, {2, 3, 5});
  EXPECT_TRUE(d.defined);
  EXPECT_DOUBLE_EQ(d.diff, 2);
  EXPECT_NEAR(d.hi - d.diff, 4.3026527 / std::sqrt(3.0), 1e-6);
  EXPECT_EQ(d.df, 2);
  EXPECT_NEAR(d.relative, 2 / (10.0 / 3), 1e-15);
}
