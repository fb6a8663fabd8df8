// Shared pieces of the endure extension module (endure._endure): the Python scenario object,
// turning a scenario argument into a ScenarioDef the way `endure run` does, and JSON text to
// Python objects. Each bind_*.cpp adds one part of the API to the module.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "endure/scenario/scenario.hpp"

namespace endure::python {

namespace py = pybind11;

/// endure.Scenario: a validated scenario and the name its problems are reported against.
struct PyScenario {
  Scenario scenario;
  std::string source;
};

/// Where `endure run` starts from: None (the embedded paper scenario), a path, or a Scenario.
struct ScenarioStart {
  ScenarioDef def;
  std::string source;
};

/// The def and source name of a scenario argument: None, str (a file, loaded as `endure run
/// FILE` does, validated only after the overrides) or endure.Scenario. Throws InputError.
ScenarioStart scenario_start(const py::handle& scenario);

/// The scenario `endure run [FILE] --set a --set b --policy P --seed S --iterations N` runs:
/// `overrides` then the run options (run_option_flags()), validated. Throws InputError.
Scenario run_scenario(const py::handle& scenario, const std::vector<std::string>& overrides,
                      const std::string& policy, std::int64_t seed, std::int64_t iterations);

/// "key=value" assignments from a Python mapping or sequence (endure._convert).
std::vector<std::string> override_assignments(const py::handle& overrides);

/// A path argument (str or os.PathLike) as text (os.fspath).
std::string path_of(const py::handle& path);

/// Python objects from JSON text (json.loads).
py::object json_loads(const std::string& text);

void init_module(py::module_& m);
void bind_scenario(py::module_& m);
void bind_simulation(py::module_& m);
void bind_recording(py::module_& m);
void bind_sweep(py::module_& m);
void bind_env(py::module_& m);
void bind_policy(py::module_& m);
void bind_rps(py::module_& m);
/// The barrier kernels of the rps submodule `m` (bind_rps_barrier.cpp).
void bind_rps_barrier(py::module_& m);

}  // namespace endure::python
