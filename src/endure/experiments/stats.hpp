// Statistics across runs: mean, sample standard deviation, Student-t confidence intervals and
// paired comparisons on the same seeds (paper-spec.md "Metrics": mean, sd and a 95% CI across
// runs). The t quantile is computed here (inverse of the regularized incomplete beta), not looked
// up.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace endure {

/// Arithmetic mean; 0 for an empty sample.
double mean(std::span<const double> xs);

/// Sample standard deviation (n - 1 denominator); 0 for fewer than two values.
double sample_sd(std::span<const double> xs);

/// Regularized incomplete beta I_x(a, b) for a, b > 0 and x in [0, 1] (continued fraction).
double regularized_incomplete_beta(double a, double b, double x);

/// P(T <= t) for Student's t with `df` > 0 degrees of freedom.
double student_t_cdf(double t, double df);

/// The t with P(T <= t) = p, for p in (0, 1) and df > 0 (bisection on student_t_cdf, ~1e-12).
double student_t_quantile(double p, double df);

/// Mean, sd and the two-sided Student-t confidence interval of the mean of one sample.
struct Estimate {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;
  double ci_low = 0.0;   ///< equal to mean when n < 2 (no interval can be given)
  double ci_high = 0.0;  ///< equal to mean when n < 2
};

/// The estimate of `xs` at confidence `level` (0.95: a 95% interval).
Estimate estimate(std::span<const double> xs, double level = 0.95);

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

/// Compares a[i] with b[i] (same seed i). Throws std::invalid_argument if sizes differ.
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
