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

/// Total weight of `assignment` (a result of max_weight_assignment) on `weights`.
double assignment_weight(std::size_t cols, std::span<const double> weights,
                         std::span<const std::int64_t> assignment);

}  // namespace endure
