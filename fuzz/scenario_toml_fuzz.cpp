// Fuzzes the scenario loader: TOML text -> ScenarioDef -> validated Scenario, the way
// `endure run SCENARIO.toml --set ...` reads it. Lines "#@set key=value" (TOML comments, so the
// file still parses) are applied as --set overrides afterwards. Bad input must end in InputError;
// anything else (a crash, a sanitizer report, another exception) is a bug. A valid scenario must
// also survive the canonical writer: parse(to_toml(def)) is the same scenario (same hash).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/scenario/scenario.hpp"

namespace {

std::vector<std::string> set_lines(std::string_view text) {
  constexpr std::string_view kMarker = "#@set ";
  std::vector<std::string> out;
  for (std::size_t at = text.find(kMarker); at != std::string_view::npos;
       at = text.find(kMarker, at + 1)) {
    const std::size_t begin = at + kMarker.size();
    const std::size_t end = text.find('\n', begin);
    out.emplace_back(text.substr(begin, end == std::string_view::npos ? end : end - begin));
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  endure::ScenarioDef def;
  try {
    def = endure::parse_scenario_toml(text, "fuzz.toml");
    endure::apply_overrides(def, set_lines(text));
  } catch (const endure::InputError&) {
    return 0;
  }
  std::uint64_t hash = 0;
  try {
    hash = endure::make_scenario(def, "fuzz.toml").hash();
  } catch (const endure::InputError&) {
    return 0;
  }
  // The writer's promise (scenario_toml.hpp): a valid def round-trips exactly.
  const endure::ScenarioDef again = endure::parse_scenario_toml(endure::to_toml(def), "canonical");
  if (endure::make_scenario(again, "canonical").hash() != hash) std::abort();
  return 0;
}
