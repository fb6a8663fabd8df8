// Design note. Shortest augmenting paths with row and column potentials (the O(n^2 m) form of
// Kuhn-Munkres, as in Jonker-Volgenant and Burkard et al., "Assignment Problems" 4.4), run on
// costs = -weights. To let a row stay unassigned and to keep forbidden pairs out without big-M
// constants, every row r gets a private "skip" column of cost 0 that no other row may use:
// a complete assignment then always exists, every augmenting search ends at latest at the new
// row's own skip column, and every reduced cost the search looks at stays finite.
#include "endure/policy/hungarian.hpp"

#include <cmath>

#include "endure/core/assert.hpp"

namespace endure {

namespace {

// Cost of row r (1-based) with column c (1-based) of the extended matrix, and whether allowed.
struct ExtendedCosts {
  std::size_t rows, cols;
  std::span<const double> weights;

  bool allowed(std::size_t r, std::size_t c) const {
    if (c > cols) return c - cols == r;  // skip columns: private to their row
    return std::isfinite(weights[(r - 1) * cols + (c - 1)]);
  }
  double cost(std::size_t r, std::size_t c) const {
    return c > cols ? 0.0 : -weights[(r - 1) * cols + (c - 1)];
  }
};

}  // namespace

std::vector<std::int64_t> max_weight_assignment(std::size_t rows, std::size_t cols,
                                                std::span<const double> weights) {
  ENDURE_ASSERT(weights.size() == rows * cols, "weights must be rows x cols");
  const ExtendedCosts a{rows, cols, weights};
  const std::size_t m = cols + rows;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based, index 0 is the virtual root column/row of each augmenting search.
  std::vector<double> u(rows + 1, 0.0), v(m + 1, 0.0), min_v(m + 1);
  std::vector<std::size_t> row_of(m + 1, 0), way(m + 1, 0);
  std::vector<std::uint8_t> used(m + 1);
  for (std::size_t r = 1; r <= rows; ++r) {
    row_of[0] = r;
    std::size_t c0 = 0;
    std::fill(min_v.begin(), min_v.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[c0] = 1;
      const std::size_t r0 = row_of[c0];
      double delta = kInf;
      std::size_t c1 = 0;
      for (std::size_t c = 1; c <= m; ++c) {
        if (used[c]) continue;
        if (a.allowed(r0, c)) {
          const double reduced = a.cost(r0, c) - u[r0] - v[c];
          if (reduced < min_v[c]) min_v[c] = reduced, way[c] = c0;
        }
        if (min_v[c] < delta) delta = min_v[c], c1 = c;
      }
      ENDURE_ASSERT(c1 != 0, "the new row's skip column is always reachable");
      for (std::size_t c = 0; c <= m; ++c) {
        if (used[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else if (min_v[c] < kInf) {
          min_v[c] -= delta;
        }
      }
      c0 = c1;
    } while (row_of[c0] != 0);
    // Flip the augmenting path back to the root.
    do {
      const std::size_t c1 = way[c0];
      row_of[c0] = row_of[c1];
      c0 = c1;
    } while (c0 != 0);
  }
  std::vector<std::int64_t> out(rows, -1);
  for (std::size_t c = 1; c <= cols; ++c)
    if (row_of[c] != 0) out[row_of[c] - 1] = static_cast<std::int64_t>(c - 1);
  return out;
}

std::vector<std::int64_t> max_weight_assignment_sparse(const SparseCandidates& pairs) {
  // max_weight_assignment() step for step, with the same 1-based extended columns (skip column
  // cols + r for row r): a search relaxes only the pairs of its rows, keeps the columns it
  // reached in `reached` and the ones on its tree in `visited`, and resets only those after.
  const std::size_t rows = pairs.rows();
  const std::size_t cols = pairs.cols;
  const std::size_t m = cols + rows;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(m + 1, 0.0), min_v(m + 1, kInf);
  std::vector<std::size_t> row_of(m + 1, 0), way(m + 1, 0);
  std::vector<std::uint8_t> used(m + 1, 0);
  std::vector<std::size_t> reached, visited;
  for (std::size_t r = 1; r <= rows; ++r) {
    row_of[0] = r;
    std::size_t c0 = 0;
    do {
      used[c0] = 1;
      visited.push_back(c0);
      const std::size_t r0 = row_of[c0];
      const auto relax = [&](std::size_t c, double cost) {
        if (used[c]) return;
        const double reduced = cost - u[r0] - v[c];
        if (reduced < min_v[c]) {
          if (min_v[c] == kInf) reached.push_back(c);
          min_v[c] = reduced, way[c] = c0;
        }
      };
      for (std::size_t p = pairs.row_begin[r0 - 1]; p < pairs.row_begin[r0]; ++p)
        relax(static_cast<std::size_t>(pairs.columns[p]) + 1, -pairs.weights[p]);
      relax(cols + r0, 0.0);
      // The dense scan takes the first least column in ascending order: the least value, then
      // the lowest column.
      double delta = kInf;
      std::size_t c1 = 0;
      for (std::size_t c : reached)
        if (!used[c] && (min_v[c] < delta || (min_v[c] == delta && c < c1)))
          delta = min_v[c], c1 = c;
      ENDURE_ASSERT(c1 != 0, "the new row's skip column is always reachable");
      for (std::size_t c : visited) {
        u[row_of[c]] += delta;
        v[c] -= delta;
      }
      for (std::size_t c : reached)
        if (!used[c]) min_v[c] -= delta;
      c0 = c1;
    } while (row_of[c0] != 0);
    do {
      const std::size_t c1 = way[c0];
      row_of[c0] = row_of[c1];
      c0 = c1;
    } while (c0 != 0);
    for (std::size_t c : reached) min_v[c] = kInf;
    for (std::size_t c : visited) used[c] = 0;
    reached.clear();
    visited.clear();
  }
  std::vector<std::int64_t> out(rows, -1);
  for (std::size_t c = 1; c <= cols; ++c)
    if (row_of[c] != 0) out[row_of[c] - 1] = static_cast<std::int64_t>(c - 1);
  return out;
}

double assignment_weight(std::size_t cols, std::span<const double> weights,
                         std::span<const std::int64_t> assignment) {
  double total = 0.0;
  for (std::size_t r = 0; r < assignment.size(); ++r)
    if (assignment[r] >= 0) total += weights[r * cols + static_cast<std::size_t>(assignment[r])];
  return total;
}

}  // namespace endure
