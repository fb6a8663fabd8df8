#include "cli_common.hpp"

#include <iostream>

#include "endure/core/errors.hpp"
#include "endure/io/scenario_toml.hpp"

namespace endure::cli {

void add_scenario_options(CLI::App& cmd, ScenarioOptions& options) {
  cmd.add_option("scenario", options.file,
                 "Scenario TOML file (default: the embedded paper scenario, scenarios/paper.toml)");
  cmd.add_option("--set", options.set, "Override a scenario key, e.g. --set robots.count=20")
      ->type_name("KEY=VALUE");
}

Scenario load_scenario(const ScenarioOptions& options) {
  ScenarioDef def = options.file.empty() ? paper_scenario_def() : load_scenario_file(options.file);
  apply_overrides(def, options.set);
  return make_scenario(std::move(def),
                       options.file.empty() ? "<embedded paper scenario>" : options.file);
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    for (const InputProblem& p : e.problems())
      std::cerr << "endure: error: " << p.to_string() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "endure: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace endure::cli
