// endure._endure.rps: the numeric kernels behind the Robotarium drop-in packages endure.rps (V2)
// and endure.rps_v1 (docs/rps.md). Arrays are in the Robotarium's layout, one column per robot:
// poses 3 x N (x, y, theta), unicycle commands 2 x N (v, omega), SI points and velocities 2 x N.
// Kinematics come from src/endure/motion, the barrier QP is solved exactly by the
// Goldfarb-Idnani solver of src/endure/safety. Formulas keep the reference's operation order
// (robotarium-model.md §2-§5) so that unconstrained answers match it to the last bit or two.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/safety/qp_solver.hpp"

namespace endure::python {

namespace {

using Matrix = py::array_t<double, py::array::c_style | py::array::forcecast>;
using OutMatrix = py::array_t<double, py::array::c_style>;

// A 2-D float64 input of `rows` rows (any column count unless `cols` >= 0), as C-contiguous.
Matrix as_matrix(const py::handle& object, py::ssize_t rows, const char* name,
                 py::ssize_t cols = -1) {
  Matrix m = Matrix::ensure(object);
  if (!m) throw py::type_error(std::string(name) + ": expected a numeric array");
  if (m.ndim() != 2 || m.shape(0) != rows || (cols >= 0 && m.shape(1) != cols)) {
    std::string want = std::to_string(rows) + " x " + (cols >= 0 ? std::to_string(cols) : "N");
    std::string got;
    for (py::ssize_t d = 0; d < m.ndim(); ++d) got += (d ? " x " : "") + std::to_string(m.shape(d));
    throw py::value_error(std::string(name) + ": expected a " + want + " array, got " +
                          (got.empty() ? "a scalar" : got));
  }
  return m;
}

// An array the kernel writes into: float64, C-contiguous, writeable, of the given shape.
double* writable(py::array& a, py::ssize_t rows, py::ssize_t cols, const char* name) {
  if (!py::isinstance<py::array_t<double>>(a) || !(a.flags() & py::array::c_style) ||
      !a.writeable() || a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(std::string(name) + ": expected a writeable C-contiguous float64 " +
                          std::to_string(rows) + " x " + std::to_string(cols) + " array");
  return static_cast<double*>(a.mutable_data());
}

const RobotariumProfile& profile_of(bool v2) {
  static const RobotariumProfile v1_profile = robotarium_v1();
  static const RobotariumProfile v2_profile = robotarium_v2();
  return v2 ? v2_profile : v1_profile;
}

// ---- The SI barrier QP (robotarium-model.md §5.1-§5.3) -----------------------------------------

struct SiBarrier {
  double safety_radius_m = 0.15;
  double gain = 100.0;
  // v1's "...certificate2": pairs already closer than Ds use this gain instead (0: gain).
  double unsafe_gain = 0.0;
  // V2's octagon speed rows: the +x row's bound, then the other seven's.
  bool octagon = false;
  double first_bound_mps = 0.0;
  double other_bound_mps = 0.0;
  // Boundary rows [x_min, x_max, y_min, y_max], margin Ds/2 and gain 0.4 gamma.
  bool boundary = false;
  double box[4] = {0, 0, 0, 0};
  // v1 writes the lower walls' distance as (-min - Ds/2) + p, V2 as (p - min) - Ds/2.
  bool v1_order = false;
};

// One solver and row buffers for every call (the GIL serialises callers).
struct BarrierWork {
  QpSolver solver;
  std::vector<double> a, b, g, x;
};
BarrierWork& work() {
  static BarrierWork w;
  return w;
}

double cube(double t) {
  return std::pow(t, 3.0);  // numpy's h**3 on a float64 is C pow
}

// Solves min |u - u_hat|^2 s.t. the barrier's rows, over n robots' SI velocities. `points` and
// `u` are interleaved (x0, y0, x1, y1, ...); u holds u_hat on entry and the answer on return
// (the solver's last iterate when the QP is infeasible). Returns the solver's status.
//
// With the octagon rows every feasible velocity is at most the octagon's circumradius, so a
// pair or boundary row whose bound exceeds the most its left side can reach over that set is
// slack at every feasible point: it is left out, which leaves the optimum unchanged and the
// reference's row order among the rows kept. Without octagon rows (v1) every row is built.
QpStatus solve_si_barrier(const SiBarrier& p, int n, const double* points, double* u) {
  BarrierWork& w = work();
  const int vars = 2 * n;
  const int most_rows = n * (n - 1) / 2 + (p.boundary ? 4 * n : 0) + (p.octagon ? 8 * n : 0);
  w.a.resize(static_cast<size_t>(most_rows) * vars);
  w.b.resize(most_rows);
  w.g.resize(vars);
  w.x.resize(vars);
  // A hair above the circumradius, so rounding cannot drop a row that might bind.
  const double speed_bound = p.octagon ? std::max(p.first_bound_mps, p.other_bound_mps) /
                                             std::cos(kPi / 8.0) * (1.0 + 1e-9)
                                       : std::numeric_limits<double>::infinity();
  int row = 0;
  const auto new_row = [&](double bound) {
    double* a = &w.a[static_cast<size_t>(row) * vars];
    std::fill(a, a + vars, 0.0);
    w.b[row++] = bound;
    return a;
  };
  const double ds2 = p.safety_radius_m * p.safety_radius_m;
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = points[2 * i] - points[2 * j];
      const double dy = points[2 * i + 1] - points[2 * j + 1];
      const double h = (dx * dx + dy * dy) - ds2;
      const bool unsafe = p.unsafe_gain > 0.0 && !(h >= 0.0);
      const double bound = (unsafe ? p.unsafe_gain : p.gain) * cube(h);
      // |-2 d'(u_i - u_j)| <= 4 |d| speed_bound
      if (bound > 4.0 * std::sqrt(dx * dx + dy * dy) * speed_bound) continue;
      double* a = new_row(bound);
      a[2 * i] = -2.0 * dx;
      a[2 * i + 1] = -2.0 * dy;
      a[2 * j] = 2.0 * dx;
      a[2 * j + 1] = 2.0 * dy;
    }
  }
  if (p.boundary) {
    const double k = 0.4 * p.gain;
    const double m = p.safety_radius_m / 2.0;
    for (int r = 0; r < n; ++r) {
      const double x = points[2 * r];
      const double y = points[2 * r + 1];
      const double low_y = p.v1_order ? (-p.box[2] - m) + y : (y - p.box[2]) - m;
      const double low_x = p.v1_order ? (-p.box[0] - m) + x : (x - p.box[0]) - m;
      const double walls[4][3] = {{1.0, 1.0, k * cube((p.box[3] - m) - y)},
                                  {1.0, -1.0, k * cube(low_y)},
                                  {0.0, 1.0, k * cube((p.box[1] - m) - x)},
                                  {0.0, -1.0, k * cube(low_x)}};
      for (const auto& wall : walls) {
        if (wall[2] > speed_bound) continue;  // |u_x|, |u_y| <= speed_bound
        new_row(wall[2])[2 * r + static_cast<int>(wall[0])] = wall[1];
      }
    }
  }
  if (p.octagon) {
    const double s = 1.0 / std::sqrt(2.0);
    const double normals[8][2] = {{1, 0},  {s, s},   {0, 1},  {-s, s},
                                  {-1, 0}, {-s, -s}, {0, -1}, {s, -s}};
    for (int r = 0; r < n; ++r) {
      for (int k = 0; k < 8; ++k) {
        double* a = new_row(k == 0 ? p.first_bound_mps : p.other_bound_mps);
        a[2 * r] = normals[k][0];
        a[2 * r + 1] = normals[k][1];
      }
    }
  }
  for (int v = 0; v < vars; ++v) w.g[v] = -u[v];
  const DenseQp qp{vars,
                   row,
                   {},
                   {w.g.data(), static_cast<size_t>(vars)},
                   {w.a.data(), static_cast<size_t>(row) * vars},
                   {w.b.data(), static_cast<size_t>(row)}};
  const QpResult result = w.solver.solve_scaled_identity(1.0, qp, w.x);
  for (int v = 0; v < vars; ++v) u[v] = w.x[v];
  return result.status;
}

const char* status_name(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNotConvex:
      return "not convex";
  }
  return "unknown";
}

