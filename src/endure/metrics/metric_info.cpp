#include "endure/metrics/metric_info.hpp"

#include <array>
#include <limits>

namespace endure {
namespace {

bool is_robot_count(std::string_view key) {
  static constexpr std::array<std::string_view, 6> kKeys = {
      "robots", "alive_robots_end", "alive_robots_mean",
      "deaths", "robots_failed",    "energy_deaths"};
  for (std::string_view k : kKeys)
    if (k == key) return true;
  return false;
}

bool is_fraction(std::string_view key) {
  return key.ends_with("_fraction");
}

}  // namespace

MetricRange metric_range(std::string_view key, double robots) {
  if (is_robot_count(key)) return {0.0, robots};
  if (is_fraction(key)) return {0.0, 1.0};
  return {0.0, std::numeric_limits<double>::infinity()};
}

int metric_decimals(std::string_view key) {
  return is_fraction(key) || key == "min_robot_distance_m" ? 3 : 1;
}

}  // namespace endure
