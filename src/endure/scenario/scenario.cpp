// make_scenario(): validate, resolve per-robot parameters, and fingerprint the def. The hash is
// FNV-1a 64 over a canonical byte stream of every field (key path, then the value's exact bits,
// little-endian), walked through visit_fields(): stable across runs, builds and platforms with
// IEEE doubles, and changed by any change to any field.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "endure/motion/robotarium_profile.hpp"
#include "endure/scenario/fields.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

/// Feeds every field into an FNV-1a 64 state. Each value is tagged with its type and prefixed by
/// its full key path, and every variable-length part by its length, so that no two different
/// defs produce the same byte stream.
class Hasher {
 public:
  explicit Hasher(std::uint64_t& state, std::string prefix = "")
      : state_(state), prefix_(std::move(prefix)) {}

  template <class T>
  void field(std::string_view key, const T& value) {
    bytes(prefix_);
    bytes(key);
    put(value);
  }
  template <class E>
  void table_array(std::string_view key, const std::vector<E>& elements) {
    bytes(prefix_);
    bytes(key);
    word(elements.size());
    for (std::size_t i = 0; i < elements.size(); ++i) {
      Hasher inner(state_, prefix_ + std::string(key) + "[" + std::to_string(i) + "].");
      visit_fields(elements[i], inner);
    }
  }

 private:
  void byte(std::uint8_t b) { state_ = (state_ ^ b) * kFnvPrime; }
  void word(std::uint64_t w) {
    for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(w >> (8 * i)));
  }
  void bytes(std::string_view s) {
    word(s.size());
    for (char c : s) byte(static_cast<std::uint8_t>(c));
  }
  void put(bool b) {
    byte('b');
    byte(b ? 1 : 0);
  }
  void put(std::int64_t x) {
    byte('i');
    word(static_cast<std::uint64_t>(x));
  }
  void put(std::uint64_t x) {
    byte('u');
    word(x);
  }
  void put(double x) {
    byte('d');
    word(std::bit_cast<std::uint64_t>(x));
  }
  void put(const std::string& s) {
    byte('s');
    bytes(s);
  }
  /// A choice hashes as its name, as the string it is written as.
  template <NamedEnum E>
  void put(E e) {
    put(std::string(enum_name(e)));
  }
  void put(Vec2 v) {
    put(v.x);
    put(v.y);
  }
  void put(const Pose& p) {
    put(p.x);
    put(p.y);
    put(p.theta);
  }
  void put(const std::optional<double>& x) {
    byte('o');
    byte(x ? 1 : 0);
    if (x) put(*x);
  }
  template <class T>
  void put(const std::vector<T>& xs) {
    byte('v');
    word(xs.size());
    for (const auto& x : xs) put(x);
  }

  std::uint64_t& state_;
  std::string prefix_;
};

}  // namespace

std::uint64_t scenario_def_hash(const ScenarioDef& def) {
  std::uint64_t state = kFnvOffset;
  Hasher hasher(state);
  visit_fields(def, hasher);
  return state;
}

namespace {

void sites_within(const SpatialGrid& grid, Vec2 p, double radius_m,
                  std::vector<std::int32_t>& out) {
  out.clear();
  if (grid.size() == 0) return;
  grid.for_each_neighbor(p, radius_m,
                         [&](std::size_t i) { out.push_back(static_cast<std::int32_t>(i)); });
  std::sort(out.begin(), out.end());
}

// Energy (pct) of robots with `p` for the cheapest delivery cycle of `scenario`: from the
// station nearest a site to it, to its bin, and on to the station nearest that bin, by straight
// line at `cruise_mps`, as travel_energy_pct() (energy/energy.hpp) predicts each leg. 0 without
// treasures (and never below 0, whatever the drains' signs).
double cheapest_cycle_pct(const Scenario& scenario, const RobotParamsDef& p, double cruise_mps) {
  const ScenarioDef& def = scenario.def();
  const double m_per_iteration = cruise_mps * def.dt_s;
  const double empty_pct_per_m = p.static_drain_pct / m_per_iteration + p.move_drain_pct_per_m;
  const double carry_pct_per_m =
      (p.static_drain_pct + p.carry_drain_pct) / m_per_iteration + p.move_drain_pct_per_m;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
    const Vec2 site = def.sites.treasures[j].position_m;
    const Vec2 station = def.sites.stations[scenario.nearest_station(site).index()].position_m;
    const double empty_m =
        distance(station, site) + scenario.bin_to_station_m(scenario.treasure_bin(j).index());
    best =
        std::min(best, empty_pct_per_m * empty_m + carry_pct_per_m * scenario.treasure_carry_m(j));
  }
  return std::isfinite(best) ? std::max(0.0, best) : 0.0;
}