SiBarrier si_barrier_of(double safety_radius, double gain, double unsafe_gain,
                        const py::object& octagon, const py::object& boundary, bool v1_order) {
  SiBarrier p;
  p.safety_radius_m = safety_radius;
  p.gain = gain;
  p.unsafe_gain = unsafe_gain;
  p.v1_order = v1_order;
  if (!octagon.is_none()) {
    const auto bounds = octagon.cast<std::pair<double, double>>();
    p.octagon = true;
    p.first_bound_mps = bounds.first;
    p.other_bound_mps = bounds.second;
  }
  if (!boundary.is_none()) {
    Matrix box = Matrix::ensure(boundary);
    if (!box || box.size() != 4)
      throw py::value_error("boundary_points: expected 4 numbers [x_min, x_max, y_min, y_max]");
    p.boundary = true;
    for (int k = 0; k < 4; ++k) p.box[k] = box.data()[k];
  }
  return p;
}

// v1: SI velocities whose norm exceeds `limit` are scaled down to it, in the caller's array
// when it is a writeable float64 one (the reference's dxi[:, i] *= limit/norm).
void prescale(py::array& dxi, double* u, int n, double limit) {
  const bool in_place = py::isinstance<py::array_t<double>>(dxi) && dxi.writeable();
  auto view = in_place ? std::optional(dxi.mutable_unchecked<double, 2>()) : std::nullopt;
  for (int r = 0; r < n; ++r) {
    const double norm = std::sqrt(u[2 * r] * u[2 * r] + u[2 * r + 1] * u[2 * r + 1]);
    if (norm > limit) {
      const double k = limit / norm;
      u[2 * r] *= k;
      u[2 * r + 1] *= k;
      if (view) {
        (*view)(0, r) = u[2 * r];
        (*view)(1, r) = u[2 * r + 1];
      }
    }
  }
}

