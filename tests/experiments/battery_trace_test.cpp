// The battery trace of reproduce's battery figures, and the CSV the Python plotter reads.
#include "endure/experiments/battery_trace.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "endure/scenario/scenario_def.hpp"

namespace {

// The battery trace samples iteration 0 (full batteries) and then every 10 iterations, and the
// batteries drain in between: a run of 100 iterations has 11 samples per robot.
TEST(BatteryTrace, SamplesEveryTenIterationsFromFullBatteries) {
  const endure::ScenarioDef base = endure::paper_scenario_def();
  const endure::BatteryTrace t = endure::record_battery(base, {0, "x", {}, 1, 100}, 10);
  ASSERT_EQ(t.time_s.size(), 11u);
  EXPECT_DOUBLE_EQ(t.time_s.front(), 0.0);
  EXPECT_NEAR(t.time_s.back(), 100 * base.dt_s, 1e-9);
  ASSERT_EQ(t.energy_pct.size(), static_cast<std::size_t>(base.robots.count));
  for (const auto& e : t.energy_pct) {
    ASSERT_EQ(e.size(), 11u);
    EXPECT_DOUBLE_EQ(e.front(), base.robots.params.initial_energy_pct);
    EXPECT_LT(e.back(), e.front());
  }
  EXPECT_DOUBLE_EQ(t.min_energy_pct, base.policy.min_energy_pct);
}

// One header naming each robot's column, then one row per sample, numbers that read back exactly.
TEST(BatteryTrace, CsvHasAColumnPerRobotAndARowPerSample) {
  endure::BatteryTrace t;
  t.time_s = {0.0, 0.333};
  t.energy_pct = {{100.0, 99.9}, {100.0, 0.1 + 0.2}};
  t.min_energy_pct = 5.0;
  std::istringstream in(endure::battery_csv_text(t));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,min_energy_pct,robot_0_energy_pct,robot_1_energy_pct");
  std::getline(in, line);
  EXPECT_EQ(line, "0,5,100,100");
  std::getline(in, line);
  EXPECT_EQ(line, "0.333,5,99.9,0.30000000000000004");
  EXPECT_FALSE(std::getline(in, line));
}

}  // namespace
