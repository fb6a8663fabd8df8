#include "cli_common.hpp"

#include <charconv>
#include <iostream>
#include <string>

#include "endure/core/errors.hpp"
#include "endure/experiments/runner.hpp"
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
  return make_command_scenario(std::move(def),
                               options.file.empty() ? "<embedded paper scenario>" : options.file,
                               options.set, options.flags);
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

CLI::Validator whole_number_at_most(std::uint64_t max) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec == std::errc::invalid_argument || ptr != end)
          return "'" + text + "' is not a whole number";
        if (ec == std::errc::result_out_of_range || value > max)
          return "'" + text + "' is larger than " + std::to_string(max);
        return {};
      },
      "0.." + std::to_string(max));
}

}  // namespace endure::cli
