// The energy reasoning shared by the energy-aware, cbaa and centralized policies:
// treasure utility and feasibility (paper eqs. 1-2) and the recharging planner (paper
// Algorithm 1, as paper-spec.md reads it). Pure functions of what a robot knows, so each can
// be tested on hand-built situations. docs/paper-map.md sets them beside the paper.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Scenario;
class PathPlanner;

/// A treasure as one robot sees it (paper eqs. 1-2, energies in percent of battery).
struct TreasureOption {
  TreasureId treasure;
  double tau_pct = 0.0;          ///< tau_ij: energy to reach the treasure
  double carry_pct = 0.0;        ///< c_j: energy to carry it to the bin nearest the treasure
  double reserve_pct = 0.0;      ///< energy from that bin to its nearest station
  double utility = 0.0;          ///< U_ij = w_i v_j - (tau_ij + c_j), Scenario::value_weight_pct
  bool feasible = false;         ///< b_i >= tau_ij + c_j + reserve + E_min + extra_reserve
  double task_iterations = 0.0;  ///< predicted duration of the trip (iterations)
};

/// Utilities and feasibility of every treasure site for robot `robot` at `position` with
/// `energy_pct`. `extra_reserve_pct` covers an expected wait at the station (0 if none).
/// Writes one option per treasure into `out` (resized), in treasure order.
void evaluate_treasures(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                        Vec2 position, double energy_pct, double extra_reserve_pct,
                        std::vector<TreasureOption>& out);
/// As evaluate_treasures(), for the treasure sites `treasures` only (one option each, in that
/// order).
void evaluate_treasure_list(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                            Vec2 position, double energy_pct, double extra_reserve_pct,
                            std::span<const std::int32_t> treasures,
                            std::vector<TreasureOption>& out);

/// The farthest straight-line distance (m) robot `robot` can drive on `energy_pct` (a little
/// more, never less): a site farther than this is out of its reach (planned paths are never
/// shorter than the straight line). Infinite if driving costs nothing.
double energy_reach_m(const Scenario& scenario, std::size_t robot, double energy_pct);

/// What bounds any site's utility, from the scenario alone: U_ij <= w_i max_value -
/// (tau(straight distance) + carry energy of min_carry_m), w_i Scenario::value_weight_pct(i).
struct SiteUtilityBound {
  double max_value = 0.0;    ///< the highest v_j of any site
  double min_carry_m = 0.0;  ///< the shortest straight carry leg of any site
};
/// The bound of `scenario`'s sites (max_value -inf without sites).
SiteUtilityBound site_utility_bound(const Scenario& scenario);

/// The treasure sites one robot scores in one iteration, nearest first and only as far as an
/// answer needs: the fast variant of evaluate_treasure_list() over the sites within energy reach
/// followed by best_option(). Sites are scored ring by ring (radius doubling, up to the energy
/// reach) and kept if feasible; a search stops once no site beyond the rings scored could beat
/// the best found: its utility is at most w_i max v_j - (tau(ring radius) + the
/// shortest carry's energy) (SiteUtilityBound; a planned path is never shorter than the straight
/// line). With obstacles every site within reach is scored
/// at the first search (no bound is assumed for planned paths). Same answers as the plain
/// functions, ties included (tests/policy/energy_planning_test.cpp pins it).
class NearestSites {
 public:
  /// Starts an iteration for robot `robot` at `position` with `energy_pct`, keeping
  /// `extra_reserve_pct` for a station wait; forgets what it scored before. `bound` is
  /// site_utility_bound(scenario).
  void start(const Scenario& scenario, const PathPlanner& planner, std::size_t robot, Vec2 position,
             double energy_pct, double extra_reserve_pct, const SiteUtilityBound& bound);

  /// Site j's option if it is within energy reach and feasible, else null (as a lookup in the
  /// plain functions' feasible options).
  const TreasureOption* option(TreasureId j);
  /// True if some site within reach is feasible (best_option(...) >= 0).
  bool any_feasible();
  /// The feasible option with the highest utility (ties: lower site) among those `allowed(o)`
  /// accepts, or null: best_option() over the plain functions' options. The pointers returned
  /// stay valid until the next call.
  template <class Allowed>
  const TreasureOption* best(Allowed&& allowed);

  /// The feasible options scored so far (every site within radius_m() of the position).
  std::span<const TreasureOption> scored() const { return scored_; }
  double radius_m() const { return radius_m_; }

