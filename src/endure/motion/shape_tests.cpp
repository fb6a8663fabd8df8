#include "endure/motion/shape_tests.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/core/geometry.hpp"

namespace endure {

namespace {

// A point counts as inside only if it is deeper than this (m), so points on the boundary (path
// vertices, edges a path slides along) stay free despite rounding.
constexpr double kInsideTolM = 1e-9;
// Pieces of a split segment shorter than this (in its parameter) are not tested.
constexpr double kPieceTol = 1e-9;
// The indexed distance test looks for edges this close (m); farther edges are far deeper than
// kInsideTolM even after rounding.
constexpr double kNearEdgeM = 1e-6;
// Edges within this angle (rad) of a segment's direction are tested directly: there the plain
// test's intersection parameters carry the most rounding. Outside it they carry at most about
// 3e-9 x (segment + edge length), which kSegmentPadPerM covers with room to spare.
constexpr double kParallelWindowRad = 1e-6;
constexpr double kSegmentPadPerM = 4e-8;
constexpr double kCellsPerEdge = 8.0;

thread_local std::uint64_t edge_tests = 0;

// Parameters t along [a, a + r] where the segment meets edge [c, d]; collinear overlaps add
// both ends of the overlap.
void edge_hits(Vec2 a, Vec2 r, double rr, Vec2 c, Vec2 d, std::vector<double>& ts) {
  constexpr double kEps = 1e-9;
  const Vec2 e = d - c;
  const Vec2 qp = c - a;
  const double den = cross(r, e);
  if (den * den > 1e-28 * rr * norm_sq(e)) {
    const double t = cross(qp, e) / den;
    const double u = cross(qp, r) / den;
    if (t >= -kEps && t <= 1.0 + kEps && u >= -kEps && u <= 1.0 + kEps)
      ts.push_back(std::clamp(t, 0.0, 1.0));
    return;
  }
  if (std::abs(cross(qp, r)) > 1e-12 * std::sqrt(rr) * (1.0 + norm(qp))) return;  // parallel
  const double t0 = dot(qp, r) / rr;
  const double t1 = dot(d - a, r) / rr;
  if (std::max(t0, t1) < 0.0 || std::min(t0, t1) > 1.0) return;
  ts.push_back(std::clamp(t0, 0.0, 1.0));
  ts.push_back(std::clamp(t1, 0.0, 1.0));
}

// Whether edge [a, b] crosses the horizontal line through p, and then whether it does so to the
// right of p (the crossing-number rule: half-open in y).
bool straddles(Vec2 p, Vec2 a, Vec2 b) {
  return (a.y > p.y) != (b.y > p.y);
}
bool crosses_right_of(Vec2 p, Vec2 a, Vec2 b) {
  return p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
}

// Splits the segment at the sorted boundary parameters `ts` and asks `inside` about each
// piece's midpoint.
template <class Inside>
bool any_piece_inside(Vec2 a, Vec2 r, std::vector<double>& ts, Inside&& inside) {
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] <= kPieceTol) continue;
    if (inside(a + (0.5 * (ts[k] + ts[k + 1])) * r)) return true;
  }
  return false;
}

double angle_mod_pi(Vec2 v) {
  double angle = std::atan2(v.y, v.x);
  if (angle < 0.0) angle += kPi;
  return angle >= kPi ? angle - kPi : angle;
}

// Per-thread visit marks, so that an edge listed in several cells is handled once per query.
struct Marks {
  std::vector<std::uint64_t> stamp;
  std::uint64_t current = 0;
  void begin(std::size_t n) {
    if (stamp.size() < n) stamp.resize(n, 0);
    ++current;
  }
  bool first_visit(std::int32_t i) {
    auto& s = stamp[static_cast<std::size_t>(i)];
    if (s == current) return false;
    s = current;
    return true;
  }
};
thread_local Marks marks;

}  // namespace

std::uint64_t shape_edge_tests_on_this_thread() {
  return edge_tests;
}

