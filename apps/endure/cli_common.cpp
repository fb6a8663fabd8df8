#include "cli_common.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "endure/core/errors.hpp"
#include "endure/experiments/runner.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/policy/policy.hpp"

namespace endure::cli {

void add_scenario_options(CLI::App& cmd, ScenarioOptions& options) {
  cmd.add_option("scenario", options.file,
                 "Scenario TOML file (default: the embedded paper scenario, scenarios/paper.toml)");
  cmd.add_option("--set", options.set, "Override a scenario key, e.g. --set robots.count=20")
      ->type_name("KEY=VALUE");
}

std::string policy_option_help(const std::string& lead) {
  std::string names;
  for (const std::string& name : policy_names()) names += (names.empty() ? "" : ", ") + name;
  return lead + ": " + names + " (`endure policies` describes them)";
}

Scenario load_scenario(const ScenarioOptions& options) {
  ScenarioDef def = options.file.empty() ? paper_scenario_def() : load_scenario_file(options.file);
  return make_command_scenario(std::move(def),
                               options.file.empty() ? "<embedded paper scenario>" : options.file,
                               options.set, options.flags);
}

namespace {

/// The file `path` names (after links), or nothing if it does not exist yet.
std::optional<std::pair<dev_t, ino_t>> file_identity(const std::string& path) {
  struct stat st = {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return std::make_pair(st.st_dev, st.st_ino);
}

/// Two outputs that do not exist yet are the same if their absolute, normalized paths are.
std::string spelled_path(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  return ec ? std::filesystem::absolute(path).lexically_normal().string() : p.string();
}

}  // namespace

void refuse_outputs_over_inputs(const std::vector<NamedPath>& inputs,
                                const std::vector<NamedPath>& outputs) {
  std::vector<InputProblem> problems;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const NamedPath& out = outputs[k];
    if (out.path.empty()) continue;
    const auto id = file_identity(out.path);
    for (const NamedPath& in : inputs)
      if (id && id == file_identity(in.path))
        problems.push_back({out.path, out.option,
                            "is the input " + in.path + " (" + in.option +
                                "); writing it would destroy the input: give another file"});
    for (std::size_t j = 0; j < k; ++j) {
      const NamedPath& other = outputs[j];
      if (other.path.empty()) continue;
      const bool same =
          id ? id == file_identity(other.path) : spelled_path(out.path) == spelled_path(other.path);
      if (same)
        problems.push_back({out.path, out.option,
                            "is also the output of " + other.option + ": give another file"});
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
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

namespace {

std::string bounds_text(std::int64_t lo, std::int64_t hi) {
  if (hi == std::numeric_limits<std::int64_t>::max()) return "at least " + std::to_string(lo);
  return "in " + std::to_string(lo) + ".." + std::to_string(hi);
}

}  // namespace

CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        std::int64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec == std::errc::invalid_argument || ptr != end)
          return "'" + text + "' is not a whole number";
        if (ec == std::errc::result_out_of_range || value < lo || value > hi)
          return "'" + text + "' must be a whole number " + bounds_text(lo, hi);
        return {};
      },
      bounds_text(lo, hi));
}

CLI::Validator real_number_in(double lo, double hi) {
  const std::string range = fmt::format("{}..{}", lo, hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size())
          return "'" + text + "' is not a number";
        if (!std::isfinite(value) || errno == ERANGE)
          return "'" + text + "' is not a finite number";
        if (value < lo || value > hi) return "'" + text + "' must be in " + range;
        return {};
      },
      range);
}

}  // namespace endure::cli
