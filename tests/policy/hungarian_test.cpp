#include "endure/policy/hungarian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "endure/core/rng.hpp"

namespace endure {
namespace {

// Best total over every assignment (rows may stay unassigned), by exhaustive search.
double brute_force_best(std::size_t rows, std::size_t cols, const std::vector<double>& w) {
  std::vector<std::uint8_t> taken(cols, 0);
  std::function<double(std::size_t)> best_from = [&](std::size_t r) -> double {
    if (r == rows) return 0.0;
    double best = best_from(r + 1);  // row r unassigned
    for (std::size_t c = 0; c < cols; ++c) {
      if (taken[c] || !std::isfinite(w[r * cols + c])) continue;
      taken[c] = 1;
      best = std::max(best, w[r * cols + c] + best_from(r + 1));
      taken[c] = 0;
    }
    return best;
  };
  return best_from(0);
}

// True if no column is used twice and no forbidden pair is used.
bool is_valid(std::size_t cols, const std::vector<double>& w, const std::vector<std::int64_t>& a) {
  std::vector<std::uint8_t> taken(cols, 0);
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] < 0) continue;
    const auto c = static_cast<std::size_t>(a[r]);
    if (c >= cols || taken[c] || !std::isfinite(w[r * cols + c])) return false;
    taken[c] = 1;
  }
  return true;
}

TEST(Hungarian, MatchesBruteForceOnRandomRectangularMatricesWithForbiddenPairs) {
  Rng rng(7, RngPurpose::kPolicy);
  for (int trial = 0; trial < 600; ++trial) {
    const auto rows = static_cast<std::size_t>(1 + rng() % 5);
    const auto cols = static_cast<std::size_t>(1 + rng() % 5);
    std::vector<double> w(rows * cols);
    for (double& x : w) x = rng.bernoulli(0.25) ? kForbiddenPair : rng.uniform(-20.0, 60.0);
    const auto a = max_weight_assignment(rows, cols, w);
    ASSERT_EQ(a.size(), rows);
    ASSERT_TRUE(is_valid(cols, w, a)) << "trial " << trial;
    EXPECT_NEAR(assignment_weight(cols, w, a), brute_force_best(rows, cols, w), 1e-9)
        << "trial " << trial << " (" << rows << "x" << cols << ")";
  }
}

TEST(Hungarian, BeatsGreedyWhereTheGreedyPairBlocksABetterPair) {
  // Greedy takes the single best pair (0,0)=10 and is left with (1,1)=1: 11. Optimal: 9 + 9.
  const std::vector<double> w{10.0, 9.0,  //
                              9.0, 1.0};
  const auto a = max_weight_assignment(2, 2, w);
  EXPECT_EQ(a, (std::vector<std::int64_t>{1, 0}));
  EXPECT_DOUBLE_EQ(assignment_weight(2, w, a), 18.0);
}

TEST(Hungarian, LeavesARowUnassignedRatherThanUseAForbiddenPairOrANegativeWeight) {
  const std::vector<double> w{kForbiddenPair, -3.0,  //
                              kForbiddenPair, 4.0};
  const auto a = max_weight_assignment(2, 2, w);
  EXPECT_EQ(a, (std::vector<std::int64_t>{-1, 1}));
}

TEST(Hungarian, MoreRowsThanColumnsGivesEachColumnToItsBestRow) {
  const std::vector<double> w{1.0, 2.0, 5.0};  // 3 rows, 1 column
  EXPECT_EQ(max_weight_assignment(3, 1, w), (std::vector<std::int64_t>{-1, -1, 0}));
}

TEST(Hungarian, EmptyMatrices) {
  EXPECT_TRUE(max_weight_assignment(0, 3, {}).empty());
  EXPECT_EQ(max_weight_assignment(2, 0, {}), (std::vector<std::int64_t>{-1, -1}));
}

}  // namespace
}  // namespace endure
