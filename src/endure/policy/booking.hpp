// The booking policy: a distributed policy beyond the paper. Each robot plans its next task
// together with the charge it will need after it, and the stations are booked as a shared
// schedule agreed over the same message network (docs/booking.md).
//   - Every record carries its robot's booking (station, [start, end) in iterations). Each
//     agent merges the bookings it holds into a per-station timeline (StationTimeline,
//     booking_schedule.hpp): the robot on the pad first, then less slack first, then the lower
//     id; bookings of robots silent for kBookingExpiryIterations expire.
//   - A task is feasible only if the robot can fetch and deliver it, reach the station nearest
//     the bin and start a charge there, in the first slot the timeline leaves free, with the
//     arrival reserve. Its utility is value per iteration of what it costs: the trip's time, its
//     energy as charging time at the station's net rate, and its share of the station drive and
//     wait (plan_task_then_charge). No weight to tune: value and time are the scenario's own.
//   - Tasks are allocated by the paper's auction rule (highest bid wins a site, ties: lower
//     id) on those rates; with no feasible task a robot charges at the station whose free slot
//     it reaches first (plan_charge_now).
//   - Deadlock escape and connectivity maintenance are energy-aware's (agent_rules.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/policy/agent.hpp"
#include "endure/policy/agent_host.hpp"
#include "endure/policy/agent_rules.hpp"
#include "endure/policy/booking_schedule.hpp"
#include "endure/policy/energy_aware.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/robot_records.hpp"

namespace endure {

/// A booking whose record is older than this many iterations has expired: its robot has been
/// silent for 4 s (cut off, failed or dead), and the slot is free again.
inline constexpr std::int64_t kBookingExpiryIterations = 4 * kStaleRecordIterations;

/// Energy (pct) a task plan keeps on top of the arrival reserve when its charge starts: what
/// the barrier's detours and a deadlock escape or two may cost on the way.
inline constexpr double kBookingMarginPct = 2.0;

/// A robot whose slot starts more than this many iterations after it could reach the station
/// parks beside it (off the pads and queues) and sets out when its slot comes.
inline constexpr std::int64_t kSlotLeadIterations = 30;

/// A robot tops up early only at a station no booking claims within this many iterations.
inline constexpr std::int64_t kTopUpHorizonIterations = 300;

/// The booking of `rec` (about robot `robot`) as the timeline takes it: slack is its energy
/// less the straight drive to the booked station; none (station -1) if it books nothing, is dead
/// or has been silent for kBookingExpiryIterations.
StationBooking booking_of(const Scenario& scenario, std::size_t robot, const RobotRecord& rec,
                          std::int64_t now);

/// The treasure sites one booking agent scores, nearest first: ring by ring (radius doubling)
/// up to its energy reach, until no site beyond the rings could beat the best plan found (its
/// rate is at most the highest value over the trip time of the ring radius plus the shortest
/// carry). With obstacles every site within reach is scored at once.
class BookingOptions {
 public:
  /// The scenario's bound: its highest site value and shortest straight carry leg.
  /// `bin_station`: bin_stations() of the scenario.
  BookingOptions(double max_value, double min_carry_m,
                 std::shared_ptr<const std::vector<StationId>> bin_station)
      : max_value_(max_value), min_carry_m_(min_carry_m), bin_station_(std::move(bin_station)) {}
  /// Starts an iteration's scoring for the robot `view` shows; `timeline` must outlive it.
  void start(const AgentView& view, const StationTimeline& timeline);
  /// The feasible plan of the highest rate (ties: lower site) that `allowed(plan)` accepts.
  template <class Allowed>
  const TaskChargePlan* best(Allowed&& allowed);
  /// The feasible plan of site j, or null (scores it if it lies beyond the rings scored).
  const TaskChargePlan* plan(TreasureId j);

 private:
  bool extend();
  double bound() const;
  TaskChargePlan score(std::size_t j) const;

  // What start() was given (an AgentView lives one call only; these last the iteration).
  const Scenario* scenario_ = nullptr;
  const PathPlanner* planner_ = nullptr;
  std::size_t robot_ = 0;
  Vec2 position_;
  double energy_pct_ = 0.0;
  std::int64_t now_ = 0;
  const StationTimeline* timeline_ = nullptr;
  double reach_m_ = 0.0;
  double radius_m_ = -1.0;
  double max_value_ = 0.0;
  double min_carry_m_ = 0.0;
  std::shared_ptr<const std::vector<StationId>> bin_station_;
  std::vector<TaskChargePlan> scored_;   ///< feasible plans of the sites within radius_m_
  std::vector<std::int32_t> ring_;       ///< scratch
  std::vector<TreasureOption> options_;  ///< scratch
  TaskChargePlan single_;
};

template <class Allowed>
const TaskChargePlan* BookingOptions::best(Allowed&& allowed) {
  for (;;) {
    const TaskChargePlan* found = nullptr;
    for (const TaskChargePlan& p : scored_)
      if ((found == nullptr || p.rate > found->rate ||
           (p.rate == found->rate && p.treasure < found->treasure)) &&
          allowed(p))
        found = &p;
    if (found != nullptr && found->rate > bound()) return found;
    if (!extend()) return found;
  }
}

/// One robot's mind under the booking policy.
class BookingAgent {
 public:
  using Item = SentRecord;

