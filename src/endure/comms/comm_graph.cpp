#include "endure/comms/comm_graph.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"
#include "endure/core/index_sort.hpp"

namespace endure {

namespace {

// Per-thread scratch buffers, so that rebuilding a graph every iteration allocates nothing.
struct Scratch {
  std::vector<std::int32_t> cursor;  // write cursor per row
  std::vector<std::int32_t> parent;  // component union-find
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

bool in_range(Vec2 a, Vec2 b, double range_sq) {
  // Same expression as SpatialGrid, so reference and grid agree bit for bit at the boundary.
  const Vec2 d = b - a;
  return d.x * d.x + d.y * d.y <= range_sq;
}

// Dead robots relay nothing: a pair is an edge only when both robots are alive.
bool linked(const RobotPair& p, std::span<const std::uint8_t> alive) {
  return alive[static_cast<std::size_t>(p.i)] != 0 && alive[static_cast<std::size_t>(p.j)] != 0;
}

// Builds the CSR rows from the pairs whose robots are both alive: count each robot's degree, then
// scatter every pair into the rows of both ends. Pairs ascending by (i, j) fill each row k with
// its lower neighbours (from pairs (a, k)) before its higher ones (pairs (k, b)), each ascending,
// so the rows need no sort.
void fill_adjacency(std::size_t n, std::span<const RobotPair> pairs,
                    std::span<const std::uint8_t> alive, std::vector<std::int32_t>& cursor,
                    CommGraph& out) {
  out.offsets.assign(n + 1, 0);
  for (const RobotPair& p : pairs)
    if (linked(p, alive)) {
      ++out.offsets[static_cast<std::size_t>(p.i) + 1];
      ++out.offsets[static_cast<std::size_t>(p.j) + 1];
    }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.neighbors.resize(static_cast<std::size_t>(out.offsets[n]));
  cursor.assign(out.offsets.begin(), out.offsets.end() - 1);
  for (const RobotPair& p : pairs)
    if (linked(p, alive)) {
      out.neighbors[static_cast<std::size_t>(cursor[static_cast<std::size_t>(p.i)]++)] = p.j;
      out.neighbors[static_cast<std::size_t>(cursor[static_cast<std::size_t>(p.j)]++)] = p.i;
    }
}

// Labels components from the linked pairs by union-find with each set's lowest robot as root, so
// a robot is labelled after its root and ids are dense and ordered by each component's smallest
// member. Pairs are read in order, not the rows, which keeps the memory access sequential.
void label_components(std::span<const RobotPair> pairs, std::span<const std::uint8_t> alive,
                      std::vector<std::int32_t>& parent, CommGraph& g) {
  const std::size_t n = alive.size();
  parent.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::int32_t>(i);
  for (const RobotPair& p : pairs)
    if (linked(p, alive)) join_sets(parent, p.i, p.j);
  g.component.resize(n);
  std::int32_t next_id = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto root = static_cast<std::size_t>(find_root(parent, static_cast<std::int32_t>(i)));
    g.component[i] = root == i ? next_id++ : g.component[root];
  }
  g.component_count = next_id;
}

void check_inputs(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                  double range_m) {
  ENDURE_ASSERT(poses.size() == alive.size(), "one alive flag per robot");
  ENDURE_ASSERT(range_m >= 0.0, "communication range must be non-negative");
  (void)poses;
  (void)alive;
  (void)range_m;
}

}  // namespace

CommGraph comm_graph_reference(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                               double range_m) {
  check_inputs(poses, alive, range_m);
  const std::size_t n = poses.size();
  const double range_sq = range_m * range_m;
  CommGraph g;
  g.offsets.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && alive[i] && alive[j] &&
          in_range(poses[i].position(), poses[j].position(), range_sq))
        g.neighbors.push_back(static_cast<std::int32_t>(j));
    g.offsets.push_back(static_cast<std::int32_t>(g.neighbors.size()));
  }
  // Components in order of their smallest robot: each unlabelled robot starts the next one.
  g.component.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (g.component[i] >= 0) continue;
    const std::int32_t id = g.component_count++;
    std::vector<std::size_t> queue{i};
    g.component[i] = id;
    for (std::size_t head = 0; head < queue.size(); ++head)
      for (const std::int32_t k : g.neighbors_of(queue[head]))
        if (g.component[static_cast<std::size_t>(k)] < 0) {
          g.component[static_cast<std::size_t>(k)] = id;
          queue.push_back(static_cast<std::size_t>(k));
        }
  }
  return g;
}

void build_comm_graph(const NearPairs& near, std::span<const std::uint8_t> alive, CommGraph& out) {
  ENDURE_ASSERT(std::is_sorted(near.pairs.begin(), near.pairs.end(),
                               [](const RobotPair& a, const RobotPair& b) {
                                 return a.i != b.i ? a.i < b.i : a.j < b.j;
                               }),
                "near pairs ascending by (i, j)");
  fill_adjacency(alive.size(), near.pairs, alive, scratch().cursor, out);
  label_components(near.pairs, alive, scratch().parent, out);
}

std::vector<std::int32_t> hop_distances(const CommGraph& graph, std::size_t source) {
  const std::size_t n = graph.robot_count();
  std::vector<std::int32_t> hops(n, -1);
  if (source >= n) return hops;
  // The BFS queue is a plain vector read from the front: each robot enters it once.
  std::vector<std::int32_t> queue;
  queue.reserve(n);
  hops[source] = 0;
  queue.push_back(static_cast<std::int32_t>(source));
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto u = static_cast<std::size_t>(queue[head]);
    for (const std::int32_t v : graph.neighbors_of(u)) {
      if (hops[static_cast<std::size_t>(v)] >= 0) continue;
      hops[static_cast<std::size_t>(v)] = hops[u] + 1;
      queue.push_back(v);
    }
  }
  return hops;
}

}  // namespace endure
