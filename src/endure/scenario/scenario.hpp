// Scenario: an immutable, validated scenario. Built only through make_scenario(), which runs
// validate() and throws InputError listing every problem. The simulation never sees a ScenarioDef.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/core/ids.hpp"
#include "endure/core/spatial_grid.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Every problem in a def, each with its key path (e.g. "sites.stations[1].position_m").
/// `file` is copied into each problem. Empty when the def is valid.
std::vector<InputProblem> validate(const ScenarioDef& def, const std::string& file = "");

class Scenario {
 public:
  const ScenarioDef& def() const { return def_; }
  /// Resolved parameters of robot i: defaults with its overrides applied.
  const RobotParamsDef& robot(std::size_t i) const {
    return robot_params_[robot_params_.size() == 1 ? 0 : i];
  }
  std::size_t robot_count() const { return robot_count_; }
  /// Robot i's cruise speed (m/s): its max_speed_mps capped by the Robotarium profile's
  /// velocity limit (energy/energy.hpp cruise_speed_mps()).
  double cruise_speed_mps(std::size_t i) const {
    return cruise_speed_mps_[cruise_speed_mps_.size() == 1 ? 0 : i];
  }
  /// The bin nearest to treasure site j (where a robot picking up there delivers).
  BinId treasure_bin(std::size_t j) const { return treasure_bin_[j]; }
  /// Straight-line length (m) of treasure site j's carry leg, to treasure_bin(j).
  double treasure_carry_m(std::size_t j) const { return treasure_carry_m_[j]; }
  /// Straight-line distance (m) from bin b to its nearest station.
  double bin_to_station_m(std::size_t b) const { return bin_to_station_m_[b]; }
  /// Energy-% per value unit in robot i's treasure utility U_ij = w_i v_j - (tau_ij + c_j)
  /// (paper eq. 2): policy.value_weight (dimensionless) times robot i's cheapest delivery cycle
  /// (nearest station -> site -> its bin -> nearest station, straight lines at cruise speed)
  /// over the mean treasure value, so that one weight means the same on every energy and value
  /// scale. 0 without treasures or when their mean value is 0.
  double value_weight_pct(std::size_t i) const {
    return value_weight_pct_[value_weight_pct_.size() == 1 ? 0 : i];
  }
  /// True if some treasure site has a respawn delay: only then can a site be unavailable, so
  /// without any the step need not check every site for its respawn.
  bool has_respawn_delays() const { return has_respawn_delays_; }
  /// The bin / station nearest to p (ties: lower index), from a grid built once.
  BinId nearest_bin(Vec2 p) const { return BinId{bin_grid_.nearest(p)}; }
  StationId nearest_station(Vec2 p) const { return StationId{station_grid_.nearest(p)}; }
  /// The treasure sites / stations within `radius_m` of p, ascending index, into `out`
  /// (cleared first). O(what is found) at uniform site density, from grids built once.
  void treasures_within(Vec2 p, double radius_m, std::vector<std::int32_t>& out) const;
  void stations_within(Vec2 p, double radius_m, std::vector<std::int32_t>& out) const;
  /// Stable 64-bit hash of every field of the def (the scenario's identity in results).
  std::uint64_t hash() const { return hash_; }
  /// hash() as 16 lower-case hex digits.
  std::string hash_hex() const;
  /// The file the def came from, as given to make_scenario() (for messages; not hashed).
  const std::string& file() const { return file_; }

 private:
  friend Scenario make_scenario(ScenarioDef def, const std::string& file);
  Scenario() = default;
  ScenarioDef def_;
  // One entry per robot when some robot has overrides, else the team's one entry: the per-robot
  // loops of a step read a robot's parameters, and N copies of the same 56 bytes cost a cache
  // miss per robot and step at swarm sizes.
  std::vector<RobotParamsDef> robot_params_;
  std::size_t robot_count_ = 0;
  std::vector<BinId> treasure_bin_;
  std::vector<double> treasure_carry_m_;
  std::vector<double> bin_to_station_m_;
  std::vector<double> value_weight_pct_;  ///< indexed as robot_params_
  std::vector<double> cruise_speed_mps_;  ///< indexed as robot_params_
  bool has_respawn_delays_ = false;
  SpatialGrid bin_grid_{1.0};
  SpatialGrid station_grid_{1.0};
  SpatialGrid treasure_grid_{1.0};
  std::uint64_t hash_ = 0;
  std::string file_;
};

/// Validates `def` and freezes it. Throws InputError (naming `file`) if validate() finds problems.
Scenario make_scenario(ScenarioDef def, const std::string& file = "");

}  // namespace endure