// si_barrier(dxi, x, safety_radius, gain, octagon=None, boundary=None, prescale_limit=0,
// v1_order=False, unsafe_gain=0) -> (2 x N velocities, status)
py::tuple si_barrier(const py::object& dxi_object, const py::object& x_object, double safety_radius,
                     double gain, const py::object& octagon, const py::object& boundary,
                     double prescale_limit, bool v1_order, double unsafe_gain) {
  const Matrix dxi = as_matrix(dxi_object, 2, "dxi");
  const int n = static_cast<int>(dxi.shape(1));
  const Matrix x = as_matrix(x_object, 2, "x", n);
  const SiBarrier p = si_barrier_of(safety_radius, gain, unsafe_gain, octagon, boundary, v1_order);
  std::vector<double> points(2 * n), u(2 * n);
  for (int r = 0; r < n; ++r) {
    points[2 * r] = x.at(0, r);
    points[2 * r + 1] = x.at(1, r);
    u[2 * r] = dxi.at(0, r);
    u[2 * r + 1] = dxi.at(1, r);
  }
  if (prescale_limit > 0.0) {
    py::array caller = py::reinterpret_borrow<py::array>(dxi_object);
    prescale(caller, u.data(), n, prescale_limit);
  }
  const QpStatus status = solve_si_barrier(p, n, points.data(), u.data());
  OutMatrix out({py::ssize_t{2}, py::ssize_t{n}});
  auto o = out.mutable_unchecked<2>();
  for (int r = 0; r < n; ++r) {
    o(0, r) = u[2 * r];
    o(1, r) = u[2 * r + 1];
  }
  return py::make_tuple(out, status_name(status));
}