  /// `max_value` and `min_carry_m`: the scenario's highest site value and shortest straight
  /// carry leg (BookingOptions); `avg_task_pct` the robot's seed_estimates() task energy.
  /// `work_robots`: how many robots the stations let work at once (duty_robots() of the
  /// scenario's budget); when it hears more, only that many (the fullest) take new tasks.
  /// `roster_from_start`: the roster holds from the first iteration (where the stations can keep
  /// the team alive), ranked there by the scenario's starting energies.
  BookingAgent(std::size_t self, Rng noise, double max_value, double min_carry_m,
               double avg_task_pct, std::int64_t work_robots, bool roster_from_start,
               std::shared_ptr<const std::vector<StationId>> bin_station);

  Command begin(const AgentView& view);
  void collect(std::vector<SentRecord>& out) { book_.collect_fresh(out); }
  void receive(std::span<const SentRecord> message) { book_.learn(message); }
  bool rebid(const AgentView& view);
  Command finish(const AgentView& view, Command begun);
  void add_counters(PolicyCounters& total) const;

  const RecordBook& book() const { return book_; }
  std::int32_t deadlock_with() const { return deadlock_with_; }
  const StationTimeline& timeline() const { return timeline_; }

 private:
  RobotRecord own_record(const AgentView& view) const;
  void merge_bookings(const AgentView& view);
  /// Its own booking this iteration from its task (none if it needs no charge soon).
  void update_booking(const AgentView& view);
  bool is_bidding(const AgentView& view) const;
  bool auction_step(const AgentView& view);
  void charge_now(const AgentView& view, Command& command, bool forced);
  /// Parked for its slot at waiting_for_: sets out when the slot comes.
  void wait_for_slot(const AgentView& view, Command& command);
  /// Whether it should top up now, at a station free for a while: below top_up_level() and
  /// the lowest in energy of the robots it hears that book nothing, as many as stations free.
  /// A resting robot (off duty) tops up below E_max less kParkMarginPct.
  bool should_top_up(const AgentView& view, bool resting) const;
  /// The energy below which it tops up early: stations shared by n robots keep them spread
  /// over the battery, E_max - (E_max - E_min) / n (E_min, never early, when n <= 1).
  double top_up_level(const AgentView& view) const;
  /// Whether it is among the work_robots_ fullest robots it hears (ties: lower id), or hears
  /// no more robots than that.
  bool on_duty(const AgentView& view) const;
  /// While on the pad: stops charging when the next booking's robot would run short waiting.
  void yield_pad(const AgentView& view, Command& command);

  std::size_t self_;
  double avg_task_pct_;
  std::int64_t work_robots_;
  bool roster_from_start_;
  RecordBook book_;
  DeadlockWatch deadlocks_;
  Reconnector reconnector_;
  StationTimeline timeline_;
  BookingOptions options_;
  std::vector<StationBooking> heard_;  ///< scratch: the bookings it holds
  TreasureId claim_;
  double claim_rate_ = 0.0;
  std::int64_t claim_since_ = 0;  ///< iteration it won claim_ ...
  std::int64_t claim_round_ = 0;  ///< ... and after which exchange round (1-based)
  std::int64_t round_ = 0;        ///< exchange rounds so far this iteration
  bool bidding_ = false;
  bool begun_charge_ = false;
  StationId pending_station_;  ///< the station of the charge it set out on this iteration
  StationId waiting_for_;      ///< parked for its slot at this station
  StationId booked_station_;
  std::int64_t booked_start_ = -1;
  std::int64_t booked_end_ = -1;
  std::int32_t deadlock_with_ = -1;
  std::vector<HeardClaim> claims_;
  std::int64_t claim_changes_ = 0;
  std::int64_t self_assignments_ = 0;
  std::int64_t charges_booked_ = 0;
  std::int64_t forced_charges_ = 0;
  std::int64_t yields_ = 0;
};

/// The booking policy: one BookingAgent per robot, and the world's deadlock count.
class BookingPolicy final : public AgentHost<BookingAgent> {
 public:
  BookingPolicy(const Model& model, std::uint64_t seed);

 private:
  void observe(const PolicyView& view, const std::vector<Command>& commands) override;
  void add_world_counters(PolicyCounters& total) const override;

  DeadlockMonitor deadlocks_;
};

}  // namespace endure
