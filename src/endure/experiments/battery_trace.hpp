// The battery of every robot over one run, sampled, for reproduce's battery figures: recorded
// by rerunning the run, written as CSV for the Python plotter (python/endure/plot.py).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/experiments/runner.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Battery of every robot during one run, sampled every `every` iterations (and at iteration 0).
struct BatteryTrace {
  std::vector<double> time_s;                   ///< simulated time of each sample (s)
  std::vector<std::vector<double>> energy_pct;  ///< [robot][sample], percent of battery
  double min_energy_pct = 0.0;                  ///< the scenario's E_min
};

/// Reruns `spec` on `base` (the same run as in run_all) and records its battery trace.
BatteryTrace record_battery(const ScenarioDef& base, const RunSpec& spec, std::int64_t every = 10);

/// The trace as CSV: a header `time_s,min_energy_pct,robot_0_energy_pct,...`, one row a sample.
std::string battery_csv_text(const BatteryTrace& trace);

}  // namespace endure
