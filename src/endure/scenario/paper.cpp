// The paper scenario (paper-spec.md, "The default scenario"): ScenarioDef's defaults plus the
// sites of the authors' public code layout. scenarios/paper.toml spells out the same def.
#include "endure/scenario/scenario_def.hpp"

namespace endure {

ScenarioDef paper_scenario_def() {
  ScenarioDef def;
  // Values differ so that value-aware allocation can matter (paper-spec.md, our choice).
  def.sites.treasures = {{{0.0, 0.0}, 5.0},
                         {{0.0, 0.8}, 7.0},
                         {{0.0, -0.8}, 3.0},
                         {{0.8, 0.0}, 9.0},
                         {{-0.8, 0.0}, 1.0}};
  def.sites.bins = {{{-1.3, -0.7}}, {{-1.1, -0.7}}, {{-0.9, -0.7}}, {{-0.7, -0.7}}, {{-0.5, -0.7}}};
  def.sites.stations = {{{-1.3, 0.8}}, {{1.3, 0.8}}};
  return def;
}

}  // namespace endure
