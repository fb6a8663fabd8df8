# Sources of the policy module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  policy/energy_aware.cpp
  policy/energy_auction.cpp
  policy/agent_rules.cpp
  policy/energy_deadlock.cpp
  policy/deadlock_rules.cpp
  policy/energy_recharge.cpp
  policy/station_rules.cpp
  policy/energy_planning.cpp
  policy/energy_planning_nearest.cpp
  policy/greedy_baseline.cpp
  policy/registry.cpp
  policy/agent.cpp
  policy/robot_records.cpp
  policy/hungarian.cpp
  policy/cbaa.cpp
  policy/booking.cpp
  policy/booking_schedule.cpp
  policy/centralized.cpp
)
