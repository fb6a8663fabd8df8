// The disc communication graph (paper Sec. 2.2 and 2.4; paper-spec.md "Communication"): two alive
// robots are neighbours when they are at most comm_range_m apart. Dead robots relay nothing, so
// they have no edges. Stored as CSR adjacency plus connected components, rebuilt every iteration.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/near_pairs.hpp"
#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

/// The communication graph of one iteration, one row per robot.
struct CommGraph {
  /// CSR: the neighbours of robot i are neighbors[offsets[i] .. offsets[i+1]).
  std::vector<std::int32_t> offsets;
  /// Neighbour robot indices, ascending per robot.
  std::vector<std::int32_t> neighbors;
  /// Connected component id per robot, dense 0..component_count-1, numbered in order of each
  /// component's smallest robot index (so robot 0 is always in component 0). Dead robots are
  /// each their own component.
  std::vector<std::int32_t> component;
  /// Number of connected components (dead robots included, one each).
  std::int32_t component_count = 0;

  /// The neighbours of robot i, ascending.
  std::span<const std::int32_t> neighbors_of(std::size_t i) const {
    return {neighbors.data() + offsets[i], neighbors.data() + offsets[i + 1]};
  }
  /// True if a message from i can reach j over some multi-hop route (always true for i == j).
  bool same_component(std::size_t i, std::size_t j) const { return component[i] == component[j]; }
  /// Number of undirected edges.
  std::size_t edge_count() const { return neighbors.size() / 2; }
  /// Number of robots (rows).
  std::size_t robot_count() const { return component.size(); }
};

/// The plain construction: checks every pair of robots (O(N^2)), lists each robot's neighbours
/// in ascending order and labels components by breadth-first search from the lowest unlabelled
/// robot. alive[i] != 0 marks robot i alive; an edge joins two alive robots at most range_m
/// apart. For tests and small teams; build_comm_graph() gives the same graph.
CommGraph comm_graph_reference(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                               double range_m);

/// The graph every caller builds: from the pairs within the range (near.radius_m =
/// comm_range_m, pairs ascending by (i, j) as find_near_pairs() gives them), keeping those whose
/// robots are both alive, into `out` (buffers reused: no allocation once sized); alive.size()
/// is the robot count. Same graph as comm_graph_reference() (tests/comms/comm_graph_test.cpp).
void build_comm_graph(const NearPairs& near, std::span<const std::uint8_t> alive, CommGraph& out);

/// Hop distance from `source` to every robot over the graph (0 at the source, -1 if
/// unreachable), by breadth-first search. One hop = one message exchange round.
std::vector<std::int32_t> hop_distances(const CommGraph& graph, std::size_t source);

}  // namespace endure
