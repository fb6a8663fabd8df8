#include "endure/policy/hungarian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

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

// The listed (finite) pairs of a dense matrix, row by row, in a shuffled column order.
SparseCandidates sparse_of(std::size_t rows, std::size_t cols, const std::vector<double>& w,
                           Rng& rng) {
  SparseCandidates pairs;
  pairs.cols = cols;
  std::vector<std::size_t> order(cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) order[c] = c;
    for (std::size_t c = cols; c > 1; --c) std::swap(order[c - 1], order[rng() % c]);
    for (std::size_t c : order)
      if (std::isfinite(w[r * cols + c])) pairs.add(c, w[r * cols + c]);
    pairs.end_row();
  }
  return pairs;
}

TEST(HungarianSparse, MatchesBruteForceAndTheDenseSolverOnSmallRandomMatrices) {
  Rng rng(11, RngPurpose::kPolicy);
  for (int trial = 0; trial < 600; ++trial) {
    const auto rows = static_cast<std::size_t>(1 + rng() % 5);
    const auto cols = static_cast<std::size_t>(1 + rng() % 5);
    std::vector<double> w(rows * cols);
    for (double& x : w) x = rng.bernoulli(0.4) ? kForbiddenPair : rng.uniform(-20.0, 60.0);
    const auto sparse = max_weight_assignment_sparse(sparse_of(rows, cols, w, rng));
    ASSERT_TRUE(is_valid(cols, w, sparse)) << "trial " << trial;
    EXPECT_NEAR(assignment_weight(cols, w, sparse), brute_force_best(rows, cols, w), 1e-9)
        << "trial " << trial;
    EXPECT_EQ(sparse, max_weight_assignment(rows, cols, w)) << "trial " << trial;
  }
}

TEST(HungarianSparse, GivesTheDenseAssignmentWhereManyOptimaTie) {
  // Small integer weights: many optimal assignments of equal total; the two solvers must pick
  // the same one (the dense solver's tie rule), not merely one of the same total.
  Rng rng(12, RngPurpose::kPolicy);
  int ties_seen = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto rows = static_cast<std::size_t>(1 + rng() % 8);
    const auto cols = static_cast<std::size_t>(1 + rng() % 8);
    std::vector<double> w(rows * cols);
    for (double& x : w)
      x = rng.bernoulli(0.3) ? kForbiddenPair : static_cast<double>(rng() % 3) - 1.0;
    const auto dense = max_weight_assignment(rows, cols, w);
    const auto sparse = max_weight_assignment_sparse(sparse_of(rows, cols, w, rng));
    EXPECT_EQ(sparse, dense) << "trial " << trial << " (" << rows << "x" << cols << ")";
    if (rows <= 5 && cols <= 5) {
      // A tie: some other valid assignment reaches the same total (swap two rows' columns).
      for (std::size_t a = 0; a < rows && ties_seen < 1000; ++a)
        for (std::size_t b = a + 1; b < rows; ++b) {
          auto other = dense;
          std::swap(other[a], other[b]);
          if (other != dense && is_valid(cols, w, other) &&
              assignment_weight(cols, w, other) == assignment_weight(cols, w, dense))
            ++ties_seen;
        }
    }
  }
  EXPECT_GT(ties_seen, 20) << "the instances must contain ties for this test to mean anything";
}

TEST(HungarianSparse, GivesTheDenseAssignmentOnLargeSparseInstances) {
  // Robots and sites on a line, each robot allowed the sites within a few places of it, as the
  // energy reach allows in the centralized policy; weights shifted as the policy shifts them.
  Rng rng(13, RngPurpose::kPolicy);
  for (int trial = 0; trial < 20; ++trial) {
    const auto rows = static_cast<std::size_t>(50 + rng() % 150);
    const auto cols = static_cast<std::size_t>(50 + rng() % 150);
    std::vector<double> w(rows * cols, kForbiddenPair);
    for (std::size_t r = 0; r < rows; ++r) {
      const double at =
          static_cast<double>(r) * static_cast<double>(cols) / static_cast<double>(rows);
      for (std::size_t c = 0; c < cols; ++c)
        if (std::abs(static_cast<double>(c) - at) < 4.0 && !rng.bernoulli(0.2))
          w[r * cols + c] = 1000.0 + rng.uniform(-5.0, 5.0);
    }
    const auto dense = max_weight_assignment(rows, cols, w);
    const auto sparse = max_weight_assignment_sparse(sparse_of(rows, cols, w, rng));
    EXPECT_EQ(sparse, dense) << "trial " << trial;
    EXPECT_EQ(assignment_weight(cols, w, sparse), assignment_weight(cols, w, dense));
  }
}

TEST(HungarianSparse, EmptyProblemsAndRowsWithoutPairs) {
  SparseCandidates none;
  EXPECT_TRUE(max_weight_assignment_sparse(none).empty());
  SparseCandidates lonely;
  lonely.cols = 2;
  lonely.end_row();  // row 0: no pair
  lonely.add(1, 3.0);
  lonely.end_row();
  lonely.add(1, -1.0);  // negative: better left unassigned
  lonely.end_row();
  EXPECT_EQ(max_weight_assignment_sparse(lonely), (std::vector<std::int64_t>{-1, 1, -1}));
}

TEST(Hungarian, EmptyMatrices) {
  EXPECT_TRUE(max_weight_assignment(0, 3, {}).empty());
  EXPECT_EQ(max_weight_assignment(2, 0, {}), (std::vector<std::int64_t>{-1, -1}));
}

}  // namespace
}  // namespace endure
