#include "cmd_analyze.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "endure/energy/budget.hpp"
#include "endure/io/budget_json.hpp"
#include "endure/motion/path_planner.hpp"

namespace endure::cli {

namespace {

struct AnalyzeOptions {
  ScenarioOptions scenario;
  bool json = false;
};

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("inf");
}

std::string bound_line(const char* what, const DeliveryBound& b) {
  return fmt::format("{:<16} {:>10}   (energy alone {}, time alone {}; {} binds)\n", what,
                     fixed(b.bound, 1), fixed(b.from_energy, 1), fixed(b.from_time, 1), b.binding);
}

void print_report(const Scenario& scenario, const EnergyBudget& b, std::ostream& out) {
  const ScenarioDef& def = scenario.def();
  out << fmt::format("endure analyze: scenario {} ({}), {} robots, {} stations, {} iterations\n\n",
                     def.name, scenario.hash_hex(), b.robots.size(), b.stations, def.iterations);
  out << fmt::format("feasible           {}\n", b.feasible ? "yes" : "no");
  out << fmt::format("sustainable_robots {}   (working without pause: {})\n", b.sustainable_robots,
                     b.full_work_robots);
  out << fmt::format("station supply     {} %/s, team idle drain {} %/s\n",
                     fixed(b.station_supply_pct_per_s, 3), fixed(b.team_idle_drain_pct_per_s, 3));
  out << bound_line("treasure_bound", b.treasure_bound);
  out << bound_line("value_bound", b.value_bound);
  out << fmt::format("\n{:>5} {:>8} {:>8} {:>8} {:>8} {:>14} {:>8} {:>6} {:>6}  {}\n", "robot",
                     "idle", "moving", "carry", "charge", "cycle", "cycle_s", "share", "idle",
                     "farthest from a station");
  out << fmt::format("{:>5} {:>8} {:>8} {:>8} {:>8} {:>14} {:>8} {:>6} {:>6}\n", "", "%/s", "%/s",
                     "%/s", "%/s", "% (site/stn)", "s", "work", "share");
  // One line per run of robots with the same budget ("0-49" for a homogeneous team).
  std::vector<std::string> rows;
  for (const RobotBudget& r : b.robots) {
    const std::string cycle =
        fmt::format("{}{} ({}/{})", fixed(r.cycle_energy_pct, 1), r.cycle_fits_battery ? "" : "!",
                    r.cycle_treasure, r.cycle_station);
    rows.push_back(fmt::format("{:>8} {:>8} {:>8} {:>8} {:>14} {:>8} {:>6} {:>6}  {} {}%{}\n",
                               fixed(r.idle_drain_pct_per_s, 3), fixed(r.moving_drain_pct_per_s, 3),
                               fixed(r.carrying_drain_pct_per_s, 3),
                               fixed(r.charge_net_pct_per_s, 3), cycle, fixed(r.cycle_s, 1),
                               fixed(r.working_station_share, 3), fixed(r.idle_station_share, 3),
                               r.worst_station_leg_from, fixed(r.worst_station_leg_pct, 1),
                               r.reaches_station_at_min_energy ? "" : " (more than E_min)"));
  }
  for (std::size_t first = 0; first < rows.size();) {
    std::size_t last = first;
    while (last + 1 < rows.size() && rows[last + 1] == rows[first]) ++last;
    const std::string ids =
        last == first ? fmt::format("{}", first) : fmt::format("{}-{}", first, last);
    out << fmt::format("{:>5} {}", ids, rows[first]);
    first = last + 1;
  }
  if (!b.feasible) {
    out << fmt::format(
        "\nThe stations cannot keep {} robots alive while they work: at most {} (docs/"
        "energy-budget.md).\n",
        b.robots.size(), b.sustainable_robots);
  }
}

}  // namespace

void add_analyze_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "The energy budget of a scenario: drains, supply, feasibility, bounds");
  add_scenario_options(*cmd, options->scenario);
  cmd->add_flag("--json", options->json, "Print one JSON object instead of the report");
  cmd->callback([options, &exit_code] {
    exit_code = guarded([&] {
      const Scenario scenario = load_scenario(options->scenario);
      const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
      const EnergyBudget budget = analyze_energy_budget(scenario, planner);
      if (options->json)
        std::cout << energy_budget_to_json(budget);
      else
        print_report(scenario, budget, std::cout);
      return 0;
    });
  });
}

}  // namespace endure::cli
