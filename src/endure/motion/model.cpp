#include "endure/motion/model.hpp"

#include <utility>

namespace endure {

namespace {

RobotariumProfile profile_for(const ScenarioDef& def) {
  RobotariumProfile profile = robotarium_profile(def.robotarium_profile);
  profile.boundary_x_min_m = def.arena.x_min_m;
  profile.boundary_x_max_m = def.arena.x_max_m;
  profile.boundary_y_min_m = def.arena.y_min_m;
  profile.boundary_y_max_m = def.arena.y_max_m;
  return profile;
}

}  // namespace

Model::Model(Scenario scenario)
    : scenario_(std::move(scenario)),
      profile_(profile_for(scenario_.def())),
      planner_(scenario_.def().arena, scenario_.def().obstacles) {}

}  // namespace endure
