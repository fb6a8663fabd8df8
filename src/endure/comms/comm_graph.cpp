#include "endure/comms/comm_graph.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"

namespace endure {

namespace {

// Per-thread scratch buffers, so that rebuilding a graph every iteration allocates nothing.
struct Scratch {
  NearPairs near;                    // the pairs within range, when the caller gives none
  std::vector<std::int32_t> cursor;  // write cursor per row
  std::vector<std::int32_t> stack;   // component flood fill
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

bool in_range(Vec2 a, Vec2 b, double range_sq) {
  // Same expression as SpatialGrid, so brute force and grid agree bit for bit at the boundary.
  const Vec2 d = b - a;
  return d.x * d.x + d.y * d.y <= range_sq;
}

// Rows longer than this are sorted with std::sort; shorter ones (nearly all at swarm densities)
// by insertion, which is faster on a handful of entries.
constexpr std::ptrdiff_t kInsertionSortMaxRow = 16;

void sort_row(std::int32_t* begin, std::int32_t* end) {
  if (end - begin > kInsertionSortMaxRow) {
    std::sort(begin, end);
    return;
  }
  for (std::int32_t* k = begin + 1; k < end; ++k) {
    const std::int32_t v = *k;
    std::int32_t* m = k;
    for (; m > begin && *(m - 1) > v; --m) *m = *(m - 1);
    *m = v;
  }
}

// Builds the CSR rows from the pairs whose robots are both alive: count each robot's degree,
// scatter every pair into the rows of both ends, then sort each (short) row ascending.
void fill_adjacency(std::size_t n, std::span<const RobotPair> pairs,
                    std::span<const std::uint8_t> alive, std::vector<std::int32_t>& cursor,
                    CommGraph& out) {
  const auto linked = [&](const RobotPair& p) {
    return alive[static_cast<std::size_t>(p.i)] != 0 && alive[static_cast<std::size_t>(p.j)] != 0;
  };
  out.offsets.assign(n + 1, 0);
  for (const RobotPair& p : pairs)
    if (linked(p)) {
      ++out.offsets[static_cast<std::size_t>(p.i) + 1];
      ++out.offsets[static_cast<std::size_t>(p.j) + 1];
    }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.neighbors.resize(static_cast<std::size_t>(out.offsets[n]));
  cursor.assign(out.offsets.begin(), out.offsets.end() - 1);
  for (const RobotPair& p : pairs)
    if (linked(p)) {
      out.neighbors[static_cast<std::size_t>(cursor[static_cast<std::size_t>(p.i)]++)] = p.j;
      out.neighbors[static_cast<std::size_t>(cursor[static_cast<std::size_t>(p.j)]++)] = p.i;
    }
  for (std::size_t i = 0; i < n; ++i)
    sort_row(out.neighbors.data() + out.offsets[i], out.neighbors.data() + out.offsets[i + 1]);
}

// Labels components by flood fill from each unlabelled robot in index order, so ids are dense
// and ordered by each component's smallest member; `stack` is reused scratch.
void label_components(CommGraph& g, std::vector<std::int32_t>& stack) {
  const std::size_t n = g.offsets.size() - 1;
  g.component.assign(n, -1);
  std::int32_t next_id = 0;
  for (std::size_t root = 0; root < n; ++root) {
    if (g.component[root] >= 0) continue;
    const std::int32_t id = next_id++;
    g.component[root] = id;
    stack.clear();
    stack.push_back(static_cast<std::int32_t>(root));
    while (!stack.empty()) {
      const auto u = static_cast<std::size_t>(stack.back());
      stack.pop_back();
      for (const std::int32_t v : g.neighbors_of(u)) {
        if (g.component[static_cast<std::size_t>(v)] >= 0) continue;
        g.component[static_cast<std::size_t>(v)] = id;
        stack.push_back(v);
      }
    }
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

void build_comm_graph_brute_force(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                                  double range_m, CommGraph& out) {
  check_inputs(poses, alive, range_m);
  const std::size_t n = poses.size();
  const double range_sq = range_m * range_m;
  NearPairs& near = scratch().near;
  near.radius_m = range_m;
  near.pairs.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (in_range(poses[i].position(), poses[j].position(), range_sq))
        near.pairs.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  build_comm_graph(near, alive, out);
}

void build_comm_graph(const NearPairs& near, std::span<const std::uint8_t> alive, CommGraph& out) {
  fill_adjacency(alive.size(), near.pairs, alive, scratch().cursor, out);
  label_components(out, scratch().stack);
}

void build_comm_graph(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                      double range_m, CommGraph& out, SpatialGrid& grid) {
  check_inputs(poses, alive, range_m);
  NearPairs& near = scratch().near;
  find_near_pairs(poses, range_m, grid, near);
  build_comm_graph(near, alive, out);
}

void build_comm_graph(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                      double range_m, CommGraph& out) {
  thread_local SpatialGrid grid;
  build_comm_graph(poses, alive, range_m, out, grid);
}

CommGraph build_comm_graph(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                           double range_m) {
  CommGraph g;
  build_comm_graph(poses, alive, range_m, g);
  return g;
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
