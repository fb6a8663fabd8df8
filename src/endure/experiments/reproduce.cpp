#include "endure/experiments/reproduce.hpp"

#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "endure/experiments/sweep.hpp"
#include "endure/io/run_output.hpp"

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
      {"go-to-recharging time (robot-iterations)",
       "go_to_charger_iterations",
       {{"baseline", 3057.6},
        {"no-deadlock-avoidance", 3523.4},
        {"deadlock-avoidance", 4539.3},
        {"no-connectivity", 3214.2},
        {"connectivity", 4512.4}}},
      {"recharging time (robot-iterations)",
       "charging_iterations",
       {{"baseline", 4060.7},
        {"no-deadlock-avoidance", 6213.7},
        {"deadlock-avoidance", 5226.16},
        {"no-connectivity", 4162.2},
        {"connectivity", 5213.5}}},
      {"wait-for-recharging time (robot-iterations)",
       "wait_for_charger_iterations",
       {{"baseline", 67.98},
        {"no-deadlock-avoidance", 66.2},
        {"deadlock-avoidance", 52.12},
        {"no-connectivity", 57.28},
        {"connectivity", 64.7}}},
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
       "wait_for_charger_iterations", D::kLess},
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

namespace {

/// Values of one metric per (configuration, iterations), in seed order.
using Samples =
    std::map<std::pair<std::string, std::int64_t>, std::map<std::string, std::vector<double>>>;

Samples collect_samples(const std::vector<RunRecord>& records) {
  Samples samples;
  for (const RunRecord& r : records)
    for (const auto& [name, value] : r.summary.metrics)
      samples[{r.spec.configuration, r.spec.iterations}][name].push_back(value);
  return samples;
}

double paper_value(const PaperIndex& index, const std::string& config) {
  for (const auto& [name, value] : index.paper)
    if (name == config) return value;
  return std::nan("");
}

const PaperIndex* index_for(const std::string& metric) {
  for (const PaperIndex& i : paper_indices())
    if (i.metric == metric) return &i;
  return nullptr;
}

std::string cell(const Estimate& e) {
  return fmt::format("{:.4g} ± {:.3g} [{:.4g}, {:.4g}]", e.mean, e.sd, e.ci_low, e.ci_high);
}

std::string fmt_t(double t) {
  if (std::isinf(t)) return t > 0 ? "+inf" : "-inf";
  return fmt::format("{:.2f}", t);
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string table_markdown(int table, std::int64_t iterations, std::size_t seeds,
                           const Samples& samples) {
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
      const Estimate e = it == samples.end() ? Estimate{} : estimate(it->second.at(index.metric));
      out += fmt::format(" {} | {} |", cell(e), format_number(paper_value(index, c->name)));
    }
    out += "\n";
  }
  return out + "\n";
}

}  // namespace

ReproduceReport build_reproduce_report(const ScenarioDef& base,
                                       const std::vector<RunRecord>& records,
                                       const ReproduceOptions& options,
                                       const std::string& command) {
  ReproduceReport report;
  const Samples samples = collect_samples(records);

  // runs.csv: every metric of every policy; a zero-iteration run per configuration finds them.
  std::vector<RunSpec> probes;
  for (const PaperConfiguration& c : paper_configurations())
    probes.push_back({0, c.name, c.overrides, 1, 0});
  report.runs.header = sweep_header(base, probes);
  for (const RunRecord& r : records)
    report.runs.rows.push_back(runs_csv_fields(report.runs.header, r.spec.index,
                                               r.spec.configuration, r.spec.overrides,
                                               r.spec.iterations, r.summary));

  for (std::int64_t n : options.iterations)
    for (const PaperClaim& claim : paper_claims()) {
      ClaimResult result{&claim, n, {}, Verdict::kInconclusive};
      const auto a = samples.find({claim.a, n});
      const auto b = samples.find({claim.b, n});
      if (a != samples.end() && b != samples.end()) {
        result.comparison = paired_compare(a->second.at(claim.metric), b->second.at(claim.metric));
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
      "robot-iterations summed over the 5 robots.\n\n",
      version, base.name, options.seeds, options.seeds);
  for (std::int64_t n : options.iterations) {
    md += fmt::format("## {} iterations ({:.0f} s)\n\n", n, static_cast<double>(n) * base.dt_s);
    md += table_markdown(1, n, options.seeds, samples);
    md += table_markdown(2, n, options.seeds, samples);
    md += fmt::format(
        "### Comparisons the paper draws, {} iterations (paired over n = {} seeds)\n\n"
        "| claim | metric | paper (a vs b) | ours: mean a - b [95% CI] | paired t | verdict |\n"
        "|---|---|---:|---:|---:|---|\n",
        n, options.seeds);
    for (const ClaimResult& r : report.claims) {
      if (r.iterations != n) continue;
      const PaperIndex* index = index_for(r.claim->metric);
      const std::string paper =
          index ? fmt::format("{} vs {}", format_number(paper_value(*index, r.claim->a)),
                              format_number(paper_value(*index, r.claim->b)))
                : "";
      const PairedComparison& c = r.comparison;
      md += fmt::format("| {} | {} | {} | {:.4g} [{:.4g}, {:.4g}] | {} | **{}** |\n", r.claim->text,
                        r.claim->metric, paper, c.mean_diff, c.ci_low, c.ci_high, fmt_t(c.t_stat),
                        to_string(r.verdict));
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
      const Estimate e = estimate(xs);
      const PaperIndex* index = index_for(metric);
      j["estimates"].push_back({{"configuration", key.first},
                                {"iterations", key.second},
                                {"metric", metric},
                                {"n", e.n},
                                {"mean", e.mean},
                                {"sd", e.sd},
                                {"ci_low", e.ci_low},
                                {"ci_high", e.ci_high},
                                {"paper", index ? number_or_null(paper_value(*index, key.first))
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
