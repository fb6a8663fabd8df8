// The static model of one run, built once before it starts and immutable after: the validated
// scenario (with its site grids), the path planner around its obstacles and the Robotarium
// profile with the scenario's arena as boundary. A policy is handed it when it is made, so it
// needs no set-up on its first decision.
#pragma once

#include "endure/motion/path_planner.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

class Model {
 public:
  explicit Model(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  const ScenarioDef& def() const { return scenario_.def(); }
  const PathPlanner& planner() const { return planner_; }
  /// The scenario's Robotarium profile, its boundary the scenario's arena (identical to the
  /// testbed's for the paper arena; larger for scaled-up scenes).
  const RobotariumProfile& profile() const { return profile_; }

 private:
  Scenario scenario_;
  RobotariumProfile profile_;
  PathPlanner planner_;
};

}  // namespace endure
