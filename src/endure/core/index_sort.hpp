// Linear-time tools for robot indices, shared by the near-pair sweep, the communication graph and
// the barrier: a stable counting sort by a small integer key, and a union-find whose roots are the
// lowest index of their set (so labels come out in index order without a second sort).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "endure/core/near_pairs.hpp"

namespace endure {

/// Stable counting sort of `items` by key(item) in [0, key_count): O(items + keys), no compares.
/// `counts` and `buffer` are scratch, reused between calls.
template <class T, class Key>
void counting_sort(std::vector<T>& items, std::size_t key_count, Key key,
                   std::vector<std::int32_t>& counts, std::vector<T>& buffer) {
  counts.assign(key_count + 1, 0);
  for (const T& item : items) ++counts[static_cast<std::size_t>(key(item)) + 1];
  for (std::size_t k = 0; k < key_count; ++k) counts[k + 1] += counts[k];
  buffer.resize(items.size());
  for (const T& item : items)
    buffer[static_cast<std::size_t>(counts[static_cast<std::size_t>(key(item))]++)] = item;
  items.swap(buffer);
}

/// Sorts pairs of robots in [0, robot_count) ascending by (i, j): two stable counting passes.
inline void sort_pairs_by_robots(std::vector<RobotPair>& pairs, std::size_t robot_count,
                                 std::vector<std::int32_t>& counts,
                                 std::vector<RobotPair>& buffer) {
  counting_sort(
      pairs, robot_count, [](const RobotPair& p) { return p.j; }, counts, buffer);
  counting_sort(
      pairs, robot_count, [](const RobotPair& p) { return p.i; }, counts, buffer);
}

/// Union-find root with path halving. Sets joined by join_sets() keep their lowest index as root.
inline std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/// Joins the sets of a and b; the joined set's root is the lower of the two roots.
inline void join_sets(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  const std::int32_t ra = find_root(parent, a);
  const std::int32_t rb = find_root(parent, b);
  parent[std::max(ra, rb)] = std::min(ra, rb);
}

}  // namespace endure
