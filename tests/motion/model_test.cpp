// The static model: built once from a scenario, its profile bounded by the scenario's arena and
// its planner around the scenario's obstacles; a simulation and its policy share it.
#include "endure/motion/model.hpp"

#include <gtest/gtest.h>

#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

TEST(Model, TheProfileIsBoundedByTheScenariosArena) {
  const ScenarioDef def = scaled_paper_scenario_def(100);
  const Model model(make_scenario(def));
  EXPECT_EQ(model.profile().boundary_x_min_m, def.arena.x_min_m);
  EXPECT_EQ(model.profile().boundary_x_max_m, def.arena.x_max_m);
  EXPECT_EQ(model.profile().boundary_y_min_m, def.arena.y_min_m);
  EXPECT_EQ(model.profile().boundary_y_max_m, def.arena.y_max_m);
  EXPECT_GT(def.arena.x_max_m, robotarium_profile(def.robotarium_profile).boundary_x_max_m);
  EXPECT_EQ(model.scenario().robot_count(), 100u);
}

TEST(Model, ThePlannerPlansAroundTheScenariosObstacles) {
  ScenarioDef def = paper_scenario_def();
  def.obstacles.discs = {{{0.4, 0.0}, 0.15}};
  const Model model(make_scenario(def));
  ASSERT_TRUE(model.planner().has_obstacles());
  EXPECT_GT(model.planner().path_length_m({0.0, 0.0}, {0.8, 0.0}), 0.81);
}

TEST(Model, ASimulationOwnsOneModelThatOutlivesAMove) {
  Simulation a(make_scenario(paper_scenario_def()), "energy-aware", 1);
  const Model* model = &a.model();
  Simulation b = std::move(a);
  EXPECT_EQ(&b.model(), model);
  EXPECT_EQ(&b.scenario(), &model->scenario());
  b.step();  // the policy still reads the model it was made with
  EXPECT_EQ(b.world().iteration, 1);
}

}  // namespace
}  // namespace endure
