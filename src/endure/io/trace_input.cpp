#include "endure/io/trace_input.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "endure/core/errors.hpp"

namespace endure {

namespace {

using nlohmann::json;

// Collects problems for one file so that every mistake is reported at once (design.md, errors).
class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(std::string key, std::string message) {
    list_.push_back({file_, std::move(key), std::move(message)});
  }
  bool empty() const { return list_.empty(); }
  [[noreturn]] void raise() { throw InputError(std::move(list_)); }

 private:
  std::string file_;
  std::vector<InputProblem> list_;
};

constexpr std::array<std::string_view, 6> kKnownKeys = {"profile", "iterations",    "controller",
                                                        "barrier", "initial_poses", "goals"};

std::string indexed(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

// A string-valued key that must be one of `choices`; returns the index of the choice or -1.
int read_choice(const json& root, const std::string& key,
                std::initializer_list<const char*> choices, Problems& problems, int fallback) {
  if (!root.contains(key)) {
    if (fallback < 0) problems.add(key, "missing");
    return fallback;
  }
  const json& value = root.at(key);
  std::string expected;
  int index = 0;
  for (const char* c : choices) {
    if (value.is_string() && value.get<std::string>() == c) return index;
    expected += (expected.empty() ? "\"" : ", \"") + std::string(c) + "\"";
    ++index;
  }
  problems.add(key, "must be one of " + expected);
  return -1;
}

std::int64_t read_iterations(const json& root, Problems& problems) {
  if (!root.contains("iterations")) {
    problems.add("iterations", "missing");
    return 0;
  }
  const json& value = root.at("iterations");
  if (!value.is_number_integer()) {
    problems.add("iterations", "must be an integer");
    return 0;
  }
  const bool too_big = value.is_number_unsigned()
                           ? value.get<std::uint64_t>() > std::uint64_t{kMaxTraceIterations}
                           : value.get<std::int64_t>() > kMaxTraceIterations;
  if (too_big) {
    problems.add("iterations", "must be at most " + std::to_string(kMaxTraceIterations));
    return 0;
  }
  const std::int64_t k = value.get<std::int64_t>();
  if (k < 0) problems.add("iterations", "must not be negative");
  return k;
}

// A fixed-length array of finite numbers, e.g. [x, y, theta].
template <std::size_t N>
bool read_numbers(const json& value, const std::string& key, const char* shape, Problems& problems,
                  std::array<double, N>& out) {
  if (!value.is_array() || value.size() != N) {
    problems.add(key, std::string("must be an array ") + shape);
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < N; ++i) {
    const json& x = value[i];
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      problems.add(indexed(key, i), "must be a finite number");
      ok = false;
    } else {
      out[i] = x.get<double>();
    }
  }
  return ok;
}

// The array under `key`, or nullptr (with a problem) if it is missing, not an array or too long.
const json* read_list(const json& root, const std::string& key, Problems& problems) {
  if (!root.contains(key)) {
    problems.add(key, "missing");
    return nullptr;
  }
  const json& value = root.at(key);
  if (!value.is_array()) {
    problems.add(key, "must be an array");
    return nullptr;
  }
  if (value.empty()) {
    problems.add(key, "must list at least one robot");
    return nullptr;
  }
  if (value.size() > kMaxTraceRobots) {
    problems.add(key, "has " + std::to_string(value.size()) + " entries; at most " +
                          std::to_string(kMaxTraceRobots) + " robots are supported");
    return nullptr;
  }
  return &value;
}

std::vector<Pose> read_poses(const json& root, Problems& problems) {
  std::vector<Pose> poses;
  const json* list = read_list(root, "initial_poses", problems);
  if (list == nullptr) return poses;
  for (std::size_t i = 0; i < list->size(); ++i) {
    std::array<double, 3> v{};
    if (read_numbers<3>((*list)[i], indexed("initial_poses", i), "[x, y, theta]", problems, v)) {
      poses.push_back({v[0], v[1], v[2]});
    }
  }
  return poses;
}

std::vector<Vec2> read_goals(const json& root, Problems& problems) {
  std::vector<Vec2> goals;
  const json* list = read_list(root, "goals", problems);
  if (list == nullptr) return goals;
  for (std::size_t i = 0; i < list->size(); ++i) {
    std::array<double, 2> v{};
    if (read_numbers<2>((*list)[i], indexed("goals", i), "[x, y]", problems, v)) {
      goals.push_back({v[0], v[1]});
    }
  }
  return goals;
}

void check_unknown_keys(const json& root, Problems& problems) {
  for (const auto& [key, value] : root.items()) {
    bool known = false;
    for (std::string_view k : kKnownKeys) known = known || key == k;
    if (!known) problems.add(key, "unknown key");
  }
}

}  // namespace