bool polygon_deep_inside(Vec2 p, std::span<const Vec2> pts) {
  // Crossing number first (cheap); the boundary distance only for points found inside.
  bool inside = false;
  const std::size_t n = pts.size();
  edge_tests += n;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    if (straddles(p, pts[i], pts[j]) && crosses_right_of(p, pts[i], pts[j])) inside = !inside;
  if (!inside) return false;
  edge_tests += n;
  return distance(p, closest_point_on_polygon(p, pts)) > kInsideTolM;
}

bool polygon_blocks_segment(std::span<const Vec2> pts, Vec2 a, Vec2 b) {
  // Split the segment wherever it meets the boundary; each piece is then wholly inside or
  // outside, and its midpoint tells which. Handles grazing corners and sliding along edges.
  thread_local std::vector<double> ts;
  ts.clear();
  ts.push_back(0.0);
  ts.push_back(1.0);
  const Vec2 r = b - a;
  const double rr = norm_sq(r);
  const std::size_t n = pts.size();
  edge_tests += n;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) edge_hits(a, r, rr, pts[j], pts[i], ts);
  std::sort(ts.begin(), ts.end());
  return any_piece_inside(a, r, ts, [&](Vec2 m) { return polygon_deep_inside(m, pts); });
}

PolygonEdgeIndex::PolygonEdgeIndex(std::span<const Vec2> pts) : pts_(pts.begin(), pts.end()) {
  const std::size_t n = pts_.size();
  lo_ = hi_ = pts_[0];
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    lo_ = {std::min(lo_.x, pts_[i].x), std::min(lo_.y, pts_[i].y)};
    hi_ = {std::max(hi_.x, pts_[i].x), std::max(hi_.y, pts_[i].y)};
    longest_edge_m_ = std::max(longest_edge_m_, distance(pts_[i], pts_[j]));
  }
  const double w = hi_.x - lo_.x, h = hi_.y - lo_.y;
  const double scale =
      std::max({std::abs(lo_.x), std::abs(lo_.y), std::abs(hi_.x), std::abs(hi_.y), w, h, 1.0});
  // About kCellsPerEdge cells per edge over the bounding box, at most 1024 a side.
  cell_m_ = std::sqrt(std::max(w, 1e-9 * scale) * std::max(h, 1e-9 * scale) /
                      (kCellsPerEdge * static_cast<double>(n)));
  cell_m_ = std::max({cell_m_, w / 1024.0, h / 1024.0, 1e-9 * scale});
  nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(w / cell_m_)));
  ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(h / cell_m_)));
  slack_m_ = 1e-9 * (cell_m_ + scale);

  // Each edge goes into every cell it passes within slack_m_ of.
  std::vector<std::pair<std::int64_t, std::int32_t>> entries;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    for_each_cell_near(pts_[j], pts_[i], slack_m_, [&](std::int64_t cell) {
      entries.emplace_back(cell, static_cast<std::int32_t>(i));
    });
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  cell_offsets_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  for (const auto& e : entries) ++cell_offsets_[static_cast<std::size_t>(e.first) + 1];
  for (std::size_t c = 1; c < cell_offsets_.size(); ++c) cell_offsets_[c] += cell_offsets_[c - 1];
  cell_edges_.reserve(entries.size());
  for (const auto& e : entries) cell_edges_.push_back(e.second);

  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    by_direction_.emplace_back(angle_mod_pi(pts_[i] - pts_[j]), static_cast<std::int32_t>(i));
  std::sort(by_direction_.begin(), by_direction_.end());
}

std::int64_t PolygonEdgeIndex::column(double x) const {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - lo_.x) / cell_m_)), 0,
                                  nx_ - 1);
}

std::int64_t PolygonEdgeIndex::row(double y) const {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((y - lo_.y) / cell_m_)), 0,
                                  ny_ - 1);
}

