#include "endure/policy/station_rules.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

// The paper's stations: 0 at (-1.3, 0.8), 1 at (1.3, 0.8). A robot at (0.9, 0.5) is 0.5 m from
// station 1 and 2.2 m from station 0 (about 1.1 % and 4.9 % of battery at the paper's rates).
struct TwoStations {
  Scenario scenario = make_scenario(paper_scenario_def());
  PathPlanner planner{scenario.def().arena, scenario.def().obstacles};
  std::vector<std::int32_t> both{0, 1};
  Vec2 near_station_1{0.9, 0.5};
  StationId home(double energy_pct, double residents_0, double residents_1,
                 bool station_1_in_service = true) const {
    return home_station(
        scenario, planner, 0, near_station_1, energy_pct, both, StationId{1},
        [&](std::size_t s) { return s == 0 || station_1_in_service; },
        [&](std::size_t s) { return s == 0 ? residents_0 : residents_1; });
  }
};

TEST(HomeStation, IsTheNearestWhenNoStationHasResidents) {
  const TwoStations t;
  EXPECT_EQ(t.home(80.0, 0.0, 0.0), StationId{1});
}

TEST(HomeStation, IsTheLeastCrowdedWhenAResidentOutweighsTheExtraTravel) {
  const TwoStations t;
  EXPECT_EQ(t.home(80.0, 0.0, 1.0), StationId{0});  // 20 % per resident against 3.8 % more travel
  EXPECT_EQ(t.home(80.0, 1.0, 1.0), StationId{1});  // equal crowds: travel decides
}

TEST(HomeStation, SkipsStationsOutOfServiceOrOutOfReachAboveEMin) {
  const TwoStations t;
  EXPECT_EQ(t.home(80.0, 3.0, 0.0, false), StationId{0});
  // 22 % left: station 0's 4.9 % would leave less than E_min (20 %); station 1 is crowded but
  // the only one in reach.
  EXPECT_EQ(t.home(22.0, 0.0, 3.0), StationId{1});
  // Neither in reach: the fallback.
  EXPECT_EQ(t.home(20.5, 0.0, 0.0, false), StationId{1});
}

TEST(GivesWayTo, TheRobotWithLessEnergyGoesFirstTiesToTheLowerId) {
  EXPECT_TRUE(gives_way_to(50.0, 3, 40.0, 5));
  EXPECT_FALSE(gives_way_to(40.0, 5, 50.0, 3));
  EXPECT_TRUE(gives_way_to(40.0, 5, 40.0, 3));
  EXPECT_FALSE(gives_way_to(40.0, 3, 40.0, 5));
}

}  // namespace
}  // namespace endure
