// endure._endure.rps: the numeric kernels behind the Robotarium drop-in packages endure.rps (V2)
// and endure.rps_v1 (docs/rps.md). Arrays are in the Robotarium's layout, one column per robot:
// poses 3 x N (x, y, theta), unicycle commands 2 x N (v, omega), SI points and velocities 2 x N.
// Kinematics come from src/endure/motion; the barrier kernels (bind_rps_barrier.cpp) solve the QP
// exactly with the Goldfarb-Idnani solver of src/endure/safety. Formulas keep the reference's order
// (robotarium-model.md §2-§5) so that unconstrained answers match it to the last bit or two.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include "bind_rps_arrays.hpp"
#include "bindings.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/motion/robotarium_profile.hpp"

namespace endure::python {

using namespace rps_detail;

namespace {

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
  bind_rps_barrier(m);
  m.def("si_position_controller", &si_position_controller, py::arg("states"), py::arg("poses"),
        py::arg("x_gain"), py::arg("y_gain"), py::arg("limit"), py::arg("v1"),
        "SI position controller: 2 x N velocities");
  m.def("si_to_uni_dynamics", &si_to_uni_dynamics, py::arg("dxi"), py::arg("states"),
        py::arg("gain"), py::arg("limit"), py::arg("v1"),
        "SI velocities to unicycle commands: 2 x N");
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
