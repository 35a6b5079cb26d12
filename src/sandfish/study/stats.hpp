#pragma once
// Ensemble statistics of a study (docs/studies.md): the mean of n seeds with
// its standard deviation, standard error and a Student-t confidence interval,
// and Welch's interval for the difference of two means.
#include <vector>

namespace sandfish::study {

// The regularized incomplete beta function I_x(a, b) (continued fraction,
// Lentz's method), for x in [0, 1], a, b > 0.
double incomplete_beta(double a, double b, double x);
// The CDF of Student's t distribution with `df` > 0 degrees of freedom.
double student_t_cdf(double t, double df);
// The quantile: t with student_t_cdf(t, df) = p, for p in (0, 1).
double student_t_quantile(double p, double df);

struct Estimate {
  int n = 0;
  double mean = 0, sd = 0, se = 0;
  double lo = 0, hi = 0;  // the 95 % interval (mean +- t se); mean itself when n < 2
  double half_width() const { return 0.5 * (hi - lo); }
};
// The mean of `x` and its 95 % Student-t interval (n - 1 degrees of freedom).
Estimate estimate(const std::vector<double>& x, double level = 0.95);

struct Difference {
  double diff = 0;        // mean(a) - mean(b)
  double lo = 0, hi = 0;  // 95 % Welch interval
  double df = 0;          // Welch-Satterthwaite degrees of freedom
  double relative = 0;    // diff / |mean(b)| (0 when mean(b) is 0)
  bool defined = false;   // both sides have n >= 2 and some spread
};
// The interval of the mean of paired differences a[i] - b[i] (Student t,
// n - 1 degrees of freedom); a and b have one length.
Difference paired_difference(const std::vector<double>& a, const std::vector<double>& b,
                             double level = 0.95);
// Welch's interval for mean(a) - mean(b) (unequal variances).
Difference welch(const std::vector<double>& a, const std::vector<double>& b, double level = 0.95);

}  // namespace sandfish::study
