#include "sandfish/study/stats.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sandfish::study {

namespace {
// The continued fraction of I_x(a, b) (Numerical Recipes' betacf, modified
// Lentz): converges for x < (a + 1) / (a + b + 2).
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) return h;
  }
  return h;
}
}  // namespace

double incomplete_beta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0) || !(x <= 1))
    throw std::invalid_argument("incomplete_beta: needs a, b > 0 and 0 <= x <= 1");
  if (x == 0 || x == 1) return x;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(a, b, x) / a;
  return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: needs df > 0");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double x = df / (df + t * t);
  const double tail = 0.5 * incomplete_beta(0.5 * df, 0.5, x);  // P(T > |t|)
  return t > 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0) || !(p < 1)) throw std::invalid_argument("student_t_quantile: needs 0 < p < 1");
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, df);
  // Bracket, then bisect on the CDF (monotone); 200 halvings reach the
  // double's resolution from any bracket below 1e30.
  double lo = 0, hi = 1;
  while (student_t_cdf(hi, df) < p && hi < 1e30) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Estimate estimate(const std::vector<double>& x, double level) {
  Estimate e;
  e.n = static_cast<int>(x.size());
  if (x.empty()) {
    e.mean = e.lo = e.hi = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double s = 0;
  for (double v : x) s += v;
  e.mean = s / e.n;
  e.lo = e.hi = e.mean;
  if (e.n < 2) return e;
  double ss = 0;
  for (double v : x) ss += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(ss / (e.n - 1));
  e.se = e.sd / std::sqrt(static_cast<double>(e.n));
  const double t = student_t_quantile(0.5 + 0.5 * level, e.n - 1);
  e.lo = e.mean - t * e.se;
  e.hi = e.mean + t * e.se;
  return e;
}

Difference paired_difference(const std::vector<double>& a, const std::vector<double>& b,
                             double level) {
  if (a.size() != b.size()) throw std::invalid_argument("paired_difference: unequal lengths");
  std::vector<double> d(a.size());
  double mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    d[i] = a[i] - b[i];
    mb += b[i];
  }
  const Estimate e = estimate(d, level);
  Difference out;
  out.diff = e.mean;
  out.lo = e.lo;
  out.hi = e.hi;
  out.df = e.n - 1;
  mb = b.empty() ? 0 : mb / static_cast<double>(b.size());
  out.relative = mb != 0 ? e.mean / std::abs(mb) : 0;
  out.defined = e.n >= 2 && e.sd > 0;
  return out;
}

Difference welch(const std::vector<double>& a, const std::vector<double>& b, double level) {
  const Estimate ea = estimate(a, level), eb = estimate(b, level);
  Difference d;
  d.diff = ea.mean - eb.mean;
  d.relative = eb.mean != 0 ? d.diff / std::abs(eb.mean) : 0;
  d.lo = d.hi = d.diff;
  const double va = ea.se * ea.se, vb = eb.se * eb.se;
  if (ea.n < 2 || eb.n < 2 || va + vb == 0) return d;
  d.df = (va + vb) * (va + vb) / (va * va / (ea.n - 1) + vb * vb / (eb.n - 1));
  const double t = student_t_quantile(0.5 + 0.5 * level, d.df);
  const double h = t * std::sqrt(va + vb);
  d.lo = d.diff - h;
  d.hi = d.diff + h;
  d.defined = true;
  return d;
}

}  // namespace sandfish::study
