#include "endure/experiments/plots.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "endure/experiments/stats.hpp"
#include "endure/io/render.hpp"
#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/world_state.hpp"

namespace endure {
namespace {

// A runs.csv field as a number; empty or malformed fields (a policy lacking the metric) are
// skipped rather than read as zero.
bool parse_field(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// One plotted bar: a group of rows sharing (configuration, iterations).
struct Group {
  std::string configuration;
  std::string iterations;
  std::vector<const std::vector<std::string>*> rows;
};

std::vector<Group> groups_of(const CsvTable& runs) {
  const std::size_t config_col = runs.column("configuration");
  const std::size_t iter_col = runs.column("iterations");
  std::vector<Group> groups;
  std::map<std::pair<std::string, std::string>, std::size_t> where;
  for (const auto& row : runs.rows) {
    auto [it, fresh] = where.emplace(std::pair{row[config_col], row[iter_col]}, groups.size());
    if (fresh) groups.push_back({row[config_col], row[iter_col], {}});
    groups[it->second].rows.push_back(&row);
  }
  return groups;
}

// The bars of one metric over `groups`; false if no group has a value for it.
bool plot_one(const std::vector<Group>& groups, std::size_t col, bool with_iterations,
              const std::string& title, const std::string& path) {
  std::vector<std::string> labels;
  std::vector<double> means;
  std::vector<double> lows;
  std::vector<double> highs;
  for (const Group& g : groups) {
    std::vector<double> xs;
    for (const auto* row : g.rows) {
      double v = 0.0;
      if (parse_field((*row)[col], v)) xs.push_back(v);
    }
    if (xs.empty()) continue;
    const Estimate e = estimate(xs);
    labels.push_back(with_iterations ? g.configuration + " @" + g.iterations : g.configuration);
    means.push_back(e.mean);
    lows.push_back(e.ci_low);
    highs.push_back(e.ci_high);
  }
  if (labels.empty()) return false;
  plot_metric_bars(path, title, labels, means, lows, highs);
  return true;
}

}  // namespace

const std::vector<std::string>& sweep_plot_metrics() {
  static const std::vector<std::string> kMetrics = {"treasures_delivered",
                                                    "treasure_value_delivered", "alive_robots_mean",
                                                    "wait_for_charger_s", "distance_m"};
  return kMetrics;
}

std::vector<std::string> write_metric_plots(const CsvTable& runs,
                                            const std::vector<std::string>& metrics,
                                            const std::string& dir) {
  std::vector<std::string> written;
  if (runs.rows.empty()) return written;
  const std::vector<Group> groups = groups_of(runs);
  std::set<std::string> lengths;
  for (const Group& g : groups) lengths.insert(g.iterations);
  std::filesystem::create_directories(dir);
  for (const std::string& m : metrics) {
    const auto it = std::find(runs.header.begin(), runs.header.end(), m);
    if (it == runs.header.end()) continue;
    const std::string path = (std::filesystem::path(dir) / (m + ".png")).string();
    const std::string title = fmt::format("{}: mean and 95% CI over seeds", m);
    if (plot_one(groups, static_cast<std::size_t>(it - runs.header.begin()), lengths.size() > 1,
                 title, path))
      written.push_back(path);
  }
  return written;
}

std::vector<std::string> write_metric_plots_by_iterations(const CsvTable& runs,
                                                          const std::vector<std::string>& metrics,
                                                          const std::string& dir) {
  std::vector<std::string> written;
  if (runs.rows.empty()) return written;
  const std::size_t iter_col = runs.column("iterations");
  // Split the table by run length, keeping the lengths in first-appearance order.
  std::vector<std::string> order;
  std::map<std::string, CsvTable> by_length;
  for (const auto& row : runs.rows) {
    auto [it, fresh] = by_length.emplace(row[iter_col], CsvTable{runs.header, {}});
    if (fresh) order.push_back(row[iter_col]);
    it->second.rows.push_back(row);
  }
  for (const std::string& n : order) {
    const std::vector<std::string> files =
        write_metric_plots(by_length.at(n), metrics, (std::filesystem::path(dir) / n).string());
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

BatteryTrace record_battery(const ScenarioDef& base, const RunSpec& spec, std::int64_t every) {
  const Scenario scenario = make_run_scenario(base, spec);
  BatteryTrace trace;
  trace.min_energy_pct = scenario.def().policy.min_energy_pct;
  const double dt_s = scenario.def().dt_s;
  const std::int64_t stride = std::max<std::int64_t>(every, 1);
  auto sample = [&](const WorldState& world) {
    const std::vector<double>& e = world.robots.energy_pct;
    if (trace.energy_pct.empty()) trace.energy_pct.resize(e.size());
    trace.time_s.push_back(static_cast<double>(world.iteration) * dt_s);
    for (std::size_t i = 0; i < e.size() && i < trace.energy_pct.size(); ++i)
      trace.energy_pct[i].push_back(e[i]);
  };
  // Iteration 0 (before any step) comes from the same fresh world the simulation starts from.
  sample(make_world(scenario, spec.seed));
  run_simulation(scenario, {"", spec.seed, spec.iterations}, [&](const Simulation& sim) {
    if (sim.world().iteration % stride == 0) sample(sim.world());
  });
  return trace;
}

void write_battery_plot(const ScenarioDef& base, const RunSpec& spec, const std::string& path,
                        std::int64_t every) {
  const BatteryTrace trace = record_battery(base, spec, every);
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < trace.energy_pct.size(); ++i)
    labels.push_back(fmt::format("robot {}", i));
  plot_battery_over_time(path,
                         fmt::format("Battery over time: {}, seed {}, {} iterations",
                                     spec.configuration, spec.seed, spec.iterations),
                         trace.time_s, trace.energy_pct, labels, trace.min_energy_pct);
}

}  // namespace endure
