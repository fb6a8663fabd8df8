// Summaries of a sweep's runs.csv (sweep.hpp): per configuration and run length, each metric's
// mean, standard deviation and confidence interval, as CSV and as Markdown.
#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "endure/experiments/stats.hpp"
#include "endure/experiments/sweep.hpp"
#include "endure/experiments/sweep_internal.hpp"
#include "endure/io/run_output.hpp"
#include "endure/metrics/metric_info.hpp"

namespace endure {
namespace {

using sweep_detail::parse_number;

/// Rows grouped by (configuration, iterations), groups in order of their first row.
std::vector<std::pair<std::string, std::vector<const std::vector<std::string>*>>> groups_of(
    const CsvTable& runs, std::size_t config_col, std::size_t iter_col) {
  std::vector<std::pair<std::string, std::vector<const std::vector<std::string>*>>> groups;
  std::map<std::string, std::size_t> where;
  for (const auto& row : runs.rows) {
    const std::string key = row[config_col] + "\x1f" + row[iter_col];
    auto [it, fresh] = where.emplace(key, groups.size());
    if (fresh) groups.push_back({key, {}});
    groups[it->second].second.push_back(&row);
  }
  return groups;
}

std::vector<double> column_values(const std::vector<const std::vector<std::string>*>& rows,
                                  std::size_t col) {
  std::vector<double> xs;
  for (const auto* row : rows) {
    bool ok = false;
    const double v = parse_number((*row)[col], ok);
    if (ok) xs.push_back(v);
  }
  return xs;
}

/// The team size of a group of rows (the `robots` metric; 0 if the table has none).
double robots_of(const CsvTable& runs, const std::vector<const std::vector<std::string>*>& rows) {
  const auto it = std::find(runs.header.begin(), runs.header.end(), "robots");
  if (it == runs.header.end()) return 0.0;
  const std::vector<double> xs =
      column_values(rows, static_cast<std::size_t>(it - runs.header.begin()));
  return xs.empty() ? 0.0 : *std::max_element(xs.begin(), xs.end());
}

Estimate metric_estimate(const CsvTable& runs,
                         const std::vector<const std::vector<std::string>*>& rows,
                         std::size_t col) {
  return clipped_to(estimate(column_values(rows, col)),
                    metric_range(runs.header[col], robots_of(runs, rows)));
}

}  // namespace

std::string summary_csv(const CsvTable& runs) {
  CsvTable out{{"configuration", "iterations", "n", "metric", "mean", "sd", "ci_low", "ci_high",
                "ci_clipped"},
               {}};
  if (runs.rows.empty()) return csv_text(out);
  const std::size_t config_col = runs.column("configuration");
  const std::size_t iter_col = runs.column("iterations");
  for (const auto& [key, rows] : groups_of(runs, config_col, iter_col)) {
    for (std::size_t c : metric_columns(runs)) {
      const Estimate e = metric_estimate(runs, rows, c);
      const auto cell = [&](double v, std::size_t at_least) {
        return e.n >= at_least ? format_number(v) : std::string();
      };
      out.rows.push_back({(*rows.front())[config_col], (*rows.front())[iter_col],
                          std::to_string(e.n), runs.header[c], cell(e.mean, 1), cell(e.sd, 2),
                          cell(e.ci_low, 2), cell(e.ci_high, 2),
                          e.n >= 2 ? (e.clipped ? "true" : "false") : ""});
    }
  }
  return csv_text(out);
}

std::string summary_markdown(const CsvTable& runs) {
  static const std::vector<std::string> kIndices = {
      "alive_robots_end",   "distance_m",          "go_to_charger_s",         "charging_s",
      "wait_for_charger_s", "treasures_delivered", "treasure_value_delivered"};
  std::string out =
      "# Sweep summary\n\nMean ± sample sd [Student-t 95% CI of the mean] over the n seeds of "
      "each configuration (times in robot-seconds, distances in metres). An interval that would "
      "leave the metric's possible range (below 0 robots, above the team size...) is clipped to "
      "it and marked *. A metric that does not apply to a run is left out, and its cell gives the "
      "n it used. Every metric, at full precision, is in summary.csv.\n\n";
  if (runs.rows.empty()) return out + "(no runs)\n";
  const std::size_t config_col = runs.column("configuration");
  const std::size_t iter_col = runs.column("iterations");
  const auto groups = groups_of(runs, config_col, iter_col);
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const auto& [key, rows] : groups) fewest = std::min(fewest, rows.size());
  if (fewest < kFewValues)
    out += fmt::format(
        "**Warning: only {} seed{} in some configuration; with fewer than {} the intervals are "
        "wide and rough. Run more seeds (--seeds).**\n\n",
        fewest, fewest == 1 ? "" : "s", kFewValues);
  std::vector<std::size_t> cols;
  out += "| configuration | iterations | n |";
  for (const std::string& m : kIndices) {
    const auto it = std::find(runs.header.begin(), runs.header.end(), m);
    if (it == runs.header.end()) continue;
    cols.push_back(static_cast<std::size_t>(it - runs.header.begin()));
    out += " " + m + " |";
  }
  out += "\n|---|---:|---:|";
  for (std::size_t k = 0; k < cols.size(); ++k) out += "---:|";
  out += "\n";
  for (const auto& [key, rows] : groups) {
    out += fmt::format("| {} | {} | {} |", (*rows.front())[config_col], (*rows.front())[iter_col],
                       rows.size());
    for (std::size_t c : cols) {
      const Estimate e = metric_estimate(runs, rows, c);
      out += " " + format_estimate(e, metric_decimals(runs.header[c]));
      if (e.n != rows.size() && e.n > 1) out += fmt::format(" (n = {})", e.n);
      out += " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace endure
