// The Hungarian method (Kuhn 1955, Munkres 1957) for the centralized reference policy: an
// optimal assignment of robots (rows) to treasures (columns) on a rectangular weight matrix.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace endure {

/// Weight of a pair that must never be assigned (any non-finite weight counts as forbidden).
inline constexpr double kForbiddenPair = -std::numeric_limits<double>::infinity();

/// Maximum-total-weight assignment on a `rows` x `cols` matrix (row-major `weights`): each row
/// gets at most one column, each column at most one row, forbidden pairs are never used, and a
/// row may stay unassigned (adding 0). Returns each row's column, or -1. O(rows^2 (rows + cols)).
std::vector<std::int64_t> max_weight_assignment(std::size_t rows, std::size_t cols,
                                                std::span<const double> weights);

/// The allowed pairs of an assignment problem, row by row: row r's pairs are
/// [row_begin[r], row_begin[r + 1]) of `columns` and `weights` (finite weights, each column at
/// most once per row, any order). What is not listed is forbidden.
struct SparseCandidates {
  std::size_t cols = 0;
  std::vector<std::size_t> row_begin{0};
  std::vector<std::int32_t> columns;
  std::vector<double> weights;

  std::size_t rows() const { return row_begin.size() - 1; }
  /// Adds a pair to the row being built.
  void add(std::size_t column, double weight) {
    columns.push_back(static_cast<std::int32_t>(column));
    weights.push_back(weight);
  }
  /// Closes the row being built (the next pairs are the next row's).
  void end_row() { row_begin.push_back(columns.size()); }
};

/// The same assignment as max_weight_assignment() on the dense matrix of `pairs` (unlisted pairs
/// forbidden), bit for bit, ties included: the same shortest augmenting paths, searched over
/// each row's listed pairs only. One search costs O(path length x columns it reached), not
/// O(path length x columns), so a few candidates per row make it near linear in the rows.
std::vector<std::int64_t> max_weight_assignment_sparse(const SparseCandidates& pairs);

/// Total weight of `assignment` (a result of max_weight_assignment) on `weights`.
double assignment_weight(std::size_t cols, std::span<const double> weights,
                         std::span<const std::int64_t> assignment);

}  // namespace endure