 private:
  /// Scores the next ring of sites; false if every site within reach is scored already.
  bool extend();
  /// The highest utility any site not yet scored could have.
  double bound() const;

  const Scenario* scenario_ = nullptr;
  const PathPlanner* planner_ = nullptr;
  std::size_t robot_ = 0;
  Vec2 position_;
  double energy_pct_ = 0.0;
  double extra_reserve_pct_ = 0.0;
  SiteUtilityBound bound_;
  double reach_m_ = 0.0;
  double radius_m_ = -1.0;              ///< every site within it is scored (-1: none yet)
  std::size_t seen_ = 0;                ///< sites within radius_m_ (feasible or not)
  std::vector<TreasureOption> scored_;  ///< feasible options of the sites scored, in ring order
  std::vector<std::int32_t> ring_;      ///< scratch: the sites of one ring query
  TreasureOption single_;               ///< option() of a site beyond the rings scored
};

template <class Allowed>
const TreasureOption* NearestSites::best(Allowed&& allowed) {
  for (;;) {
    const TreasureOption* found = nullptr;
    for (const TreasureOption& o : scored_)
      if ((found == nullptr || o.utility > found->utility ||
           (o.utility == found->utility && o.treasure < found->treasure)) &&
          allowed(o))
        found = &o;
    // A site beyond the rings could at best tie a site found only if its bound reaches it.
    if (found != nullptr && found->utility > bound()) return found;
    if (!extend()) return found;
  }
}

/// Counts fixed points (stations, say) within a radius without listing them: the fast variant
/// of Scenario::stations_within(...).size(). Points lie in a grid of square cells; a query adds
/// whole the cells well inside the disc and tests the points of the cells on its rim, as
/// stations_within() measures (squared distance against radius squared).
class PointCounter {
 public:
  PointCounter() = default;
  /// Over `points`, with cells of about `cell_m` (> 0).
  PointCounter(std::span<const Vec2> points, double cell_m);

  /// How many points lie within `radius_m` of p.
  std::size_t count_within(Vec2 p, double radius_m) const;
  std::size_t size() const { return points_.size(); }

 private:
  std::int64_t cell_x(double x) const;
  std::int64_t cell_y(double y) const;
  /// Points of cells [first, last] of row cy within radius (squared: r2) of p.
  std::size_t count_tested(std::int64_t cy, std::int64_t first, std::int64_t last, Vec2 p,
                           double r2) const;

  double cell_m_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cell_start_;  ///< points of cell c: points_[start[c], start[c + 1])
  std::vector<Vec2> points_;              ///< by cell, row-major
};

/// A PointCounter over the stations of `scenario`, cells about two station spacings wide.
PointCounter station_counter(const Scenario& scenario);

/// A station as one robot sees it.
struct StationChoice {
  StationId station;
  double travel_pct = 0.0;       ///< energy to drive there
  double wait_iterations = 0.0;  ///< expected wait before its charge starts
};

/// The station that costs robot `robot` at `position` the least energy to reach and wait at:
/// travel energy plus alpha times `wait_iterations(s)`. Stations for which `usable(s)` is false
/// are skipped (an invalid station is returned if none is usable). Only the stations in
/// `candidates` are considered when it is not empty (ascending index; ties: the first).
StationChoice cheapest_station(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot, Vec2 position,
                               const std::function<double(StationId)>& wait_iterations,
                               const std::function<bool(StationId)>& usable = {},
                               std::span<const std::int32_t> candidates = {});

/// cheapest_station() over the stations within `within_m` of `position` (infinite: all), found
/// nearest first: stations are visited ring by ring (radius doubling) and the search stops once
/// no station beyond the rings could cost less than the cheapest found (its cost is at least
/// the travel energy of the ring radius, as `wait_iterations` is never negative). With
/// obstacles every candidate is visited. Same choice as cheapest_station() with those stations
/// as candidates, ties included.
StationChoice cheapest_station_nearest_first(
    const Scenario& scenario, const PathPlanner& planner, std::size_t robot, Vec2 position,
    const std::function<double(StationId)>& wait_iterations,
    const std::function<bool(StationId)>& usable, double within_m);

