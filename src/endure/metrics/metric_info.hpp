// What the tables need to know about each metric key: the values it can take (so that an
// interval never leaves them) and the precision it is shown at (docs/metrics.md).
#pragma once

#include <string_view>

namespace endure {

/// The closed range a metric's values lie in.
struct MetricRange {
  double lo = 0.0;
  double hi = 0.0;
};

/// The possible values of metric `key` for a team of `robots`: [0, robots] for robot counts,
/// [0, 1] for fractions (a "fraction" key), [0, +inf) for every other metric (all are counts,
/// times, distances, values).
MetricRange metric_range(std::string_view key, double robots);

/// Decimals a table shows metric `key` with, in fixed notation: 3 for fractions and the
/// closest-approach distance, 1 for everything else (counts averaged over seeds, seconds, metres).
int metric_decimals(std::string_view key);

}  // namespace endure
