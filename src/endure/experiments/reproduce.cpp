#include "endure/experiments/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "endure/experiments/sweep.hpp"
#include "endure/io/run_output.hpp"
#include "endure/metrics/metric_info.hpp"

namespace endure {

const std::vector<PaperConfiguration>& paper_configurations() {
  // Every switch the tables vary is spelled out, so a row of runs.csv names it explicitly.
  static const std::vector<PaperConfiguration> kConfigs = {
      {"baseline", 1, {"policy.name=\"greedy\""}},
      {"no-deadlock-avoidance",
       1,
       {"policy.name=\"energy-aware\"", "policy.deadlock_avoidance=false", "safety.barrier=false"}},
      {"deadlock-avoidance",
       1,
       {"policy.name=\"energy-aware\"", "policy.deadlock_avoidance=true", "safety.barrier=true"}},
      {"no-connectivity",
       2,
       {"policy.name=\"energy-aware\"", "policy.connectivity_maintenance=false"}},
      {"connectivity", 2, {"policy.name=\"energy-aware\"", "policy.connectivity_maintenance=true"}},
  };
  return kConfigs;
}

const std::vector<PaperIndex>& paper_indices() {
  // paper-spec.md, "The paper's own numbers": Table 1 baseline / w/o / with deadlock avoidance,
  // Table 2 without / with connectivity maintenance.
  static const std::vector<PaperIndex> kIndices = {
      {"alive robots",
       "alive_robots_end",
       {{"baseline", 3.6},
        {"no-deadlock-avoidance", 4},
        {"deadlock-avoidance", 4.8},
        {"no-connectivity", 4},
        {"connectivity", 4.8}}},
      {"distance travelled (m)",
       "distance_m",
       {{"baseline", 160.2},
        {"no-deadlock-avoidance", 153.27},
        {"deadlock-avoidance", 170.39},
        {"no-connectivity", 213},
        {"connectivity", 166}}},
      {"go-to-recharging time (robot-s)",
       "go_to_charger_s",
       {{"baseline", 3057.6},
        {"no-deadlock-avoidance", 3523.4},
        {"deadlock-avoidance", 4539.3},
        {"no-connectivity", 3214.2},
        {"connectivity", 4512.4}},
       true},
      {"recharging time (robot-s)",
       "charging_s",
       {{"baseline", 4060.7},
        {"no-deadlock-avoidance", 6213.7},
        {"deadlock-avoidance", 5226.16},
        {"no-connectivity", 4162.2},
        {"connectivity", 5213.5}},
       true},
      {"wait-for-recharging time (robot-s)",
       "wait_for_charger_s",
       {{"baseline", 67.98},
        {"no-deadlock-avoidance", 66.2},
        {"deadlock-avoidance", 52.12},
        {"no-connectivity", 57.28},
        {"connectivity", 64.7}},
       true},
      {"treasures delivered",
       "treasures_delivered",
       {{"baseline", 51.6},
        {"no-deadlock-avoidance", 61.9},
        {"deadlock-avoidance", 65.9},
        {"no-connectivity", 61.4},
        {"connectivity", 63.5}}},
      {"treasure value delivered",
       "treasure_value_delivered",
       {{"baseline", 251.6},
        {"no-deadlock-avoidance", 292.1},
        {"deadlock-avoidance", 357.9},
        {"no-connectivity", 251.6},
        {"connectivity", 292.1}}},
  };
  return kIndices;
}

const std::vector<PaperClaim>& paper_claims() {
  using D = Direction;
  static const std::vector<PaperClaim> kClaims = {
      {"energy-aware collects more treasures than greedy", "deadlock-avoidance", "baseline",
       "treasures_delivered", D::kGreater},
      {"energy-aware delivers more treasure value than greedy", "deadlock-avoidance", "baseline",
       "treasure_value_delivered", D::kGreater},
      {"energy-aware keeps more robots alive than greedy", "deadlock-avoidance", "baseline",
       "alive_robots_end", D::kGreater},
      {"energy-aware waits less for a charger than greedy", "deadlock-avoidance", "baseline",
       "wait_for_charger_s", D::kLess},
      {"energy-aware without deadlock avoidance still collects more treasures than greedy",
       "no-deadlock-avoidance", "baseline", "treasures_delivered", D::kGreater},
      {"deadlock avoidance collects more treasures than without", "deadlock-avoidance",
       "no-deadlock-avoidance", "treasures_delivered", D::kGreater},
      {"deadlock avoidance delivers more value than without", "deadlock-avoidance",
       "no-deadlock-avoidance", "treasure_value_delivered", D::kGreater},
      {"deadlock avoidance keeps more robots alive than without", "deadlock-avoidance",
       "no-deadlock-avoidance", "alive_robots_end", D::kGreater},
      {"connectivity maintenance keeps more robots alive than without", "connectivity",
       "no-connectivity", "alive_robots_end", D::kGreater},
      {"connectivity maintenance collects more treasures than without", "connectivity",
       "no-connectivity", "treasures_delivered", D::kGreater},
      {"connectivity maintenance delivers more value than without", "connectivity",
       "no-connectivity", "treasure_value_delivered", D::kGreater},
      {"connectivity maintenance travels less distance than without", "connectivity",
       "no-connectivity", "distance_m", D::kLess},
  };
  return kClaims;
}

std::vector<RunSpec> reproduce_runs(const ReproduceOptions& options) {
  std::vector<RunSpec> runs;
  for (const PaperConfiguration& c : paper_configurations())
    for (std::int64_t n : options.iterations)
      for (std::size_t s = 1; s <= options.seeds; ++s)
        runs.push_back({runs.size(), c.name, c.overrides, s, n});
  return runs;
}

double paper_value(const PaperIndex& index, const std::string& config, double dt_s) {
  for (const auto& [name, value] : index.paper)
    if (name == config) return index.paper_in_iterations ? value * dt_s : value;
  return std::nan("");
}

namespace {

/// Values of one metric per (configuration, iterations), in seed order, nulls (NaN) included so
/// that position k is seed k + 1 in every configuration; estimate() skips the nulls.
using Samples =
    std::map<std::pair<std::string, std::int64_t>, std::map<std::string, std::vector<double>>>;

Samples collect_samples(const std::vector<RunRecord>& records) {
  Samples samples;
  for (const RunRecord& r : records)
    for (const auto& [name, value] : r.summary.metrics)
      samples[{r.spec.configuration, r.spec.iterations}][name].push_back(value);
  return samples;
}

const PaperIndex* index_for(const std::string& metric) {
  for (const PaperIndex& i : paper_indices())
    if (i.metric == metric) return &i;
  return nullptr;
}

/// The estimate of one metric over the seeds, its interval clipped to the metric's range.
Estimate metric_estimate(const std::vector<double>& xs, const std::string& metric, double robots) {
  return clipped_to(estimate(xs), metric_range(metric, robots));
}

/// A table cell: the estimate at the metric's precision, with its n when some runs had no value.
std::string cell(const Estimate& e, const std::string& metric, std::size_t seeds) {
  std::string text = format_estimate(e, metric_decimals(metric));
  if (e.n != seeds && e.n > 1) text += fmt::format(" (n = {})", e.n);
  return text;
}

std::string fmt_t(double t) {
  if (std::isinf(t)) return t > 0 ? "+inf" : "-inf";
  return fmt::format("{:.2f}", t);
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string table_markdown(int table, std::int64_t iterations, std::size_t seeds,
                           const ScenarioDef& base, const Samples& samples) {
  const double robots = static_cast<double>(base.robots.count);
  std::vector<const PaperConfiguration*> configs;
  for (const PaperConfiguration& c : paper_configurations())
    if (c.table == table) configs.push_back(&c);
  std::string out =
      fmt::format("### Table {}, {} iterations (n = {} seeds per configuration)\n\n| index |",
                  table, iterations, seeds);
  for (const auto* c : configs) out += fmt::format(" {} (ours) | {} (paper) |", c->name, c->name);
  out += "\n|---|";
  for (std::size_t k = 0; k < configs.size(); ++k) out += "---:|---:|";
  out += "\n";
  for (const PaperIndex& index : paper_indices()) {
    out += "| " + index.label + " |";
    for (const auto* c : configs) {
      const auto it = samples.find({c->name, iterations});
      const Estimate e = it == samples.end()
                             ? Estimate{}
                             : metric_estimate(it->second.at(index.metric), index.metric, robots);
      out += fmt::format(
          " {} | {} |", cell(e, index.metric, seeds),
          format_fixed(paper_value(index, c->name, base.dt_s), metric_decimals(index.metric)));
    }
    out += "\n";
  }
  return out + "\n";
}

}  // namespace

std::vector<std::string> reproduce_parameters() {
  std::vector<std::string> parameters;
  for (const PaperConfiguration& c : paper_configurations())
    for (const std::string& o : c.overrides)
      if (std::find(parameters.begin(), parameters.end(), override_key(o)) == parameters.end())
        parameters.push_back(override_key(o));
  return parameters;
}

std::vector<std::string> reproduce_runs_header(const ScenarioDef& base) {
  // Every metric of every policy; a zero-iteration run per configuration finds them.
  std::vector<RunSpec> probes;
  for (const PaperConfiguration& c : paper_configurations())
    probes.push_back({0, c.name, c.overrides, 1, 0});
  return sweep_header(base, probes, reproduce_parameters());
}

ReproduceReport build_reproduce_report(const ScenarioDef& base,
                                       const std::vector<RunRecord>& records,
                                       const ReproduceOptions& options,
                                       const std::string& command) {
  ReproduceReport report;
  const Samples samples = collect_samples(records);

  const std::vector<std::string> parameters = reproduce_parameters();
  report.runs.header = reproduce_runs_header(base);
  for (const RunRecord& r : records)
    report.runs.rows.push_back(
        runs_csv_fields(report.runs.header, r.spec.index, r.spec.configuration, r.spec.overrides,
                        r.spec.iterations, r.summary, parameter_values(base, r.spec, parameters)));

  for (std::int64_t n : options.iterations)
    for (const PaperClaim& claim : paper_claims()) {
      ClaimResult result{&claim, n, {}, Verdict::kInconclusive};
      const auto a = samples.find({claim.a, n});
      const auto b = samples.find({claim.b, n});
      if (a != samples.end() && b != samples.end()) {
        result.comparison = paired_compare(a->second.at(claim.metric), b->second.at(claim.metric));
        // A difference of two values in [lo, hi] lies in [lo - hi, hi - lo].
        const MetricRange r = metric_range(claim.metric, static_cast<double>(base.robots.count));
        result.comparison.ci_low = std::max(result.comparison.ci_low, r.lo - r.hi);
        result.comparison.ci_high = std::min(result.comparison.ci_high, r.hi - r.lo);
        result.verdict = judge(result.comparison, claim.expected);
      }
      report.claims.push_back(result);
    }

  const std::string version = records.empty() ? "" : records.front().summary.version;
  std::string md = "# Reproduction of the paper's Tables 1 and 2\n\nGenerated by:\n\n```\n" +
                   command + "\n```\n\n";
  md += fmt::format(
      "Binary {}, base scenario `{}`, seeds 1..{} (the same seeds for every configuration, so "
      "comparisons are paired). Each cell: mean ± sample sd [Student-t 95% CI of the mean] over "
      "n = {} seeds; `paper` is the paper's reported mean (it gives no sd). Times are "
      "robot-seconds summed over the robots; the paper's times count robot-iterations and are "
      "shown converted at dt = {} s per iteration.\n\n",
      version, base.name, options.seeds, options.seeds, base.dt_s);
  md +=
      "An interval that would leave the metric's possible range (below 0, above the team size "
      "for robot counts) is clipped to it and marked *.\n\n";
  if (options.seeds < kFewValues)
    md += fmt::format(
        "**Warning: only {} seed{}; with fewer than {} the intervals are wide and rough. Run "
        "more seeds (--seeds).**\n\n",
        options.seeds, options.seeds == 1 ? "" : "s", kFewValues);
  for (std::int64_t n : options.iterations) {
    md += fmt::format("## {} iterations ({:.0f} s)\n\n", n, static_cast<double>(n) * base.dt_s);
    md += table_markdown(1, n, options.seeds, base, samples);
    md += table_markdown(2, n, options.seeds, base, samples);
    md += fmt::format(
        "### Comparisons the paper draws, {} iterations (paired over n = {} seeds)\n\n"
        "| claim | metric | paper (a vs b) | ours: mean a - b [95% CI] | paired t | verdict |\n"
        "|---|---|---:|---:|---:|---|\n",
        n, options.seeds);
    for (const ClaimResult& r : report.claims) {
      if (r.iterations != n) continue;
      const PaperIndex* index = index_for(r.claim->metric);
      const std::string paper =
          index ? fmt::format("{} vs {}",
                              format_fixed(paper_value(*index, r.claim->a, base.dt_s),
                                           metric_decimals(r.claim->metric)),
                              format_fixed(paper_value(*index, r.claim->b, base.dt_s),
                                           metric_decimals(r.claim->metric)))
                : "";
      const PairedComparison& c = r.comparison;
      const int decimals = metric_decimals(r.claim->metric);
      md += fmt::format("| {} | {} | {} | {} [{}, {}] | {} | **{}** |\n", r.claim->text,
                        r.claim->metric, paper, format_fixed(c.mean_diff, decimals),
                        format_fixed(c.ci_low, decimals), format_fixed(c.ci_high, decimals),
                        fmt_t(c.t_stat), to_string(r.verdict));
    }
    md += "\n";
  }
  md +=
      "A claim *reproduces* when the 95% CI of the paired difference lies wholly on the "
      "paper's side of zero, *does not* when it lies wholly on the other side, and is "
      "*inconclusive* when it contains zero.\n";
  report.tables_markdown = std::move(md);

  nlohmann::json j;
  j["command"] = command;
  j["version"] = version;
  j["seeds"] = options.seeds;
  j["iterations"] = options.iterations;
  j["configurations"] = nlohmann::json::array();
  for (const PaperConfiguration& c : paper_configurations())
    j["configurations"].push_back(
        {{"name", c.name}, {"table", c.table}, {"overrides", c.overrides}});
  j["estimates"] = nlohmann::json::array();
  for (const auto& [key, metrics] : samples)
    for (const auto& [metric, xs] : metrics) {
      const Estimate e = metric_estimate(xs, metric, static_cast<double>(base.robots.count));
      const PaperIndex* index = index_for(metric);
      j["estimates"].push_back(
          {{"configuration", key.first},
           {"iterations", key.second},
           {"metric", metric},
           {"n", e.n},
           {"mean", e.mean},
           {"sd", e.sd},
           {"ci_low", e.ci_low},
           {"ci_high", e.ci_high},
           {"ci_clipped", e.clipped},
           {"paper", index ? number_or_null(paper_value(*index, key.first, base.dt_s))
                           : nlohmann::json(nullptr)}});
    }
  j["comparisons"] = nlohmann::json::array();
  for (const ClaimResult& r : report.claims) {
    const PairedComparison& c = r.comparison;
    j["comparisons"].push_back(
        {{"claim", r.claim->text},
         {"a", r.claim->a},
         {"b", r.claim->b},
         {"metric", r.claim->metric},
         {"iterations", r.iterations},
         {"expected", r.claim->expected == Direction::kGreater ? "a > b" : "a < b"},
         {"n", c.n},
         {"mean_diff", c.mean_diff},
         {"sd_diff", c.sd_diff},
         {"ci_low", c.ci_low},
         {"ci_high", c.ci_high},
         {"t_stat", number_or_null(c.t_stat)},
         {"verdict", std::string(to_string(r.verdict))}});
  }
  report.summary_json = j.dump(2) + "\n";
  return report;
}

}  // namespace endure
