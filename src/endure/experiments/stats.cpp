// The Student-t distribution is Boost.Math's; this file adds the sample statistics around it.
#include "endure/experiments/stats.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <boost/math/distributions/students_t.hpp>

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

double student_t_cdf(double t, double df) {
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::students_t_distribution<double>(df), t);
}

double student_t_quantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0) || !(df > 0.0))
    throw std::invalid_argument("student_t_quantile: p must be in (0, 1) and df > 0");
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), p);
}

Estimate estimate(std::span<const double> all, double level) {
  std::vector<double> xs;
  xs.reserve(all.size());
  for (double x : all)
    if (!std::isnan(x)) xs.push_back(x);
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

Estimate clipped_to(Estimate e, MetricRange range) {
  if (e.n < 2) return e;
  if (e.ci_low < range.lo) {
    e.ci_low = range.lo;
    e.clipped = true;
  }
  if (e.ci_high > range.hi) {
    e.ci_high = range.hi;
    e.clipped = true;
  }
  return e;
}

std::string format_fixed(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::string text = fmt::format("{:.{}f}", value, decimals);
  // Rounding a small negative number gives "-0.0"; it reads as a sign that is not there.
  if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
  return text;
}

std::string format_estimate(const Estimate& e, int decimals) {
  if (e.n == 0) return "n/a";
  if (e.n == 1) return format_fixed(e.mean, decimals) + " (n = 1)";
  return fmt::format("{} ± {} [{}, {}]{}", format_fixed(e.mean, decimals),
                     format_fixed(e.sd, decimals), format_fixed(e.ci_low, decimals),
                     format_fixed(e.ci_high, decimals), e.clipped ? "*" : "");
}

PairedComparison paired_compare(std::span<const double> a, std::span<const double> b,
                                double level) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired_compare: samples differ in size (not the same seeds)");
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!std::isnan(a[i]) && !std::isnan(b[i])) d.push_back(a[i] - b[i]);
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
