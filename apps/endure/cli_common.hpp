// Helpers shared by the subcommands: loading the scenario a user names (or the embedded paper
// scenario), applying --set overrides, and the one place bad input becomes exit code 2.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "endure/scenario/scenario.hpp"

namespace endure::cli {

inline constexpr int kExitBadInput = 2;

/// The scenario options most subcommands take.
struct ScenarioOptions {
  std::string file;              ///< empty: the embedded paper scenario
  std::vector<std::string> set;  ///< "key=value" overrides, applied in order
  /// Overrides a flag stands for ({"--policy greedy", "policy.name=\"greedy\""}), applied after
  /// `set`; a problem they cause names the flag.
  std::vector<std::pair<std::string, std::string>> flags;
};

/// A CLI11 check on the text of an integer option: decimal digits that fit in [0, max]. It runs
/// before CLI11 converts the text, which would otherwise clamp an overflowing number silently.
CLI::Validator whole_number_at_most(std::uint64_t max);

/// A CLI11 check on the text of an integer option: a whole number in [lo, hi], with a message
/// that states the bounds readably ("at least 1" when hi is the type's maximum).
CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi);

/// A CLI11 check on the text of a real option: a finite number in [lo, hi] (NaN, inf and
/// overflowing text such as 1e999 are refused), bounds printed in shortest form.
CLI::Validator real_number_in(double lo, double hi);

/// Adds the positional SCENARIO argument and --set to `cmd`.
void add_scenario_options(CLI::App& cmd, ScenarioOptions& options);

/// The help text of a --policy option: every name of the policy table.
std::string policy_option_help(const std::string& lead);

/// Loads, overrides and validates; throws InputError listing every problem.
Scenario load_scenario(const ScenarioOptions& options);

/// A file a command reads or writes, with the argument or option that names it.
struct NamedPath {
  std::string option;  ///< e.g. "--out", "recording"
  std::string path;
};

/// Refuses (InputError, exit code 2) an output that is one of the inputs (same device and
/// inode, so links and other spellings of the path count) or the same file as another output.
/// Call it before reading anything: a refused command writes nothing and leaves inputs as
/// they are.
void refuse_outputs_over_inputs(const std::vector<NamedPath>& inputs,
                                const std::vector<NamedPath>& outputs);

/// Runs `body`, turning InputError into messages on stderr and exit code 2, and any other
/// exception into a message and exit code 1. Returns the exit code.
int guarded(const std::function<int()>& body);

}  // namespace endure::cli