// uni_barrier(dxu, x, projection_distance, safety_radius, gain, v2, octagon=None, boundary=None,
// obstacles=None, prescale_limit=0, omega_limit=0, unsafe_gain=0) -> (2 x N commands, status)
// The unicycle wrapper: commands and poses to the look-ahead point, the SI barrier (with any
// obstacle points as extra agents of zero nominal velocity), and back (§5.2, §6).
py::tuple uni_barrier(const py::object& dxu_object, const py::object& x_object, double d,
                      double safety_radius, double gain, bool v2, const py::object& octagon,
                      const py::object& boundary, const py::object& obstacles,
                      double prescale_limit, double omega_limit, double unsafe_gain) {
  const Matrix dxu = as_matrix(dxu_object, 2, "dxu");
  const int n = static_cast<int>(dxu.shape(1));
  const Matrix x = as_matrix(x_object, 3, "x", n);
  int m = 0;
  Matrix obs;
  if (!obstacles.is_none()) {
    obs = as_matrix(obstacles, 2, "obstacles");
    m = static_cast<int>(obs.shape(1));
  }
  const SiBarrier p = si_barrier_of(safety_radius, gain, unsafe_gain, octagon, boundary, !v2);
  const int total = n + m;
  std::vector<double> points(2 * total), u(2 * total, 0.0);
  for (int r = 0; r < n; ++r) {
    const Pose pose{x.at(0, r), x.at(1, r), x.at(2, r)};
    const Vec2 xi = uni_to_si_state(pose, d);
    const Vec2 dxi = uni_to_si_velocity({dxu.at(0, r), dxu.at(1, r)}, pose.theta, d);
    points[2 * r] = xi.x;
    points[2 * r + 1] = xi.y;
    u[2 * r] = dxi.x;
    u[2 * r + 1] = dxi.y;
  }
  for (int k = 0; k < m; ++k) {
    points[2 * (n + k)] = obs.at(0, k);
    points[2 * (n + k) + 1] = obs.at(1, k);
  }
  if (prescale_limit > 0.0) {
    for (int r = 0; r < total; ++r) {
      const double norm = std::sqrt(u[2 * r] * u[2 * r] + u[2 * r + 1] * u[2 * r + 1]);
      if (norm > prescale_limit) {
        const double k = prescale_limit / norm;
        u[2 * r] *= k;
        u[2 * r + 1] *= k;
      }
    }
  }
  const QpStatus status = solve_si_barrier(p, total, points.data(), u.data());
  OutMatrix out({py::ssize_t{2}, py::ssize_t{n}});
  auto o = out.mutable_unchecked<2>();
  const RobotariumVersion version = v2 ? RobotariumVersion::kV2 : RobotariumVersion::kV1;
  for (int r = 0; r < n; ++r) {
    const Twist t =
        si_to_uni_mapping({u[2 * r], u[2 * r + 1]}, x.at(2, r), d, omega_limit, version);
    o(0, r) = t.v;
    o(1, r) = t.omega;
  }
  return py::make_tuple(out, status_name(status));
}

// qp(H, f, A, b) -> (x, status): minimise 0.5 x'Hx + f'x subject to A x <= b, exactly.
py::tuple dense_qp(const py::object& h_object, const py::object& f_object,
                   const py::object& a_object, const py::object& b_object) {
  Matrix f = Matrix::ensure(f_object);
  if (!f) throw py::type_error("f: expected a numeric array");
  const auto n = static_cast<py::ssize_t>(f.size());
  const Matrix h = as_matrix(h_object, n, "H", n);
  Matrix b = Matrix::ensure(b_object);
  if (!b) throw py::type_error("b: expected a numeric array");
  const auto m = static_cast<py::ssize_t>(b.size());
  const Matrix a = m > 0 ? as_matrix(a_object, m, "A", n) : Matrix();
  QpSolver solver;
  std::vector<double> x(n);
  const DenseQp qp{static_cast<int>(n),
                   static_cast<int>(m),
                   {h.data(), static_cast<size_t>(n * n)},
                   {f.data(), static_cast<size_t>(n)},
                   {m > 0 ? a.data() : nullptr, static_cast<size_t>(m * n)},
                   {b.data(), static_cast<size_t>(m)}};
  const QpResult result = solver.solve(qp, x);
  OutMatrix out(n);
  for (py::ssize_t k = 0; k < n; ++k) out.mutable_at(k) = x[k];
  return py::make_tuple(out, status_name(result.status));
}

// ---- Controllers and mappings (robotarium-model.md §6, §7) -------------------------------------