TraceInput parse_trace_input(std::string_view json_text, const std::string& file) {
  Problems problems(file);
  if (json_text.size() > kMaxTraceFileBytes) {
    problems.add("", "input is " + std::to_string(json_text.size()) + " bytes; the limit is " +
                         std::to_string(kMaxTraceFileBytes));
    problems.raise();
  }
  json root;
  // JSON lets a key repeat and nlohmann keeps the last silently; a trace must say it once.
  std::vector<std::set<std::string>> keys_by_object;
  std::vector<std::string> duplicates;
  const json::parser_callback_t find_duplicates = [&](int, json::parse_event_t event,
                                                      json& parsed) {
    if (event == json::parse_event_t::object_start) keys_by_object.emplace_back();
    if (event == json::parse_event_t::object_end && !keys_by_object.empty())
      keys_by_object.pop_back();
    if (event == json::parse_event_t::key && !keys_by_object.empty() &&
        !keys_by_object.back().insert(parsed.get<std::string>()).second)
      duplicates.push_back(parsed.get<std::string>());
    return true;
  };
  try {
    root = json::parse(json_text.begin(), json_text.end(), find_duplicates);
  } catch (const json::parse_error& e) {
    problems.add("", std::string("malformed JSON: ") + e.what());
    problems.raise();
  } catch (const json::out_of_range& e) {
    // nlohmann rejects numbers beyond the double range (e.g. 1e999) while parsing.
    problems.add("", std::string("number is not a finite double: ") + e.what());
    problems.raise();
  }
  if (!root.is_object()) {
    problems.add("", "must be a JSON object");
    problems.raise();
  }
  for (const std::string& key : duplicates)
    problems.add(key, "the key appears more than once (JSON readers would keep only one)");
  if (!problems.empty()) problems.raise();
  check_unknown_keys(root, problems);

  TraceInput input;
  const int profile = read_choice(root, "profile", {"v1", "v2"}, problems, -1);
  if (profile >= 0) {
    input.profile_name = profile == 0 ? "v1" : "v2";
    input.profile = robotarium_profile(input.profile_name);
  }
  input.iterations = read_iterations(root, problems);
  const int controller =
      read_choice(root, "controller", {"si_position", "unicycle_position"}, problems, -1);
  input.controller =
      controller == 1 ? TraceController::kUnicyclePosition : TraceController::kSiPosition;
  const int barrier = read_choice(root, "barrier", {"none", "unicycle_with_boundary"}, problems, 0);
  input.barrier = barrier == 1 ? TraceBarrier::kUnicycleWithBoundary : TraceBarrier::kNone;

  const std::size_t pose_count = root.contains("initial_poses") && root["initial_poses"].is_array()
                                     ? root["initial_poses"].size()
                                     : 0;
  const std::size_t goal_count =
      root.contains("goals") && root["goals"].is_array() ? root["goals"].size() : 0;
  input.initial_poses = read_poses(root, problems);
  input.goals = read_goals(root, problems);
  if (input.barrier == TraceBarrier::kUnicycleWithBoundary && pose_count > kMaxTraceBarrierRobots &&
      pose_count <= kMaxTraceRobots)
    problems.add("initial_poses",
                 "has " + std::to_string(pose_count) + " robots; with the barrier at most " +
                     std::to_string(kMaxTraceBarrierRobots) +
                     " are supported (its candidate pairs grow with the square of a crowded team)");
  if (pose_count > 0 && goal_count > 0 && pose_count != goal_count) {
    problems.add("goals", "has " + std::to_string(goal_count) + " entries but initial_poses has " +
                              std::to_string(pose_count) + " (one goal per robot)");
  }
  if (!problems.empty()) problems.raise();
  return input;
}

TraceInput load_trace_input(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxTraceFileBytes)
    throw InputError(path, "",
                     "file is " + std::to_string(size) + " bytes; the limit is " +
                         std::to_string(kMaxTraceFileBytes));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.is_open()) throw InputError(path, "", "cannot read file");
  return parse_trace_input(text.str(), path);
}

}  // namespace endure
