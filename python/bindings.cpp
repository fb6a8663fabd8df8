// The extension module endure._endure: bad input as endure.InputError, `run`, and the parts
// bound in bind_*.cpp. The pure-Python package endure/ wraps it (docs/python.md).
#include "bindings.hpp"

#include <pybind11/stl.h>

#include "endure/core/errors.hpp"
#include "endure/experiments/runner.hpp"
#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "endure/metrics/run_metrics.hpp"

namespace endure::python {

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::string path_of(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

std::vector<std::string> override_assignments(const py::handle& overrides) {
  return py::module_::import("endure._convert")
      .attr("override_assignments")(overrides)
      .cast<std::vector<std::string>>();
}

ScenarioStart scenario_start(const py::handle& scenario) {
  if (scenario.is_none()) return {paper_scenario_def(), "<embedded paper scenario>"};
  if (py::isinstance<PyScenario>(scenario)) {
    const auto& s = scenario.cast<const PyScenario&>();
    return {s.scenario.def(), s.source};
  }
  if (py::isinstance<py::str>(scenario)) {
    const auto path = scenario.cast<std::string>();
    return {load_scenario_file(path), path};
  }
  throw py::type_error("scenario: expected None, a path or an endure.Scenario, got " +
                       py::repr(scenario).cast<std::string>());
}

Scenario run_scenario(const py::handle& scenario, const std::vector<std::string>& overrides,
                      const std::string& policy, std::int64_t seed, std::int64_t iterations) {
  ScenarioStart start = scenario_start(scenario);
  return make_command_scenario(std::move(start.def), start.source, overrides,
                               run_option_flags(policy, seed, iterations));
}

namespace {

// endure.InputError(ValueError): the message is the CLI's lines (file: key: what is wrong), one
// per problem; `problems` holds them as (file, key, message) tuples.
void register_input_error(py::module_& m) {
  static py::exception<InputError> type(m, "InputError", PyExc_ValueError);
  type.doc() =
      "Bad input: a scenario, override, sweep file or recording that endure refuses.\n\n"
      "str(error) is what `endure` prints (without its 'endure: error: ' prefix), one line per\n"
      "problem; error.problems is a list of (file, key, message) tuples.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      std::string text;
      py::list problems;
      for (const InputProblem& problem : e.problems()) {
        if (!text.empty()) text += "\n";
        text += problem.to_string();
        problems.append(py::make_tuple(problem.file, problem.key, problem.message));
      }
      py::object error = py::reinterpret_borrow<py::object>(type)(text);
      error.attr("problems") = problems;
      PyErr_SetObject(type.ptr(), error.ptr());
    }
  });
}

std::string run_json(const py::object& scenario, const std::string& policy, std::int64_t seed,
                     std::int64_t iterations, const py::object& overrides) {
  const Scenario s =
      run_scenario(scenario, override_assignments(overrides), policy, seed, iterations);
  RunRequest request;
  request.seed = s.def().seed;
  const py::gil_scoped_release release;
  return summary_to_json(run_simulation(s, request));
}

}  // namespace

void init_module(py::module_& m) {
  m.doc() = "endure's C++ core; use the package endure, which wraps it.";
  register_input_error(m);
  m.attr("__version__") = endure_version();
  py::list states;
  for (std::size_t k = 0; k < kRobotStateCount; ++k)
    states.append(std::string(to_string(static_cast<RobotState>(k))));
  m.attr("ROBOT_STATES") = py::tuple(states);
  m.def("run_json", &run_json, py::arg("scenario"), py::arg("policy"), py::arg("seed"),
        py::arg("iterations"), py::arg("overrides"),
        "The text `endure run --json` prints for these inputs (policy '' and seed or iterations\n"
        "-1 leave the scenario's own).");
  bind_scenario(m);
  bind_simulation(m);
  bind_recording(m);
  bind_sweep(m);
  bind_env(m);
  bind_policy(m);
  bind_rps(m);
}

}  // namespace endure::python

PYBIND11_MODULE(_endure, m) {
  endure::python::init_module(m);
}
