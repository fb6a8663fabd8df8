// endure._endure.rps's barrier kernels: the SI barrier QP with its octagon and boundary rows, the
// unicycle barrier through the look-ahead point, and a dense QP (robotarium-model.md §5-§6), solved
// exactly by the Goldfarb-Idnani solver of src/endure/safety.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "bind_rps_arrays.hpp"
#include "bindings.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/safety/qp_solver.hpp"

namespace endure::python {

using namespace rps_detail;

namespace {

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

}  // namespace

void bind_rps_barrier(py::module_& m) {
  m.def("si_barrier", &si_barrier, py::arg("dxi"), py::arg("x"), py::arg("safety_radius"),
        py::arg("gain"), py::arg("octagon") = py::none(), py::arg("boundary") = py::none(),
        py::arg("prescale_limit") = 0.0, py::arg("v1_order") = false, py::arg("unsafe_gain") = 0.0,
        "SI barrier QP at its exact optimum: (2 x N velocities, status)");
  m.def("uni_barrier", &uni_barrier, py::arg("dxu"), py::arg("x"), py::arg("projection_distance"),
        py::arg("safety_radius"), py::arg("gain"), py::arg("v2"), py::arg("octagon") = py::none(),
        py::arg("boundary") = py::none(), py::arg("obstacles") = py::none(),
        py::arg("prescale_limit") = 0.0, py::arg("omega_limit") = 0.0, py::arg("unsafe_gain") = 0.0,
        "Unicycle barrier through the look-ahead point: (2 x N commands, status)");
  m.def("qp", &dense_qp, py::arg("H"), py::arg("f"), py::arg("A"), py::arg("b"),
        "min 0.5 x'Hx + f'x s.t. A x <= b, exactly: (x, status)");
}

}  // namespace endure::python
