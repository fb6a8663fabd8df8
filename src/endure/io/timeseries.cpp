#include "endure/io/timeseries.hpp"

#include <fmt/format.h>

#include "endure/io/atomic_file.hpp"
#include "endure/io/run_output.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

const char* task_name(Task::Kind kind) {
  switch (kind) {
    case Task::Kind::kNone:
      return "none";
    case Task::Kind::kTreasure:
      return "treasure";
    case Task::Kind::kCharge:
      return "charge";
  }
  return "none";
}

// The site a task names: the treasure site or the station, empty when none is chosen yet.
std::string task_site(const Task& task) {
  if (task.kind == Task::Kind::kTreasure && task.treasure.valid())
    return std::to_string(task.treasure.index());
  if (task.kind == Task::Kind::kCharge && task.station.valid())
    return std::to_string(task.station.index());
  return "";
}

}  // namespace

TimeseriesWriter::TimeseriesWriter(std::int64_t every) : every_(every < 1 ? 1 : every) {
  text_ = kTimeseriesHeader;
}

void TimeseriesWriter::observe(const Simulation& sim) {
  const WorldState& world = sim.world();
  if (world.iteration % every_ != 0) return;
  const RobotColumns& r = world.robots;
  const double time_s = static_cast<double>(world.iteration) * sim.scenario().def().dt_s;
  for (std::size_t i = 0; i < r.size(); ++i)
    text_ += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", world.iteration, format_number(time_s),
                         i, format_number(r.pose[i].x), format_number(r.pose[i].y),
                         format_number(r.pose[i].theta), format_number(r.energy_pct[i]),
                         to_string(r.state[i]), task_name(r.task[i].kind), task_site(r.task[i]));
}

void TimeseriesWriter::write(const std::string& path) const {
  write_file_atomically(path, text_);
}

}  // namespace endure
