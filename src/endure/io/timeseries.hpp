// `endure run --timeseries FILE.csv`: every robot's pose, energy, state and task every K
// iterations, one tidy row per (iteration, robot), written atomically when the run ends.
#pragma once

#include <cstdint>
#include <string>

namespace endure {

class Simulation;

/// The header line of a time series CSV.
inline constexpr const char* kTimeseriesHeader =
    "iteration,time_s,robot,x_m,y_m,theta_rad,energy_pct,state,task,task_site\n";

/// Collects rows while a run steps; write() puts them in a file.
class TimeseriesWriter {
 public:
  /// A row block after every `every`-th iteration (every >= 1).
  explicit TimeseriesWriter(std::int64_t every);
  /// Call after every Simulation::step(); keeps the iterations that are multiples of `every`.
  void observe(const Simulation& sim);
  /// Writes the header and every row to `path` atomically. Throws std::runtime_error.
  void write(const std::string& path) const;
  /// The CSV text so far.
  const std::string& text() const { return text_; }

 private:
  std::int64_t every_;
  std::string text_;
};

}  // namespace endure
