// Scenario files: TOML in, TOML out, and `--set key=value` overrides. The keys are those of
// scenario/fields.hpp (the field names of ScenarioDef); scenarios/paper.toml documents the format.
//
// A file starts from the built-in defaults of ScenarioDef (paper robots, energy model and policy,
// but NO sites), unless its top-level `base = "paper"` starts it from paper_scenario_def(). Keys
// given replace the base's values; an array of tables ([[sites.treasures]] etc.) replaces the
// base's whole list. These functions check syntax, keys and types; validate() checks values.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "endure/io/toml_limits.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Files above this size are refused before parsing (input limits).
inline constexpr std::size_t kMaxScenarioFileBytes = 8u * 1024u * 1024u;
/// Brackets/braces and dotted keys nested deeper than this are refused before parsing (toml++
/// recurses per level: parser stack safety).
inline constexpr int kMaxScenarioNesting = kMaxTomlNesting;
/// Longest list accepted (sites, obstacles, vertices, poses, robot overrides): the robot limit
/// of validate(), as a guard against typos and generated files that would exhaust memory.
inline constexpr std::size_t kMaxScenarioListLength = 100'000;

/// Reads and parses a scenario file. Throws InputError listing every problem (missing or
/// unreadable file, too large, malformed TOML with line:column, unknown key with a suggestion,
/// wrong type, non-finite number), each naming `path` and the key path.
ScenarioDef load_scenario_file(const std::string& path);

/// As load_scenario_file() on `text`; `source_name` names the input in problems.
ScenarioDef parse_scenario_toml(std::string_view text, const std::string& source_name);

/// Applies one "key.path=value" assignment; the right side is a TOML value ("20", "[0, 0.8]",
/// "true", "\"greedy\""), or a bare word for string keys (policy.name=greedy). Elements of arrays
/// of tables are addressed as sites.treasures[2].value; index == size appends an element; the
/// whole array can be replaced with an array of inline tables. Throws InputError (file "--set").
void apply_override(ScenarioDef& def, std::string_view assignment);

/// Applies every assignment in order; throws one InputError listing every problem found.
void apply_overrides(ScenarioDef& def, const std::vector<std::string>& assignments);

/// Canonical TOML for `def`: every key, in fields.hpp order, doubles in their shortest form that
/// parses back to the same bits. parse_scenario_toml(to_toml(d)) reproduces d exactly.
std::string to_toml(const ScenarioDef& def);

}  // namespace endure