// si_position_controller(states, goals, kx, ky, limit, v1) -> 2 x N: diag(kx, ky)(goals -
// states), each column above `limit` scaled to it (v1 dx * (limit/|dx|), V2 limit dx / |dx|).
OutMatrix si_position_controller(const py::object& states_object, const py::object& goals_object,
                                 double kx, double ky, double limit, bool v1) {
  const Matrix states = as_matrix(states_object, 2, "states");
  const auto n = states.shape(1);
  const Matrix goals = as_matrix(goals_object, 2, "poses", n);
  OutMatrix out({py::ssize_t{2}, n});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < n; ++r) {
    double dx = kx * (goals.at(0, r) - states.at(0, r));
    double dy = ky * (goals.at(1, r) - states.at(1, r));
    const double norm = std::sqrt(dx * dx + dy * dy);
    if (norm > limit) {
      if (v1) {
        const double k = limit / norm;
        dx *= k;
        dy *= k;
      } else {
        dx = (limit * dx) / norm;
        dy = (limit * dy) / norm;
      }
    }
    o(0, r) = dx;
    o(1, r) = dy;
  }
  return out;
}

// si_to_uni_dynamics(dxi, states, gain, limit, v1) -> 2 x N: v = gain (cos dx + sin dy),
// omega = limit atan2(-sin dx + cos dy, .) / (pi/2), `.` being v (v1) or the bare projection.
OutMatrix si_to_uni_dynamics(const py::object& dxi_object, const py::object& states_object,
                             double gain, double limit, bool v1) {
  const Matrix dxi = as_matrix(dxi_object, 2, "dxi");
  const auto n = dxi.shape(1);
  const Matrix states = as_matrix(states_object, 3, "states", n);
  OutMatrix out({py::ssize_t{2}, n});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < n; ++r) {
    const double c = std::cos(states.at(2, r));
    const double s = std::sin(states.at(2, r));
    const double dx = dxi.at(0, r), dy = dxi.at(1, r);
    const double along = c * dx + s * dy;
    const double across = (-s) * dx + c * dy;
    const double v = gain * along;
    o(0, r) = v;
    o(1, r) = limit * std::atan2(across, v1 ? v : along) / (kPi / 2.0);
  }
  return out;
}

// ---- Simulator step (robotarium-model.md §2-§4) ------------------------------------------------

// Boundary, collision and actuator tests of `_validate` on pre-step poses and unthresholded
// commands. Fills `outside` (per robot) and `pairs` (colliding i < j, flattened) and returns
// whether any wheel command exceeds the limit.
bool validate(const double* poses, const double* vel, int n, const RobotariumProfile& profile,
              std::vector<std::uint8_t>& outside, std::vector<std::int32_t>& pairs) {
  outside.assign(n, 0);
  pairs.clear();
  std::vector<Vec2> centres(n);
  const double off = profile.collision_offset_m;
  for (int r = 0; r < n; ++r) {
    const double x = poses[r];
    const double y = poses[n + r];
    const double th = poses[2 * n + r];
    outside[r] = x < profile.boundary_x_min_m || x > profile.boundary_x_max_m ||
                 y < profile.boundary_y_min_m || y > profile.boundary_y_max_m;
    centres[r] = {x + off * std::cos(th), y + off * std::sin(th)};
  }
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = centres[i].x - centres[j].x;
      const double dy = centres[i].y - centres[j].y;
      if (std::sqrt(dx * dx + dy * dy) <= profile.collision_diameter_m) {
        pairs.push_back(i);
        pairs.push_back(j);
      }
    }
  }
  bool actuator = false;
  for (int r = 0; r < n && !actuator; ++r)
    actuator = exceeds_wheel_limits({vel[r], vel[n + r]}, profile);
  return actuator;
}

// Thresholds the commands in place and integrates the poses in place, as step() does.
void integrate(double* poses, double* vel, int n, const RobotariumProfile& profile) {
  std::vector<Pose> p(n);
  std::vector<Twist> u(n);
  for (int r = 0; r < n; ++r) {
    p[r] = {poses[r], poses[n + r], poses[2 * n + r]};
    u[r] = {vel[r], vel[n + r]};
  }
  step_unicycles(p, u, profile);
  for (int r = 0; r < n; ++r) {
    poses[r] = p[r].x;
    poses[n + r] = p[r].y;
    poses[2 * n + r] = p[r].theta;
    const Twist t = threshold_twist(u[r], profile);
    vel[r] = t.v;
    vel[n + r] = t.omega;
  }
}

