// endure.Scenario: load, the embedded paper scenario, overrides with the rules of `--set`,
// canonical TOML out.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "endure/io/scenario_toml.hpp"

namespace endure::python {

namespace {

PyScenario load(const py::object& path_arg) {
  const std::string path = path_of(path_arg);
  return {make_scenario(load_scenario_file(path), path), path};
}

PyScenario paper() {
  return {make_scenario(paper_scenario_def(), "<embedded paper scenario>"),
          "<embedded paper scenario>"};
}

PyScenario from_toml(const std::string& text, const std::string& source) {
  return {make_scenario(parse_scenario_toml(text, source), source), source};
}

PyScenario with_overrides(const PyScenario& s, const py::object& overrides) {
  ScenarioDef def = s.scenario.def();
  apply_overrides(def, override_assignments(overrides));
  return {make_scenario(std::move(def), s.source), s.source};
}

std::string repr(const PyScenario& s) {
  return "<endure.Scenario '" + s.scenario.def().name + "' from " + s.source + ", " +
         std::to_string(s.scenario.robot_count()) + " robots, hash " + s.scenario.hash_hex() + ">";
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"(A validated, immutable scenario.

Make one with Scenario.load(path), Scenario.paper() or Scenario.from_toml(text); derive
others with with_overrides({...}), which takes the keys and values of `endure run --set`.
Bad input raises endure.InputError naming the file, the key and the problem.)")
      .def_static("load", &load, py::arg("path"),
                  "Reads and validates a scenario TOML file (as `endure run PATH`).")
      .def_static("paper", &paper,
                  "The embedded paper scenario (identical to scenarios/paper.toml).")
      .def_static("from_toml", &from_toml, py::arg("text"), py::arg("source") = "<string>",
                  "Parses scenario TOML text; `source` names it in error messages.")
      .def("with_overrides", &with_overrides, py::arg("overrides"),
           R"(A new scenario with overrides applied, in order.

`overrides` maps scenario keys to values, e.g. {"robots.count": 8,
"comms.comm_range_m": 1.5, "policy.name": "greedy", "sites.treasures[2].value": 4},
or is a list of "key=value" strings exactly as `endure run --set` takes them.
Python values become TOML (bool, int, float, str, lists, dicts as inline tables);
a str is passed as written, as on the command line (a bare word for string keys).)")
      .def(
          "to_toml", [](const PyScenario& s) { return to_toml(s.scenario.def()); },
          "Canonical TOML of every key; Scenario.from_toml() of it gives the same scenario.")
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.scenario.def().name; },
          "The scenario's name key.")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.source; },
          "The file (or description) problems are reported against.")
      .def_property_readonly(
          "hash", [](const PyScenario& s) { return s.scenario.hash_hex(); },
          "16 hex digits identifying every value (scenario_hash in results).")
      .def_property_readonly(
          "robot_count", [](const PyScenario& s) { return s.scenario.robot_count(); },
          "Number of robots.")
      .def_property_readonly(
          "iterations", [](const PyScenario& s) { return s.scenario.def().iterations; },
          "Iterations of 0.033 s a run of it takes by default.")
      .def_property_readonly(
          "seed", [](const PyScenario& s) { return s.scenario.def().seed; },
          "The scenario's own seed.")
      .def_property_readonly(
          "policy", [](const PyScenario& s) { return s.scenario.def().policy.name; },
          "The scenario's policy.name.")
      .def("__repr__", &repr)
      .def("__eq__", [](const PyScenario& a,
                        const PyScenario& b) { return a.scenario.hash() == b.scenario.hash(); })
      .def(py::pickle(
          [](const PyScenario& s) { return py::make_tuple(to_toml(s.scenario.def()), s.source); },
          [](const py::tuple& t) {
            return from_toml(t[0].cast<std::string>(), t[1].cast<std::string>());
          }));
}

}  // namespace endure::python
