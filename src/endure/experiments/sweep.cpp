#include "endure/experiments/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "endure/core/errors.hpp"
#include "endure/experiments/sweep_internal.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/folder_lock.hpp"
#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

using sweep_detail::parse_number;

struct Point {
  std::string label;
  std::vector<std::string> overrides;
};

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i > 0 ? std::string(sep) : "") + parts[i];
  return out;
}

// Re-labels problems from apply_override ("--set") so they name the sweep file and entry.
void collect(const InputError& e, const std::string& file, const std::string& where,
             std::vector<InputProblem>& out) {
  for (const InputProblem& p : e.problems())
    out.push_back({file, where, p.key.empty() ? p.message : p.key + ": " + p.message});
}

/// The --set argument behind a problem with `key`; all of them if none set it.
std::string set_that_changed(const std::vector<std::string>& assignments, const std::string& key) {
  const std::string a = assignment_setting(assignments, key);
  return a.empty() ? join(assignments, " --set ") : a;
}

std::vector<Point> expand_points(const SweepDef& def) {
  std::vector<Point> points;
  const std::vector<SweepRunDef> entries =
      def.runs.empty() ? std::vector<SweepRunDef>{{}} : def.runs;
  for (const SweepRunDef& entry : entries) {
    // Odometer over the grid axes, last axis fastest.
    std::vector<std::size_t> at(def.grid.size(), 0);
    for (;;) {
      Point p;
      p.overrides = def.set;
      p.overrides.insert(p.overrides.end(), entry.overrides.begin(), entry.overrides.end());
      std::vector<std::string> label;
      if (!entry.name.empty())
        label.push_back(entry.name);
      else if (!entry.overrides.empty())
        label.push_back(join(entry.overrides, " "));
      for (std::size_t a = 0; a < def.grid.size(); ++a) {
        const std::string o = def.grid[a].key + "=" + def.grid[a].values[at[a]];
        p.overrides.push_back(o);
        label.push_back(o);
      }
      p.label = label.empty() ? "base" : join(label, " ");
      points.push_back(std::move(p));
      std::size_t a = def.grid.size();
      while (a > 0 && ++at[a - 1] == def.grid[a - 1].values.size()) at[--a] = 0;
      if (a == 0) break;
    }
  }
  return points;
}

std::vector<InputProblem> check_entries(const SweepDef& def, const ScenarioDef& base) {
  std::vector<InputProblem> problems;
  ScenarioDef with_set = base;
  try {
    apply_overrides(with_set, def.set);
  } catch (const InputError& e) {
    collect(e, def.source, "set", problems);
  }
  for (const SweepAxis& axis : def.grid)
    for (std::size_t k = 0; k < axis.values.size(); ++k) {
      ScenarioDef d = with_set;
      try {
        apply_override(d, axis.key + "=" + axis.values[k]);
      } catch (const InputError& e) {
        collect(e, def.source, fmt::format("grid.{}[{}]", axis.key, k), problems);
      }
    }
  for (std::size_t r = 0; r < def.runs.size(); ++r) {
    ScenarioDef d = with_set;
    try {
      apply_overrides(d, def.runs[r].overrides);
    } catch (const InputError& e) {
      collect(e, def.source, fmt::format("runs[{}]", r), problems);
    }
  }
  return problems;
}

/// What identifies a run in runs.csv beside its index: configuration, iterations, seed, overrides.
std::string run_identity(const std::string& configuration, const std::string& iterations,
                         const std::string& seed, const std::string& overrides) {
  return configuration + '\x1f' + iterations + '\x1f' + seed + '\x1f' + overrides;
}

std::size_t index_of(const std::vector<std::string>& row, const std::string& file) {
  bool ok = false;
  const double v = parse_number(row[0], ok);
  if (!ok || v < 0 || v != static_cast<double>(static_cast<std::size_t>(v)))
    throw InputError(file, "index", "not a run index: \"" + row[0] + "\"");
  return static_cast<std::size_t>(v);
}

void write_summaries(const std::string& dir, const CsvTable& table) {
  write_file_atomically((std::filesystem::path(dir) / "summary.csv").string(), summary_csv(table));
  write_file_atomically((std::filesystem::path(dir) / "summary.md").string(),
                        summary_markdown(table));
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return InputError("", "--seeds",
                      why + " (expected N for seeds 1..N, or a list 3,7,11), got \"" + text + "\"");
  };
  std::vector<std::uint64_t> numbers;
  for (std::size_t pos = 0; pos <= text.size();) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    std::uint64_t v = 0;
    const char* first = text.data() + pos;
    const char* last = text.data() + end;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (first == last || ec != std::errc() || ptr != last) throw bad("not a whole number");
    numbers.push_back(v);
    pos = end + 1;
  }
  if (numbers.size() == 1 && text.find(',') == std::string::npos) {
    if (numbers[0] < 1 || numbers[0] > kMaxSweepRuns)
      throw bad(fmt::format("a count must be 1..{}", kMaxSweepRuns));
    std::vector<std::uint64_t> seeds(numbers[0]);
    for (std::size_t k = 0; k < seeds.size(); ++k) seeds[k] = k + 1;
    return seeds;
  }
  if (numbers.size() > kMaxSweepRuns) throw bad("too many seeds");
  std::set<std::uint64_t> seen;
  for (std::uint64_t v : numbers)
    if (!seen.insert(v).second) throw bad(fmt::format("seed {} is listed twice", v));
  return numbers;
}

