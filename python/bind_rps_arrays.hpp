// Shared by the kernels of endure._endure.rps (bind_rps.cpp, bind_rps_barrier.cpp): array
// checks and the two Robotarium profiles. Not part of the module's interface.
#pragma once

#include <string>

#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "endure/motion/robotarium_profile.hpp"

namespace endure::python::rps_detail {

using Matrix = py::array_t<double, py::array::c_style | py::array::forcecast>;
using OutMatrix = py::array_t<double, py::array::c_style>;

// A 2-D float64 input of `rows` rows (any column count unless `cols` >= 0), as C-contiguous.
inline Matrix as_matrix(const py::handle& object, py::ssize_t rows, const char* name,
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
inline double* writable(py::array& a, py::ssize_t rows, py::ssize_t cols, const char* name) {
  if (!py::isinstance<py::array_t<double>>(a) || !(a.flags() & py::array::c_style) ||
      !a.writeable() || a.ndim() != 2 || a.shape(0) != rows || a.shape(1) != cols)
    throw py::value_error(std::string(name) + ": expected a writeable C-contiguous float64 " +
                          std::to_string(rows) + " x " + std::to_string(cols) + " array");
  return static_cast<double*>(a.mutable_data());
}

inline const RobotariumProfile& profile_of(bool v2) {
  static const RobotariumProfile v1_profile = robotarium_v1();
  static const RobotariumProfile v2_profile = robotarium_v2();
  return v2 ? v2_profile : v1_profile;
}

}  // namespace endure::python::rps_detail