// step(poses, velocities, v2, validate) -> (outside: uint8[N], pairs: int32[K, 2], actuator)
// or None when not validating. poses and velocities are updated in place.
py::object step(py::array& poses_array, py::array& velocities_array, bool v2, bool check) {
  const auto n = poses_array.ndim() == 2 ? poses_array.shape(1) : 0;
  double* poses = writable(poses_array, 3, n, "poses");
  double* vel = writable(velocities_array, 2, n, "velocities");
  const RobotariumProfile& profile = profile_of(v2);
  py::object report = py::none();
  if (check) {
    std::vector<std::uint8_t> outside;
    std::vector<std::int32_t> pairs;
    const bool actuator = validate(poses, vel, static_cast<int>(n), profile, outside, pairs);
    py::array_t<std::uint8_t> out_mask(n);
    std::copy(outside.begin(), outside.end(), out_mask.mutable_data());
    py::array_t<std::int32_t> out_pairs(
        {static_cast<py::ssize_t>(pairs.size() / 2), py::ssize_t{2}});
    std::copy(pairs.begin(), pairs.end(), out_pairs.mutable_data());
    report = py::make_tuple(out_mask, out_pairs, actuator);
  }
  integrate(poses, vel, static_cast<int>(n), profile);
  return report;
}

// step_v2(poses, velocities, velocities_old, validate) -> (outside_any, pairs, actuator) counts.
// V2's step without per-robot detail: the three increments of its error dictionary.
py::tuple step_v2(py::array& poses_array, py::array& velocities_array, py::array& old_array,
                  bool check) {
  const auto n = poses_array.ndim() == 2 ? poses_array.shape(1) : 0;
  double* poses = writable(poses_array, 3, n, "poses");
  double* vel = writable(velocities_array, 2, n, "velocities");
  double* old = writable(old_array, 2, n, "velocities_old");
  const RobotariumProfile& profile = profile_of(true);
  int outside_any = 0, pair_count = 0, actuator = 0;
  if (check) {
    std::vector<std::uint8_t> outside;
    std::vector<std::int32_t> pairs;
    actuator = validate(poses, vel, static_cast<int>(n), profile, outside, pairs) ? 1 : 0;
    for (auto o : outside) outside_any |= o;
    pair_count = static_cast<int>(pairs.size() / 2);
  }
  integrate(poses, vel, static_cast<int>(n), profile);
  std::copy(vel, vel + 2 * n, old);
  return py::make_tuple(outside_any, pair_count, actuator);
}

// ---- V2 sensor models (robotarium.py simulate_*) -----------------------------------------------

constexpr double kTwoPi = 2.0 * kPi;

// Python's float modulo (numpy.mod): the result takes the divisor's sign.
double floor_mod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0) {
    if ((b < 0.0) != (r < 0.0)) r += b;
  } else {
    r = std::copysign(0.0, b);
  }
  return r;
}

