// Statistics across runs: mean, sample standard deviation, Student-t confidence intervals and
// paired comparisons on the same seeds (paper-spec.md "Metrics": mean, sd and a 95% CI across
// runs). The t distribution is Boost.Math's.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "endure/metrics/metric_info.hpp"

namespace endure {

/// Arithmetic mean; 0 for an empty sample.
double mean(std::span<const double> xs);

/// Sample standard deviation (n - 1 denominator); 0 for fewer than two values.
double sample_sd(std::span<const double> xs);

/// P(T <= t) for Student's t with `df` > 0 degrees of freedom.
double student_t_cdf(double t, double df);

/// The t with P(T <= t) = p, for p in (0, 1) and df > 0. Throws std::invalid_argument otherwise.
double student_t_quantile(double p, double df);

/// Mean, sd and the two-sided Student-t confidence interval of the mean of one sample.
struct Estimate {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;
  double ci_low = 0.0;   ///< equal to mean when n < 2 (no interval can be given)
  double ci_high = 0.0;  ///< equal to mean when n < 2
  bool clipped = false;  ///< a bound was moved back into the metric's range (clipped_to)
};

/// The estimate of `xs` at confidence `level` (0.95: a 95% interval). NaN values (metrics that
/// do not apply to a run) are left out; `n` counts the values used.
Estimate estimate(std::span<const double> xs, double level = 0.95);

/// `e` with its interval clipped to `range` (a t interval is symmetric and can leave it: alive
/// robots [-1.9, 10.9] of 5); `clipped` says whether a bound moved. The mean and sd stay.
Estimate clipped_to(Estimate e, MetricRange range);

/// A number in fixed notation with `decimals` decimals ("n/a" for NaN, no "-0.0").
std::string format_fixed(double value, int decimals);

/// "mean ± sd [low, high]" in fixed notation; "mean (n = 1)" with one value, "n/a" with none; a
/// clipped interval is marked with a trailing '*'.
std::string format_estimate(const Estimate& e, int decimals);

/// Below this many values a table warns that its intervals are rough.
inline constexpr std::size_t kFewValues = 5;

/// A paired comparison a - b over the same seeds: the mean difference, its CI and the paired
/// t statistic (mean / (sd / sqrt(n)); +-infinity when every difference is equal and non-zero).
struct PairedComparison {
  std::size_t n = 0;
  double mean_diff = 0.0;
  double sd_diff = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
  double t_stat = 0.0;
};

/// Compares a[i] with b[i] (same seed i), leaving out pairs where either is NaN. Throws
/// std::invalid_argument if sizes differ.
PairedComparison paired_compare(std::span<const double> a, std::span<const double> b,
                                double level = 0.95);

/// The direction a claim expects of a - b.
enum class Direction { kGreater, kLess };

/// Whether a paper claim holds in our runs: its CI lies wholly on the claimed side
/// (reproduces), wholly on the other side (does not), or straddles zero (inconclusive).
enum class Verdict { kReproduces, kDoesNot, kInconclusive };

/// The verdict of `c` for a claim that a - b goes in `expected` direction.
Verdict judge(const PairedComparison& c, Direction expected);

/// "reproduces", "does not" or "inconclusive".
std::string_view to_string(Verdict v);

}  // namespace endure
