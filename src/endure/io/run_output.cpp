#include "endure/io/run_output.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "endure/io/atomic_file.hpp"

namespace endure {

namespace {
nlohmann::ordered_json number_json(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15)
    return static_cast<std::int64_t>(v);
  if (!std::isfinite(v)) return nullptr;  // JSON has no inf/NaN
  return v;
}
}  // namespace

std::string format_number(double value) {
  if (is_not_applicable(value)) return "";
  if (std::isfinite(value) && value == std::floor(value) && std::abs(value) < 9.0e15)
    return fmt::format("{}", static_cast<std::int64_t>(value));
  return fmt::format("{}", value);
}

std::string summary_to_json(const RunSummary& summary, int indent) {
  nlohmann::ordered_json j;
  j["policy"] = summary.policy;
  j["seed"] = summary.seed;
  j["scenario"] = summary.scenario;
  j["scenario_hash"] = summary.scenario_hash;
  j["version"] = summary.version;
  j["world_hash"] = summary.world_hash;
  for (const auto& [key, value] : summary.metrics) j[key] = number_json(value);
  j["death_times_s"] = summary.death_times_s;
  return j.dump(indent) + "\n";
}

std::string robots_to_csv(const RunSummary& summary) {
  std::string out =
      "robot,battery_capacity_pct,energy_end_pct,state_end,alive,death_time_s,distance_m,"
      "treasures_delivered,treasure_value_delivered";
  for (std::size_t k = 0; k < kRobotStateCount; ++k)
    out += fmt::format(",{}_s", to_string(static_cast<RobotState>(k)));
  out += "\n";
  for (const RobotSummary& r : summary.robots) {
    out += fmt::format("{},{},{},{},{},{},{},{},{}", r.robot, format_number(r.battery_capacity_pct),
                       format_number(r.energy_end_pct), r.state_end, r.alive ? 1 : 0,
                       format_number(r.death_time_s), format_number(r.distance_m),
                       r.treasures_delivered, format_number(r.treasure_value_delivered));
    for (double seconds : r.state_s) out += "," + format_number(seconds);
    out += "\n";
  }
  return out;
}

void write_run_outputs(const std::string& dir, const RunSummary& summary,
                       const std::string& scenario_toml) {
  // Everything is rendered before the first write; the folder then appears whole or not at all.
  write_folder_atomically(dir, {{"scenario.toml", scenario_toml},
                                {"robots.csv", robots_to_csv(summary)},
                                {"summary.json", summary_to_json(summary)}});
}

}  // namespace endure