template <class F>
void PolygonEdgeIndex::for_each_cell_near(Vec2 a, Vec2 b, double pad, F&& f) const {
  // Column by column: the rows between the segment's lowest and highest y over the column's x
  // range, both widened by pad (and by slack_m_ for the rounding of the cell arithmetic).
  const double x_min = std::min(a.x, b.x), x_max = std::max(a.x, b.x);
  const double dx = b.x - a.x, dy = b.y - a.y;
  const bool steep = std::abs(dx) < cell_m_;  // spans about one column: take its whole y range
  // Rounding of the y interpolation below: about an ulp of the coordinates per unit slope.
  const double y_err = steep ? 0.0
                             : 1e-14 * (std::abs(a.x) + std::abs(b.x) + cell_m_) *
                                   (std::abs(dy) / std::abs(dx) + 1.0);
  const double reach = pad + slack_m_;
  const std::int64_t c0 = column(x_min - reach), c1 = column(x_max + reach);
  for (std::int64_t cx = c0; cx <= c1; ++cx) {
    double ya = std::min(a.y, b.y), yb = std::max(a.y, b.y);
    if (!steep) {
      const double xa =
          std::max(x_min, lo_.x + static_cast<double>(cx) * cell_m_ - reach - slack_m_);
      const double xb =
          std::min(x_max, lo_.x + static_cast<double>(cx + 1) * cell_m_ + reach + slack_m_);
      const double t0 = std::clamp((xa - a.x) / dx, 0.0, 1.0);
      const double t1 = std::clamp((xb - a.x) / dx, 0.0, 1.0);
      const double y0 = a.y + t0 * dy, y1 = a.y + t1 * dy;
      ya = std::min(y0, y1) - y_err;
      yb = std::max(y0, y1) + y_err;
    }
    const std::int64_t r0 = row(ya - reach), r1 = row(yb + reach);
    for (std::int64_t cy = r0; cy <= r1; ++cy) f(cy * nx_ + cx);
  }
}

template <class F>
void PolygonEdgeIndex::for_each_edge_near(Vec2 a, Vec2 b, double pad, F&& f) const {
  for_each_cell_near(a, b, pad, [&](std::int64_t cell) {
    const auto c = static_cast<std::size_t>(cell);
    for (std::int32_t k = cell_offsets_[c]; k < cell_offsets_[c + 1]; ++k) {
      const std::int32_t i = cell_edges_[static_cast<std::size_t>(k)];
      if (marks.first_visit(i)) f(i);
    }
  });
}

bool PolygonEdgeIndex::deep_inside(Vec2 p) const {
  const std::size_t n = pts_.size();
  const auto prev = [n](std::int32_t i) {
    return i == 0 ? n - 1 : static_cast<std::size_t>(i) - 1;
  };
  // Crossing parity along the row of p, toward the nearer side: a closed polygon crosses the
  // horizontal line through p an even number of times, so the crossings on either side have the
  // same parity. An edge crossing to the right of p reaches x > p.x - rounding, one crossing to
  // the left x < p.x + rounding.
  const std::int64_t r = row(p.y);
  const std::int64_t right_from = column(p.x - slack_m_);
  const std::int64_t left_to = column(p.x + slack_m_);
  const bool look_right = nx_ - right_from <= left_to + 1;
  const std::int64_t c0 = look_right ? right_from : 0, c1 = look_right ? nx_ - 1 : left_to;
  bool inside = false;
  std::uint64_t tested = 0;
  marks.begin(n);
  for (std::int64_t cx = c0; cx <= c1; ++cx) {
    const auto c = static_cast<std::size_t>(r * nx_ + cx);
    for (std::int32_t k = cell_offsets_[c]; k < cell_offsets_[c + 1]; ++k) {
      const std::int32_t i = cell_edges_[static_cast<std::size_t>(k)];
      if (!marks.first_visit(i)) continue;
      ++tested;
      const Vec2 pa = pts_[static_cast<std::size_t>(i)], pb = pts_[prev(i)];
      if (straddles(p, pa, pb) && crosses_right_of(p, pa, pb) == look_right) inside = !inside;
    }
  }
  edge_tests += tested;
  if (!inside) return false;

  // The nearest boundary point as closest_point_on_polygon() picks it (the first edge in order
  // among equally near ones), looked for among the edges within kNearEdgeM: when the nearest
  // edge is farther, every edge is deeper than kInsideTolM and so is p.
  double best_sq = std::numeric_limits<double>::infinity();
  std::int32_t best_edge = -1;
  Vec2 best{};
  marks.begin(n);
  tested = 0;
  for_each_edge_near(p, p, kNearEdgeM, [&](std::int32_t i) {
    ++tested;
    const Vec2 c = pts_[prev(i)], e = pts_[static_cast<std::size_t>(i)];
    if (std::min(c.x, e.x) > p.x + kNearEdgeM || std::max(c.x, e.x) < p.x - kNearEdgeM ||
        std::min(c.y, e.y) > p.y + kNearEdgeM || std::max(c.y, e.y) < p.y - kNearEdgeM)
      return;  // farther than kNearEdgeM
    const Vec2 q = closest_point_on_segment(p, c, e);
    const double d = norm_sq(q - p);
    if (d < best_sq || (d == best_sq && i < best_edge)) {
      best_sq = d;
      best_edge = i;
      best = q;
    }
  });
  edge_tests += tested;
  return best_edge < 0 || distance(p, best) > kInsideTolM;
}

