// Command: what a policy tells one robot to do this iteration. The world applies commands
// (world/transitions.hpp); a policy never changes the world itself.
#pragma once

#include <cstdint>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

/// What a policy tells one robot to do this iteration.
struct Command {
  enum class Kind : std::uint8_t {
    kKeep,            ///< carry on
    kFetch,           ///< claim treasure site `treasure` (allowed when not carrying)
    kCharge,          ///< go charge at `station` to `charge_to_pct`; a carried load is dropped
    kWaitForStation,  ///< low battery, no station free: wait in place (greedy baseline)
    kEscape,          ///< deadlock escape: drive to `goal_m` for `duration_iterations`
    kReconnect,       ///< idle and cut off: drive to `goal_m` until reconnected
    kPark,            ///< idle with nothing feasible: drive to `goal_m` and wait there
    kRelease,         ///< drop the current claim (a lost conflict) and become available
  };
  Kind kind = Kind::kKeep;
  TreasureId treasure;
  StationId station;
  double charge_to_pct = 0.0;
  Vec2 goal_m;
  std::int64_t duration_iterations = 0;

  static Command fetch(TreasureId j) {
    Command c;
    c.kind = Kind::kFetch;
    c.treasure = j;
    return c;
  }
  static Command charge(StationId s, double charge_to_pct) {
    Command c;
    c.kind = Kind::kCharge;
    c.station = s;
    c.charge_to_pct = charge_to_pct;
    return c;
  }
  static Command wait_for_station(double charge_to_pct) {
    Command c;
    c.kind = Kind::kWaitForStation;
    c.charge_to_pct = charge_to_pct;
    return c;
  }
  static Command escape(Vec2 goal_m, std::int64_t duration_iterations) {
    Command c;
    c.kind = Kind::kEscape;
    c.goal_m = goal_m;
    c.duration_iterations = duration_iterations;
    return c;
  }
  static Command reconnect(Vec2 goal_m) {
    Command c;
    c.kind = Kind::kReconnect;
    c.goal_m = goal_m;
    return c;
  }
  static Command park(Vec2 goal_m) {
    Command c;
    c.kind = Kind::kPark;
    c.goal_m = goal_m;
    return c;
  }
  static Command release() {
    Command c;
    c.kind = Kind::kRelease;
    return c;
  }
};

}  // namespace endure
