#include "endure/experiments/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace endure {
namespace {

TEST(StudentT, QuantileMatchesPublishedTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.30265273, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.22813885, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 29), 2.04522964, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 100), 1.98397152, 1e-6);
  // Other levels and a large df, where t approaches the normal 1.959964.
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.03214298, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.95, 20), 1.72471824, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 1000), 1.96233908, 1e-6);
}

TEST(StudentT, QuantileIsSymmetricAndInvertsTheCdf) {
  for (double df : {1.0, 3.0, 7.5, 29.0, 400.0}) {
    for (double p : {0.6, 0.9, 0.975, 0.999}) {
      const double t = student_t_quantile(p, df);
      EXPECT_NEAR(student_t_cdf(t, df), p, 1e-12) << "df " << df << " p " << p;
      EXPECT_NEAR(student_t_quantile(1.0 - p, df), -t, 1e-9);
    }
  }
  EXPECT_EQ(student_t_quantile(0.5, 4), 0.0);
  EXPECT_THROW(student_t_quantile(1.0, 4), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.9, 0), std::invalid_argument);
}

TEST(Estimate, MeanSdAndConfidenceInterval) {
  const std::vector<double> xs{1, 2, 3, 4, 5};
  const Estimate e = estimate(xs);
  EXPECT_EQ(e.n, 5u);
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  EXPECT_NEAR(e.sd, 1.58113883, 1e-8);
  // t(0.975, 4) = 2.77644511; half width = t * sd / sqrt(5).
  EXPECT_NEAR(e.ci_high - e.mean, 2.77644511 * 1.58113883 / std::sqrt(5.0), 1e-7);
  EXPECT_NEAR(e.mean - e.ci_low, e.ci_high - e.mean, 1e-12);
}

TEST(Estimate, NullsAreLeftOutAndCounted) {
  const std::vector<double> xs{1, std::nan(""), 3};
  const Estimate e = estimate(xs);
  EXPECT_EQ(e.n, 2u);
  EXPECT_DOUBLE_EQ(e.mean, 2.0);
  const std::vector<double> a{1, 2, std::nan(""), 4};
  const std::vector<double> b{0, std::nan(""), 1, 1};
  EXPECT_EQ(paired_compare(a, b).n, 2u);  // only the seeds where both have a value
}

TEST(Estimate, IntervalsAreClippedToTheMetricsRange) {
  // Two seeds, 0 and 5 alive robots: the t interval is [-29.3, 34.3].
  const std::vector<double> alive{0, 5};
  const Estimate raw = estimate(alive);
  ASSERT_LT(raw.ci_low, 0.0);
  const Estimate e = clipped_to(raw, metric_range("alive_robots_end", 5));
  EXPECT_TRUE(e.clipped);
  EXPECT_EQ(e.ci_low, 0.0);
  EXPECT_EQ(e.ci_high, 5.0);
  EXPECT_EQ(e.mean, raw.mean);
  EXPECT_EQ(format_estimate(e, 1), "2.5 ± 3.5 [0.0, 5.0]*");
  const Estimate inside =
      clipped_to(estimate(std::vector<double>{2, 3, 3, 2}), metric_range("alive_robots_end", 5));
  EXPECT_FALSE(inside.clipped);
  EXPECT_EQ(metric_range("connected_fraction", 5).hi, 1.0);
  EXPECT_EQ(metric_range("distance_m", 5).lo, 0.0);
}

TEST(Estimate, TablesUseOneFixedNotation) {
  EXPECT_EQ(format_fixed(10330.4, 1), "10330.4");  // never 1.033e+04
  EXPECT_EQ(format_fixed(102.26700000000001, 1), "102.3");
  EXPECT_EQ(format_fixed(-0.01, 1), "0.0");
  EXPECT_EQ(format_fixed(std::nan(""), 1), "n/a");
  EXPECT_EQ(format_estimate(Estimate{}, 1), "n/a");
  Estimate one;
  one.n = 1;
  one.mean = 4;
  EXPECT_EQ(format_estimate(one, 1), "4.0 (n = 1)");
  EXPECT_EQ(metric_decimals("connected_fraction"), 3);
  EXPECT_EQ(metric_decimals("go_to_charger_s"), 1);
}

TEST(Estimate, OneValueHasNoInterval) {
  const std::vector<double> one{7};
  const Estimate e = estimate(one);
  EXPECT_EQ(e.sd, 0.0);
  EXPECT_EQ(e.ci_low, 7.0);
  EXPECT_EQ(e.ci_high, 7.0);
  EXPECT_EQ(estimate(std::vector<double>{}).n, 0u);
}

TEST(PairedComparison, UsesDifferencesOnTheSameSeeds) {
  // Large between-seed spread, tiny consistent gain: only a paired test can see it.
  const std::vector<double> b{10, 50, 90, 130};
  const std::vector<double> a{11, 52, 93, 129};
  const PairedComparison c = paired_compare(a, b);
  EXPECT_EQ(c.n, 4u);
  EXPECT_DOUBLE_EQ(c.mean_diff, 1.25);
  EXPECT_NEAR(c.sd_diff, 1.70782513, 1e-8);
  EXPECT_NEAR(c.t_stat, 1.25 / (1.70782513 / 2.0), 1e-7);
  EXPECT_NEAR(c.ci_high - c.mean_diff, 3.18244631 * 1.70782513 / 2.0, 1e-7);
  EXPECT_EQ(judge(c, Direction::kGreater), Verdict::kInconclusive);

  const std::vector<double> a2{12, 52, 93, 133};
  const PairedComparison c2 = paired_compare(a2, b);
  EXPECT_GT(c2.ci_low, 0.0);
  EXPECT_EQ(judge(c2, Direction::kGreater), Verdict::kReproduces);
  EXPECT_EQ(judge(c2, Direction::kLess), Verdict::kDoesNot);
}

TEST(PairedComparison, ConstantDifferenceHasInfiniteT) {
  const std::vector<double> a{3, 4, 5};
  const std::vector<double> b{1, 2, 3};
  const PairedComparison c = paired_compare(a, b);
  EXPECT_TRUE(std::isinf(c.t_stat) && c.t_stat > 0);
  EXPECT_EQ(judge(c, Direction::kGreater), Verdict::kReproduces);
  const PairedComparison same = paired_compare(a, a);
  EXPECT_EQ(same.t_stat, 0.0);
  EXPECT_EQ(judge(same, Direction::kGreater), Verdict::kInconclusive);
  EXPECT_THROW(paired_compare(a, std::vector<double>{1, 2}), std::invalid_argument);
}

TEST(Verdict, Names) {
  EXPECT_EQ(to_string(Verdict::kReproduces), "reproduces");
  EXPECT_EQ(to_string(Verdict::kDoesNot), "does not");
  EXPECT_EQ(to_string(Verdict::kInconclusive), "inconclusive");
}

}  // namespace
}  // namespace endure