/// Index into `options` of the feasible option with the highest utility (ties: lower
/// treasure index) among those with allowed[j] != 0 (empty: all allowed); -1 if none.
std::int64_t best_option(const std::vector<TreasureOption>& options,
                         const std::vector<std::uint8_t>& allowed = {});

/// Running estimates a robot keeps of its own tasks and charges (Algorithm 1's avg-task-energy,
/// avg-task-time, avg-recharge-time), seeded from the energy model before any completes.
struct EnergyEstimates {
  double avg_task_energy_pct = 0.0;
  double avg_task_iterations = 1.0;
  double avg_recharge_iterations = 1.0;
  std::int64_t tasks = 0;
  std::int64_t recharges = 0;

  void add_task(double energy_pct, double iterations);
  void add_recharge(double iterations);
};

/// Keeps one robot's EnergyEstimates from what it sees of itself: a task runs from taking a
/// treasure task to delivering it, a recharge from reaching the pad to leaving it.
struct EstimateTracker {
  EnergyEstimates estimates;
  RobotState last_state = RobotState::kIdle;
  std::int64_t task_start_iteration = -1;
  double task_start_energy_pct = 0.0;
  std::int64_t charge_start_iteration = -1;

  /// Call once per iteration with the robot's task kind, state and energy.
  void observe(Task::Kind task, RobotState state, double energy_pct, std::int64_t now);
};

/// Seeds for robot `robot`: the mean trip over all treasures from a typical bin, and a charge
/// from E_min to E_max at the net rate (delta - alpha).
EnergyEstimates seed_estimates(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot);
/// seed_estimates() of every robot. They depend only on a robot's parameters, so each distinct
/// parameter set is computed once (the mean trip is O(bins x treasures)).
std::vector<EnergyEstimates> seed_estimates_for_team(const Scenario& scenario,
                                                     const PathPlanner& planner);

/// Energy (pct) kept above the reserve when a parked robot leaves for a station: about 50
/// iterations of static drain, so it sets off before the reserve is touched.
inline constexpr double kParkMarginPct = 5.0;

/// Algorithm 1's inputs for one robot, from its own state and what it knows of the others.
struct RechargeInputs {
  double energy_pct = 100.0;
  double capacity_pct = 100.0;
  double min_energy_pct = 20.0;      ///< E_min
  double to_station_pct = 0.0;       ///< energy to reach the nearest station from here
  double arrival_reserve_pct = 5.0;  ///< energy to keep on arrival at a station
  double wait_pct = 0.0;             ///< energy the expected wait at the station costs
  std::int64_t alive_robots = 1;     ///< no-robot (alive ones)
  std::int64_t stations = 1;         ///< no-recharger (in service)
  std::int64_t free_stations = 1;    ///< stations with nobody charging, queued or heading
  std::int64_t rank =
      0;  ///< 0-based place among alive robots not charging, by energy, lowest first
  bool any_feasible_task = true;
  EnergyEstimates estimates;
};

/// Algorithm 1's outcome for one robot.
struct RechargeDecision {
  bool charge_now = false;
  bool forced = false;         ///< at E_min, or no task left and the reserve reached
  bool park = false;           ///< no feasible task yet energy to spare: wait off the pads
  std::int64_t episode = 0;    ///< k: the recharge episode the robot is placed in
  double predicted_pct = 0.0;  ///< E - k * episode_energy: energy predicted at its turn
  double episode_energy_pct = 0.0;
  double charge_to_pct = 0.0;  ///< level that lasts until the robot's next planned turn
};

/// The recharging planner (paper Algorithm 1, paper-spec.md reading, docs/paper-map.md):
///   episodes = ceil(alive / stations), ratio = ceil(avg_recharge_time / avg_task_time),
///   episode_energy = ratio * avg_task_energy; the robot of rank r (by energy, lowest first)
///   sits in episode k = 0 if r < free_stations else 1 + (r - free_stations) / stations and is
///   predicted to hold E - k * episode_energy at its turn. When no task is feasible any more
///   (feasibility keeps the way to a station, the arrival reserve and the expected wait there)
///   it charges at once if its turn has come (k = 0), else it parks until the last safe
///   moment: its energy down to that way plus reserve, wait and kParkMarginPct. At E_min it
///   always goes (paper Sec. 3). It charges to
///   min(E_max, E_min + to_station + episodes * episode_energy), the level that lasts until
///   its next planned turn.
RechargeDecision plan_recharge(const RechargeInputs& in);

}  // namespace endure