// sensors_v2(poses, velocities, velocities_old, noise, encoders, accelerations, gyros,
// magnetic_fields, orientations): one step of encoder, IMU and compass readings from 12 N
// standard normals drawn in the reference's order (encoders 2N, accelerometer 3N, gyro 3N,
// magnetometer 3N, orientation N).
// The readings of one step into enc (2 x n), acc, gyro, mag (3 x n) and orient (n), from the
// thresholded commands `vel`, the previous ones `old`, the post-step poses and 12 n normals.
void simulate_sensors(const double* poses, const double* vel, const double* old, const double* z,
                      py::ssize_t n, double* enc, double* acc, double* gyro, double* mag,
                      double* orient) {
  const RobotariumProfile& profile = profile_of(true);
  const double dt = profile.dt_s;
  const double counts_per_rev = 28.0, gear = 100.37, enc_std = 0.25;
  const double imu[2] = {0.0594 - 0.00319, 0.0344628 - 0.0475};
  const double acc_std[3] = {0.012929, 0.012127, 0.052979};
  const double gyro_std[3] = {0.001663, 0.001216, 0.002372};
  const double mag_std[3] = {3.275843, 2.365798, 5.232685};
  const double mag_z = -39.8594, mag_xy = 6.0712, orient_std = 0.310830;
  const double* za = z + 2 * n;
  const double* zg = z + 5 * n;
  const double* zm = z + 8 * n;
  const double* zo = z + 11 * n;
  for (py::ssize_t r = 0; r < n; ++r) {
    const double v = vel[r], w = vel[n + r];
    const WheelSpeeds wheels = unicycle_to_wheels({v, w}, profile);
    const double dxdd[2] = {wheels.left_radps, wheels.right_radps};
    for (int k = 0; k < 2; ++k) {
      double delta = dxdd[k] * dt * counts_per_rev * gear / kTwoPi;
      const double counts = std::max(std::abs(delta), 1.0);
      delta += enc_std * std::sqrt(counts) * z[k * n + r];
      enc[k * n + r] += std::nearbyint(delta);
    }
    const double linear = (v - old[r]) / dt;
    const double angular = (w - old[n + r]) / dt;
    const double w2 = w * w;
    const double body[3] = {((linear + -angular * imu[1]) + -w2 * imu[0]) + 0.0,
                            ((0.0 + angular * imu[0]) + -w2 * imu[1]) + 0.0,
                            ((0.0 + 0.0) + 0.0) + -9.81};
    const double th = poses[2 * n + r];
    const double field[3] = {mag_xy * std::cos(th), -mag_xy * std::sin(th), mag_z * 1.0};
    for (int k = 0; k < 3; ++k) {
      acc[k * n + r] = body[k] + acc_std[k] * za[k * n + r];
      gyro[k * n + r] = (k == 2 ? w : 0.0) + gyro_std[k] * zg[k * n + r];
      mag[k * n + r] = field[k] + mag_std[k] * zm[k * n + r];
    }
    orient[r] = floor_mod(th * (180.0 / kPi) + orient_std * zo[r], 360.0);
  }
}

double* writable_vector(py::array& a, py::ssize_t n, const char* name) {
  if (!py::isinstance<py::array_t<double>>(a) || a.size() != n || !a.writeable() ||
      !(a.flags() & py::array::c_style))
    throw py::value_error(std::string(name) + ": expected a writeable float64 array of N");
  return static_cast<double*>(a.mutable_data());
}

const double* normals(const Matrix& noise, py::ssize_t n) {
  if (noise.size() != 12 * n) throw py::value_error("noise: expected 12 N normals");
  return noise.data();
}

// sensors_v2(poses, velocities, velocities_old, noise, encoders, accelerations, gyros,
// magnetic_fields, orientations): one step of encoder, IMU and compass readings from 12 N
// standard normals drawn in the reference's order (encoders 2N, accelerometer 3N, gyro 3N,
// magnetometer 3N, orientation N).
void sensors_v2(const py::object& poses_object, const py::object& vel_object,
                const py::object& old_object, const py::object& noise_object, py::array& enc_array,
                py::array& acc_array, py::array& gyro_array, py::array& mag_array,
                py::array& orient_array) {
  const Matrix poses = as_matrix(poses_object, 3, "poses");
  const auto n = poses.shape(1);
  const Matrix vel = as_matrix(vel_object, 2, "velocities", n);
  const Matrix old = as_matrix(old_object, 2, "velocities_old", n);
  const Matrix noise = Matrix::ensure(noise_object);
  if (!noise) throw py::type_error("noise: expected a numeric array");
  simulate_sensors(poses.data(), vel.data(), old.data(), normals(noise, n), n,
                   writable(enc_array, 2, n, "encoders"),
                   writable(acc_array, 3, n, "accelerations"), writable(gyro_array, 3, n, "gyros"),
                   writable(mag_array, 3, n, "magnetic_fields"),
                   writable_vector(orient_array, n, "orientations"));
}

