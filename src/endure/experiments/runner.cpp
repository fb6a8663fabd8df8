#include "endure/experiments/runner.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include <toml++/toml.h>

#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"

namespace endure {

Scenario make_run_scenario(const ScenarioDef& base, const RunSpec& spec, const std::string& file) {
  ScenarioDef def = base;
  apply_overrides(def, spec.overrides);
  // Seed and length go into the def too, so scenario_hash is the one `endure run` reports.
  def.seed = spec.seed;
  def.iterations = spec.iterations;
  return make_scenario(std::move(def), file);
}

namespace {

std::string plain_text(const toml::table& doc, const std::string& key) {
  const toml::node_view<const toml::node> node = doc.at_path(key);
  if (!node) return "";
  if (const auto s = node.value_exact<std::string>()) return *s;
  if (const auto b = node.value_exact<bool>()) return *b ? "true" : "false";
  if (const auto i = node.value_exact<std::int64_t>()) return std::to_string(*i);
  if (const auto d = node.value_exact<double>()) return format_number(*d);
  std::ostringstream out;
  out << node;
  return out.str();
}

}  // namespace

std::string plain_value(const ScenarioDef& def, const std::string& key) {
  // The scenario as the TOML writer spells it, so every key --set accepts has its value here.
  return plain_text(toml::parse(to_toml(def)), key);
}

std::string override_key(const std::string& assignment) {
  std::string key = assignment.substr(0, assignment.find('='));
  const auto first = key.find_first_not_of(" \t");
  const auto last = key.find_last_not_of(" \t");
  return first == std::string::npos ? "" : key.substr(first, last - first + 1);
}

std::string assignment_setting(const std::vector<std::string>& assignments,
                               const std::string& key) {
  for (auto it = assignments.rbegin(); it != assignments.rend(); ++it) {
    const std::string k = override_key(*it);
    if (key == k || key.rfind(k + ".", 0) == 0 || key.rfind(k + "[", 0) == 0) return *it;
  }
  return "";
}

std::vector<ParameterValue> parameter_values(const ScenarioDef& base, const RunSpec& spec,
                                             const std::vector<std::string>& keys) {
  std::vector<ParameterValue> values;
  if (keys.empty()) return values;
  ScenarioDef def = base;
  apply_overrides(def, spec.overrides);
  const toml::table doc = toml::parse(to_toml(def));
  for (const std::string& key : keys) values.emplace_back(key, plain_text(doc, key));
  return values;
}

std::vector<std::pair<std::string, std::string>> run_option_flags(const std::string& policy,
                                                                  std::int64_t seed,
                                                                  std::int64_t iterations) {
  std::vector<std::pair<std::string, std::string>> flags;
  if (!policy.empty()) flags.emplace_back("--policy " + policy, "policy.name=\"" + policy + "\"");
  if (seed >= 0) flags.emplace_back("--seed", "seed=" + std::to_string(seed));
  if (iterations >= 0)
    flags.emplace_back("--iterations", "iterations=" + std::to_string(iterations));
  return flags;
}

Scenario make_command_scenario(ScenarioDef base, const std::string& source,
                               const std::vector<std::string>& set,
                               const std::vector<std::pair<std::string, std::string>>& flags) {
  apply_overrides(base, set);
  for (const auto& [flag, assignment] : flags) apply_override(base, assignment);
  try {
    return make_scenario(std::move(base), source);
  } catch (const InputError& e) {
    // A problem with a key that a --set changed is that --set's, not the base scenario's.
    std::vector<InputProblem> problems = e.problems();
    for (InputProblem& p : problems) {
      const std::string setting = assignment_setting(set, p.key);
      if (!setting.empty()) p.file = "--set " + setting;
      for (const auto& [flag, assignment] : flags)
        if (!assignment_setting({assignment}, p.key).empty()) p.file = flag;
    }
    throw InputError(std::move(problems));
  }
}

unsigned resolve_jobs(unsigned jobs) {
  if (jobs > 0) return jobs;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

std::vector<RunRecord> run_all(const ScenarioDef& base, const std::vector<RunSpec>& specs,
                               unsigned jobs, const RunDone& on_done) {
  std::vector<RunRecord> records(specs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex mutex;

  auto worker = [&] {
    for (;;) {
      if (failed.load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= specs.size()) return;
      try {
        const Scenario scenario = make_run_scenario(base, specs[k]);
        RunRequest request;
        request.seed = specs[k].seed;
        request.iterations = specs[k].iterations;
        RunRecord record{specs[k], run_simulation(scenario, request)};
        // Slot k belongs to this thread alone; only the callback needs the lock.
        records[k] = std::move(record);
        if (on_done) {
          const std::lock_guard lock(mutex);
          on_done(records[k]);
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed.store(true);
        return;
      }
    }
  };

  const unsigned n = std::min<unsigned>(
      resolve_jobs(jobs), static_cast<unsigned>(std::max<std::size_t>(specs.size(), 1)));
  std::vector<std::thread> pool;
  pool.reserve(n);
  for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return records;
}

}  // namespace endure
