// Plots of experiment results (cairo PNGs through io/render.hpp): each metric per configuration
// with its Student-t 95% CI, and the battery of every robot over one run (docs/experiments.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/experiments/runner.hpp"
#include "endure/io/results_csv.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// The metrics `endure sweep` and `collate` plot: deliveries, value, survival, queueing, distance.
const std::vector<std::string>& sweep_plot_metrics();

/// For each metric of `metrics` present in `runs`, writes `dir`/<metric>.png: one bar per
/// (configuration, iterations) group in first-appearance order with its 95% CI. The iterations are
/// added to a label only when `runs` holds several run lengths. Returns the files written.
std::vector<std::string> write_metric_plots(const CsvTable& runs,
                                            const std::vector<std::string>& metrics,
                                            const std::string& dir);

/// The same, one folder per run length: `dir`/<iterations>/<metric>.png (reproduce's layout).
std::vector<std::string> write_metric_plots_by_iterations(const CsvTable& runs,
                                                          const std::vector<std::string>& metrics,
                                                          const std::string& dir);

/// Battery of every robot during one run, sampled every `every` iterations (and at iteration 0).
struct BatteryTrace {
  std::vector<double> time_s;                   ///< simulated time of each sample (s)
  std::vector<std::vector<double>> energy_pct;  ///< [robot][sample], percent of battery
  double min_energy_pct = 0.0;                  ///< the scenario's E_min
};

/// Reruns `spec` on `base` (the same run as in run_all) and records its battery trace.
BatteryTrace record_battery(const ScenarioDef& base, const RunSpec& spec, std::int64_t every = 10);

/// Writes the battery trace of `spec` to `path` (PNG or SVG by extension), titled with its
/// configuration, seed and run length.
void write_battery_plot(const ScenarioDef& base, const RunSpec& spec, const std::string& path,
                        std::int64_t every = 10);

}  // namespace endure