// step_sensors_v2(poses, velocities, velocities_old, validate, noise, encoders, accelerations,
// gyros, magnetic_fields, orientations) -> step_v2's counts: the step, then the sensor models,
// in one call (for a robotarium without distance sensors, whose draws would come between).
py::tuple step_sensors_v2(py::array& poses_array, py::array& velocities_array, py::array& old_array,
                          bool check, const py::object& noise_object, py::array& enc_array,
                          py::array& acc_array, py::array& gyro_array, py::array& mag_array,
                          py::array& orient_array) {
  py::tuple counts = step_v2(poses_array, velocities_array, old_array, check);
  const auto n = poses_array.shape(1);
  const Matrix noise = Matrix::ensure(noise_object);
  if (!noise) throw py::type_error("noise: expected a numeric array");
  simulate_sensors(static_cast<const double*>(poses_array.data()),
                   static_cast<const double*>(velocities_array.data()),
                   static_cast<const double*>(old_array.data()), normals(noise, n), n,
                   writable(enc_array, 2, n, "encoders"),
                   writable(acc_array, 3, n, "accelerations"), writable(gyro_array, 3, n, "gyros"),
                   writable(mag_array, 3, n, "magnetic_fields"),
                   writable_vector(orient_array, n, "orientations"));
  return counts;
}

}  // namespace

void bind_rps(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "rps", "Numeric kernels of the Robotarium drop-ins endure.rps and endure.rps_v1");
  m.def("si_barrier", &si_barrier, py::arg("dxi"), py::arg("x"), py::arg("safety_radius"),
        py::arg("gain"), py::arg("octagon") = py::none(), py::arg("boundary") = py::none(),
        py::arg("prescale_limit") = 0.0, py::arg("v1_order") = false, py::arg("unsafe_gain") = 0.0,
        "SI barrier QP at its exact optimum: (2 x N velocities, status)");
  m.def("uni_barrier", &uni_barrier, py::arg("dxu"), py::arg("x"), py::arg("projection_distance"),
        py::arg("safety_radius"), py::arg("gain"), py::arg("v2"), py::arg("octagon") = py::none(),
        py::arg("boundary") = py::none(), py::arg("obstacles") = py::none(),
        py::arg("prescale_limit") = 0.0, py::arg("omega_limit") = 0.0, py::arg("unsafe_gain") = 0.0,
        "Unicycle barrier through the look-ahead point: (2 x N commands, status)");
  m.def("si_position_controller", &si_position_controller, py::arg("states"), py::arg("poses"),
        py::arg("x_gain"), py::arg("y_gain"), py::arg("limit"), py::arg("v1"),
        "SI position controller: 2 x N velocities");
  m.def("si_to_uni_dynamics", &si_to_uni_dynamics, py::arg("dxi"), py::arg("states"),
        py::arg("gain"), py::arg("limit"), py::arg("v1"),
        "SI velocities to unicycle commands: 2 x N");
  m.def("qp", &dense_qp, py::arg("H"), py::arg("f"), py::arg("A"), py::arg("b"),
        "min 0.5 x'Hx + f'x s.t. A x <= b, exactly: (x, status)");
  m.def("step", &step, py::arg("poses"), py::arg("velocities"), py::arg("v2"), py::arg("validate"),
        "One simulator step in place; with validate, (outside[N], pairs[K,2], actuator)");
  m.def("step_v2", &step_v2, py::arg("poses"), py::arg("velocities"), py::arg("velocities_old"),
        py::arg("validate"),
        "V2 step in place: (any robot outside, colliding pairs, actuator exceeded)");
  m.def("sensors_v2", &sensors_v2, py::arg("poses"), py::arg("velocities"),
        py::arg("velocities_old"), py::arg("noise"), py::arg("encoders"), py::arg("accelerations"),
        py::arg("gyros"), py::arg("magnetic_fields"), py::arg("orientations"),
        "V2 encoder, IMU and compass readings of one step, in place");
  m.def("step_sensors_v2", &step_sensors_v2, py::arg("poses"), py::arg("velocities"),
        py::arg("velocities_old"), py::arg("validate"), py::arg("noise"), py::arg("encoders"),
        py::arg("accelerations"), py::arg("gyros"), py::arg("magnetic_fields"),
        py::arg("orientations"), "step_v2 then sensors_v2, in one call");
}

}  // namespace endure::python
