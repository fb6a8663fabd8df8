// Student-t via the regularized incomplete beta (Numerical Recipes' continued fraction, evaluated
// with the modified Lentz method); the quantile inverts the CDF by bisection, which is slow by
// numerical standards (about 100 CDF calls) but needs no tuning and is exact to double precision.
#include "endure/experiments/stats.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace endure {

double mean(std::span<const double> xs) {
  if (xs.empty()) return 0.0;
  double sum = 0.0;
  for (double x : xs) sum += x;
  return sum / static_cast<double>(xs.size());
}

double sample_sd(std::span<const double> xs) {
  if (xs.size() < 2) return 0.0;
  const double m = mean(xs);
  double ss = 0.0;
  for (double x : xs) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(xs.size() - 1));
}

namespace {

// Continued fraction for I_x(a, b); converges fast for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double md = m;
    const double m2 = 2.0 * md;
    double aa = md * (b - md) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + md) * (qab + md) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // Use the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where the fraction converges faster.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double df) {
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double x = df / (df + t * t);
  const double tail = 0.5 * regularized_incomplete_beta(0.5 * df, 0.5, x);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0) || !(df > 0.0))
    throw std::invalid_argument("student_t_quantile: p must be in (0, 1) and df > 0");
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, df);
  // Bracket [0, hi] with the CDF rising through p, then halve until the bracket stops shrinking.
  double lo = 0.0;
  double hi = 1.0;
  while (student_t_cdf(hi, df) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int k = 0; k < 400; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (student_t_cdf(mid, df) < p)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

Estimate estimate(std::span<const double> xs, double level) {
  Estimate e;
  e.n = xs.size();
  e.mean = mean(xs);
  e.sd = sample_sd(xs);
  e.ci_low = e.mean;
  e.ci_high = e.mean;
  if (e.n >= 2) {
    const double df = static_cast<double>(e.n - 1);
    const double half =
        student_t_quantile(0.5 + 0.5 * level, df) * e.sd / std::sqrt(static_cast<double>(e.n));
    e.ci_low = e.mean - half;
    e.ci_high = e.mean + half;
  }
  return e;
}

PairedComparison paired_compare(std::span<const double> a, std::span<const double> b,
                                double level) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired_compare: samples differ in size (not the same seeds)");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Estimate e = estimate(d, level);
  PairedComparison c;
  c.n = e.n;
  c.mean_diff = e.mean;
  c.sd_diff = e.sd;
  c.ci_low = e.ci_low;
  c.ci_high = e.ci_high;
  if (e.n >= 2) {
    const double se = e.sd / std::sqrt(static_cast<double>(e.n));
    if (se > 0.0)
      c.t_stat = e.mean / se;
    else if (e.mean != 0.0)
      c.t_stat = std::copysign(std::numeric_limits<double>::infinity(), e.mean);
  }
  return c;
}

Verdict judge(const PairedComparison& c, Direction expected) {
  // With fewer than two pairs there is no interval, so no claim can be decided.
  if (c.n < 2) return Verdict::kInconclusive;
  const bool above = c.ci_low > 0.0;
  const bool below = c.ci_high < 0.0;
  if (expected == Direction::kGreater)
    return above ? Verdict::kReproduces : below ? Verdict::kDoesNot : Verdict::kInconclusive;
  return below ? Verdict::kReproduces : above ? Verdict::kDoesNot : Verdict::kInconclusive;
}

std::string_view to_string(Verdict v) {
  switch (v) {
    case Verdict::kReproduces:
      return "reproduces";
    case Verdict::kDoesNot:
      return "does not";
    case Verdict::kInconclusive:
      return "inconclusive";
  }
  return "inconclusive";
}

}  // namespace endure