SweepPlan plan_sweep(const SweepDef& def, const std::vector<std::string>& extra_set) {
  SweepPlan plan;
  plan.base =
      def.scenario_file.empty() ? paper_scenario_def() : load_scenario_file(def.scenario_file);
  // A --set is checked on its own first, so its problems name it, not the sweep or the base.
  std::vector<InputProblem> problems;
  {
    ScenarioDef with_set = plan.base;
    for (const std::string& assignment : extra_set) {
      try {
        apply_override(with_set, assignment);
      } catch (const InputError& e) {
        collect(e, "--set " + assignment, "", problems);
      }
    }
    if (problems.empty())
      for (InputProblem& q : validate(with_set, "--set"))
        problems.push_back({"--set " + set_that_changed(extra_set, q.key), q.key, q.message});
    if (!problems.empty()) throw InputError(std::move(problems));
  }
  // Every run carries the --set overrides after the sweep's own `set`, so its row's overrides
  // reproduce it and a resume with other --set values is refused.
  SweepDef with_cli = def;
  with_cli.set.insert(with_cli.set.end(), extra_set.begin(), extra_set.end());
  problems = check_entries(with_cli, plan.base);
  if (!problems.empty()) throw InputError(std::move(problems));
  const std::vector<Point> points = expand_points(with_cli);
  for (const Point& p : points) {
    ScenarioDef d = plan.base;
    apply_overrides(d, p.overrides);
    for (InputProblem& q : validate(d, def.source))
      problems.push_back({def.source, "point \"" + p.label + "\": " + q.key, q.message});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  const auto add_parameter = [&plan](const std::string& key) {
    if (std::find(plan.parameters.begin(), plan.parameters.end(), key) == plan.parameters.end())
      plan.parameters.push_back(key);
  };
  for (const SweepAxis& axis : def.grid) add_parameter(axis.key);
  for (const SweepRunDef& entry : def.runs)
    for (const std::string& o : entry.overrides) add_parameter(override_key(o));
  if (static_cast<double>(points.size()) * static_cast<double>(def.iterations.size()) *
          static_cast<double>(def.seeds.size()) >
      static_cast<double>(kMaxSweepRuns))
    throw InputError(
        def.source, "seeds",
        fmt::format("{} points x {} lengths x {} seeds is more than {} runs", points.size(),
                    def.iterations.size(), def.seeds.size(), kMaxSweepRuns));
  for (const Point& p : points)
    for (std::int64_t n : def.iterations)
      for (std::uint64_t s : def.seeds)
        plan.runs.push_back({plan.runs.size(), p.label, p.overrides, s, n});
  return plan;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  bool ok_k = false;
  bool ok_n = false;
  const double k = slash == std::string::npos ? 0 : parse_number(text.substr(0, slash), ok_k);
  const double n = slash == std::string::npos ? 0 : parse_number(text.substr(slash + 1), ok_n);
  if (!ok_k || !ok_n || n < 1 || k < 0 || k >= n ||
      k != static_cast<double>(static_cast<std::size_t>(k)) ||
      n != static_cast<double>(static_cast<std::size_t>(n)))
    throw InputError("", "--shard", "expected K/N with 0 <= K < N, got \"" + text + "\"");
  return {static_cast<std::size_t>(k), static_cast<std::size_t>(n)};
}

std::vector<std::string> sweep_header(const ScenarioDef& base, const std::vector<RunSpec>& runs,
                                      const std::vector<std::string>& parameters) {
  std::vector<std::string> names;
  std::set<std::string> probed;
  for (const RunSpec& spec : runs) {
    const Scenario scenario = make_run_scenario(base, spec);
    if (!probed.insert(scenario.def().policy.name).second) continue;
    RunRequest request;
    request.seed = spec.seed;
    request.iterations = 0;
    for (const auto& [name, value] : run_simulation(scenario, request).metrics)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return runs_csv_header(parameters, names);
}

SweepOutcome run_sweep(const SweepPlan& plan, const std::string& out_dir, unsigned jobs,
                       Shard shard, const SweepProgress& progress) {
  SweepOutcome outcome;
  const std::vector<std::string> header = sweep_header(plan.base, plan.runs, plan.parameters);
  const std::string csv_path = (std::filesystem::path(out_dir) / "runs.csv").string();
  require_output_folder(out_dir);
  std::filesystem::create_directories(out_dir);
  // Held until the sorted runs.csv and the summaries are written: a second sweep into this
  // folder is refused instead of interleaving rows with ours.
  const FolderLock lock(out_dir);

  // Resume: keep every complete row that matches this sweep; refuse rows of another sweep.
  CsvTable table{header, {}};
  std::vector<bool> done(plan.runs.size(), false);
  std::size_t keep_bytes = 0;
  if (std::filesystem::exists(csv_path)) {
    RunsCsvFile existing = read_runs_csv(csv_path, true);
    if (existing.table.header != header)
      throw InputError(csv_path, "line 1",
                       "runs.csv has other columns than this sweep writes (another sweep or "
                       "binary?); use a new --out folder");
    // Rows are matched by what they ran, not by index, so a sweep grown with more seeds or
    // values (which shifts the indices) keeps every row it already has, re-indexed.
    const std::size_t hash_column = static_cast<std::size_t>(
        std::find(header.begin(), header.end(), "scenario_hash") - header.begin());
    std::map<std::string, std::size_t> index_of_run;
    for (const RunSpec& spec : plan.runs)
      index_of_run.emplace(run_identity(spec.configuration, std::to_string(spec.iterations),
                                        std::to_string(spec.seed),
                                        join(spec.overrides, std::string(1, kOverrideSeparator))),
                           spec.index);
    for (auto& row : existing.table.rows) {
      index_of(row, csv_path);  // a malformed index is damage, even if the row is re-indexed
      const auto it = index_of_run.find(run_identity(row[1], row[2], row[3], row[5]));
      if (it == index_of_run.end())
        throw InputError(csv_path, "index " + row[0],
                         fmt::format("this row (configuration {}, {} iterations, seed {}) is not "
                                     "a run of this sweep; use a new --out folder",
                                     row[1], row[2], row[3]));
      const std::size_t i = it->second;
      if (done[i]) throw InputError(csv_path, "index " + row[0], "run listed twice");
      // The same configuration of an edited (or another) scenario is another run.
      const std::string hash = make_run_scenario(plan.base, plan.runs[i]).hash_hex();
      if (row[hash_column] != hash)
        throw InputError(csv_path, "index " + row[0],
                         fmt::format("this row ran scenario {}, this sweep's run is scenario {} "
                                     "(the scenario changed?); use a new --out folder",
                                     row[hash_column], hash));
      done[i] = true;
      row[0] = std::to_string(i);
      table.rows.push_back(std::move(row));
    }
    keep_bytes = existing.valid_bytes;
    outcome.dropped_torn_line = existing.torn_tail;
  }

  std::vector<RunSpec> todo;
  for (const RunSpec& spec : plan.runs) {
    if (!shard.contains(spec.index)) continue;
    ++outcome.in_shard;
    if (done[spec.index])
      ++outcome.already_done;
    else
      todo.push_back(spec);
  }

  {
    RunsCsvAppender appender(csv_path, header, keep_bytes);
    std::size_t finished = outcome.already_done;
    if (progress) progress(finished, outcome.in_shard);
    run_all(plan.base, todo, jobs, [&](const RunRecord& r) {
      auto fields = runs_csv_fields(header, r.spec.index, r.spec.configuration, r.spec.overrides,
                                    r.spec.iterations, r.summary,
                                    parameter_values(plan.base, r.spec, plan.parameters));
      appender.append(fields);
      table.rows.push_back(std::move(fields));
      ++outcome.ran;
      if (progress) progress(++finished, outcome.in_shard);
    });
  }

  // Completion order depends on thread timing; the final file is sorted so it does not.
  std::sort(table.rows.begin(), table.rows.end(), [&](const auto& a, const auto& b) {
    return index_of(a, csv_path) < index_of(b, csv_path);
  });
  write_file_atomically(csv_path, csv_text(table));
  write_summaries(out_dir, table);
  return outcome;
}

CsvTable collate(const std::vector<std::string>& dirs, const std::string& out_dir) {
  CsvTable merged;
  std::map<std::size_t, std::pair<std::vector<std::string>, std::string>> by_index;
  std::vector<InputProblem> problems;
  for (const std::string& dir : dirs) {
    const std::string path = (std::filesystem::path(dir) / "runs.csv").string();
    const RunsCsvFile file = read_runs_csv(path, false);
    if (merged.header.empty())
      merged.header = file.table.header;
    else if (file.table.header != merged.header)
      throw InputError(path, "line 1",
                       "columns differ from those of " + dirs.front() + "/runs.csv");
    for (const auto& row : file.table.rows) {
      const std::size_t i = index_of(row, path);
      auto [it, fresh] = by_index.emplace(i, std::make_pair(row, path));
      if (fresh) continue;
      problems.push_back({path, "index " + row[0],
                          it->second.first == row
                              ? "duplicate of the row in " + it->second.second
                              : "conflicts with the row in " + it->second.second});
    }
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  for (auto& [i, row] : by_index) merged.rows.push_back(std::move(row.first));
  require_output_folder(out_dir);
  std::filesystem::create_directories(out_dir);
  const FolderLock lock(out_dir);
  write_file_atomically((std::filesystem::path(out_dir) / "runs.csv").string(), csv_text(merged));
  write_summaries(out_dir, merged);
  return merged;
}

}  // namespace endure
