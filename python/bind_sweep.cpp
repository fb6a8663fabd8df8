// Sweeps and reproduce from Python: the C++ plans (plan_sweep, reproduce_runs) become units of
// work that pickle (the base scenario as TOML text, one run's spec, the runs.csv header), and a
// unit becomes the runs.csv row the CLI writes for that run (runs_csv_fields).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "endure/experiments/reproduce.hpp"
#include "endure/experiments/runner.hpp"
#include "endure/experiments/stats.hpp"
#include "endure/experiments/sweep.hpp"
#include "endure/io/results_csv.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/io/sweep_toml.hpp"
#include "endure/metrics/run.hpp"

namespace endure::python {

namespace {

/// One run as plain values: (index, configuration, overrides, seed, iterations).
using Unit =
    std::tuple<std::size_t, std::string, std::vector<std::string>, std::uint64_t, std::int64_t>;

/// (base scenario TOML, runs.csv header, parameter keys, units in index order).
using Plan =
    std::tuple<std::string, std::vector<std::string>, std::vector<std::string>, std::vector<Unit>>;

constexpr const char* kBaseSource = "<sweep base scenario>";

RunSpec spec_of(const Unit& u) {
  const auto& [index, configuration, overrides, seed, iterations] = u;
  return {index, configuration, overrides, seed, iterations};
}

std::vector<Unit> units_of(const std::vector<RunSpec>& specs) {
  std::vector<Unit> units;
  units.reserve(specs.size());
  for (const RunSpec& s : specs)
    units.emplace_back(s.index, s.configuration, s.overrides, s.seed, s.iterations);
  return units;
}

Plan plan_sweep_file(const py::object& path) {
  const SweepPlan plan = plan_sweep(load_sweep_file(path_of(path)));
  return {to_toml(plan.base), sweep_header(plan.base, plan.runs, plan.parameters), plan.parameters,
          units_of(plan.runs)};
}

Plan plan_reproduce(const py::object& scenario, const py::object& overrides, std::size_t seeds,
                    const std::vector<std::int64_t>& iterations) {
  const Scenario base = run_scenario(scenario, override_assignments(overrides), "", -1, -1);
  ReproduceOptions options;
  options.seeds = seeds;
  options.iterations = iterations;
  // As `endure reproduce`: every configuration is checked before anything runs.
  for (const PaperConfiguration& c : paper_configurations())
    make_run_scenario(base.def(), {0, c.name, c.overrides, 1, iterations.front()}, base.def().name);
  return {to_toml(base.def()), reproduce_runs_header(base.def()), reproduce_parameters(),
          units_of(reproduce_runs(options))};
}

std::vector<std::string> row_of(const ScenarioDef& base, const std::vector<std::string>& header,
                                const std::vector<std::string>& parameters, const RunRecord& r) {
  return runs_csv_fields(header, r.spec.index, r.spec.configuration, r.spec.overrides,
                         r.spec.iterations, r.summary, parameter_values(base, r.spec, parameters));
}

// The work of one run, as run_all() does it; the GIL is released while it runs.
std::vector<std::string> run_unit(const std::string& base_toml,
                                  const std::vector<std::string>& header,
                                  const std::vector<std::string>& parameters, const Unit& unit) {
  const py::gil_scoped_release release;
  const ScenarioDef base = parse_scenario_toml(base_toml, kBaseSource);
  const RunSpec spec = spec_of(unit);
  const Scenario scenario = make_run_scenario(base, spec);
  RunRequest request;
  request.seed = spec.seed;
  request.iterations = spec.iterations;
  return row_of(base, header, parameters, {spec, run_simulation(scenario, request)});
}

// Every unit on `jobs` threads of this process (run_all), rows in unit order.
std::vector<std::vector<std::string>> run_units(const std::string& base_toml,
                                                const std::vector<std::string>& header,
                                                const std::vector<std::string>& parameters,
                                                const std::vector<Unit>& units, unsigned jobs) {
  const py::gil_scoped_release release;
  const ScenarioDef base = parse_scenario_toml(base_toml, kBaseSource);
  std::vector<RunSpec> specs;
  for (const Unit& u : units) specs.push_back(spec_of(u));
  std::vector<std::vector<std::string>> rows;
  for (const RunRecord& r : run_all(base, specs, jobs))
    rows.push_back(row_of(base, header, parameters, r));
  return rows;
}

py::dict estimate_of(const std::vector<double>& values, double level) {
  const Estimate e = estimate(values, level);
  py::dict d;
  d["n"] = e.n;
  d["mean"] = e.mean;
  d["sd"] = e.sd;
  d["ci_low"] = e.ci_low;
  d["ci_high"] = e.ci_high;
  return d;
}

std::vector<std::string> paper_index_metrics() {
  std::vector<std::string> out;
  for (const PaperIndex& index : paper_indices()) out.push_back(index.metric);
  return out;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("plan_sweep", &plan_sweep_file, py::arg("path"),
        "(base scenario TOML, runs.csv header, parameters, units) of the sweep file at `path`.");
  m.def("plan_reproduce", &plan_reproduce, py::arg("scenario"), py::arg("overrides"),
        py::arg("seeds"), py::arg("iterations"),
        "(base scenario TOML, runs.csv header, parameters, units) of `endure reproduce`.");
  m.def("run_unit", &run_unit, py::arg("base_toml"), py::arg("header"), py::arg("parameters"),
        py::arg("unit"), "Runs one unit; returns its runs.csv fields (text, in header order).");
  m.def("run_units", &run_units, py::arg("base_toml"), py::arg("header"), py::arg("parameters"),
        py::arg("units"), py::arg("jobs"),
        "Runs every unit on `jobs` threads (0: all cores); rows in unit order.");
  m.def("estimate", &estimate_of, py::arg("values"), py::arg("level") = 0.95,
        "n, mean, sd and the Student-t confidence interval of the mean, as the CLI's summaries.");
  m.attr("RUN_IDENTITY_COLUMNS") = kRunIdentityColumns;
  m.attr("PAPER_INDEX_METRICS") = paper_index_metrics();
}

}  // namespace endure::python