bool PolygonEdgeIndex::blocks_segment(Vec2 a, Vec2 b) const {
  const Vec2 r = b - a;
  const double rr = norm_sq(r);
  if (rr == 0.0) return polygon_blocks_segment(pts_, a, b);
  const std::size_t n = pts_.size();
  const double len = std::sqrt(rr);
  const double pad = kSegmentPadPerM * (len + longest_edge_m_);
  const double theta = angle_mod_pi(r);
  thread_local std::vector<double> ts;
  const auto inside = [&](Vec2 m) { return deep_inside(m); };
  // The boundary parameters of [a, b] along its part [a + from r, a + to r]: every hit the plain
  // test finds there (and some beyond it).
  const auto collect = [&](double from, double to) {
    ts.clear();
    ts.push_back(0.0);
    ts.push_back(1.0);
    std::uint64_t tested = 0;
    const auto hit = [&](std::int32_t i) {
      ++tested;
      const std::size_t j = i == 0 ? n - 1 : static_cast<std::size_t>(i) - 1;
      edge_hits(a, r, rr, pts_[j], pts_[static_cast<std::size_t>(i)], ts);
    };
    marks.begin(n);
    for_each_edge_near(from == 0.0 ? a : a + from * r, to == 1.0 ? b : a + to * r, pad, hit);
    // Edges (almost) parallel to the segment, wherever they are.
    const auto window = [&](double lo, double hi) {
      auto it = std::lower_bound(by_direction_.begin(), by_direction_.end(),
                                 std::pair<double, std::int32_t>{lo, -1});
      for (; it != by_direction_.end() && it->first <= hi; ++it)
        if (marks.first_visit(it->second)) hit(it->second);
    };
    window(theta - kParallelWindowRad, theta + kParallelWindowRad);
    if (theta - kParallelWindowRad < 0.0) window(theta - kParallelWindowRad + kPi, kPi);
    if (theta + kParallelWindowRad >= kPi) window(0.0, theta + kParallelWindowRad - kPi);
    edge_tests += tested;
    std::sort(ts.begin(), ts.end());
  };
  // A segment that enters the shape mostly does so near one of its ends: the pieces between
  // consecutive hits near an end are pieces of the plain test too, so one of them inside
  // settles it before the whole segment is walked.
  const double near_end = 2.0 * cell_m_ / len;
  if (near_end < 0.25) {
    collect(0.0, near_end);
    for (std::size_t k = 0; k + 1 < ts.size() && ts[k + 1] <= near_end; ++k)
      if (ts[k + 1] - ts[k] > kPieceTol && inside(a + (0.5 * (ts[k] + ts[k + 1])) * r)) return true;
    collect(1.0 - near_end, 1.0);
    for (std::size_t k = ts.size() - 1; k > 0 && ts[k - 1] >= 1.0 - near_end; --k)
      if (ts[k] - ts[k - 1] > kPieceTol && inside(a + (0.5 * (ts[k - 1] + ts[k])) * r)) return true;
  }
  collect(0.0, 1.0);
  return any_piece_inside(a, r, ts, inside);
}

}  // namespace endure