// Scenario::value_weight_pct() for robots with `p`, driving at `cruise_mps`.
double value_weight_pct(const Scenario& scenario, const RobotParamsDef& p, double cruise_mps) {
  const ScenarioDef& def = scenario.def();
  double value_sum = 0.0;
  for (const TreasureDef& t : def.sites.treasures) value_sum += t.value;
  if (!(value_sum > 0.0)) return 0.0;
  const double mean_value = value_sum / static_cast<double>(def.sites.treasures.size());
  return def.policy.value_weight * cheapest_cycle_pct(scenario, p, cruise_mps) / mean_value;
}

}  // namespace

void Scenario::treasures_within(Vec2 p, double radius_m, std::vector<std::int32_t>& out) const {
  sites_within(treasure_grid_, p, radius_m, out);
}

void Scenario::stations_within(Vec2 p, double radius_m, std::vector<std::int32_t>& out) const {
  sites_within(station_grid_, p, radius_m, out);
}

std::string Scenario::hash_hex() const {
  static constexpr std::array<char, 16> kDigits = {'0', '1', '2', '3', '4', '5', '6', '7',
                                                   '8', '9', 'a', 'b', 'c', 'd', 'e', 'f'};
  std::string out(16, '0');
  for (int i = 0; i < 16; ++i) out[15 - i] = kDigits[(hash_ >> (4 * i)) & 0xF];
  return out;
}

Scenario make_scenario(ScenarioDef def, const std::string& file) {
  std::vector<InputProblem> problems = validate(def, file);
  if (!problems.empty()) throw InputError(std::move(problems));
  Scenario scenario;
  scenario.file_ = file;
  scenario.robot_count_ = static_cast<std::size_t>(def.robots.count);
  scenario.robot_params_.assign(def.robots.overrides.empty() ? 1 : scenario.robot_count_,
                                def.robots.params);
  // validate() guarantees each override names an existing robot, at most once.
  for (const RobotOverrideDef& o : def.robots.overrides) {
    auto& params = scenario.robot_params_[static_cast<std::size_t>(o.robot)];
    params = merge_robot_params(def.robots.params, o);
  }
  // Derived geometry that policies ask for every iteration: nearest-site grids and the bin
  // nearest each treasure site. validate() guarantees at least one bin and one station.
  std::vector<Vec2> points;
  for (const BinDef& b : def.sites.bins) points.push_back(b.position_m);
  scenario.bin_grid_.build(points);
  points.clear();
  for (const StationDef& s : def.sites.stations) points.push_back(s.position_m);
  scenario.station_grid_.build(points);
  points.clear();
  for (const TreasureDef& t : def.sites.treasures) points.push_back(t.position_m);
  scenario.treasure_grid_.build(points);
  for (const TreasureDef& t : def.sites.treasures) {
    scenario.has_respawn_delays_ = scenario.has_respawn_delays_ || t.respawn_s > 0.0;
    const BinId bin = scenario.nearest_bin(t.position_m);
    scenario.treasure_bin_.push_back(bin);
    scenario.treasure_carry_m_.push_back(
        distance(t.position_m, def.sites.bins[bin.index()].position_m));
  }
  for (const BinDef& b : def.sites.bins) {
    const StationId s = scenario.nearest_station(b.position_m);
    scenario.bin_to_station_m_.push_back(
        distance(b.position_m, def.sites.stations[s.index()].position_m));
  }
  scenario.hash_ = scenario_def_hash(def);
  scenario.def_ = std::move(def);
  const double limit_mps =
      robotarium_profile(scenario.def_.robotarium_profile).si_velocity_limit_mps;
  for (const RobotParamsDef& p : scenario.robot_params_) {
    scenario.cruise_speed_mps_.push_back(std::min(limit_mps, p.max_speed_mps));
    scenario.value_weight_pct_.push_back(
        value_weight_pct(scenario, p, scenario.cruise_speed_mps_.back()));
  }
  return scenario;
}

}  // namespace endure
