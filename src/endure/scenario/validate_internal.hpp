// Shared by the scenario validator's sources (validate.cpp, validate_robots.cpp); not part of
// the library's interface.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "endure/core/errors.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure::validate_detail {

inline constexpr std::int64_t kMaxRobots = 100000;
inline constexpr std::array<std::string_view, 2> kProfileNames = {"v1", "v2"};

/// Collects problems, all stamped with the same file name.
class Problems {
 public:
  explicit Problems(const std::string& file) : file_(file) {}
  void add(std::string key, std::string message) {
    list_.push_back({file_, std::move(key), std::move(message)});
  }
  std::vector<InputProblem> take() { return std::move(list_); }
  const std::string& file() const { return file_; }

 private:
  const std::string& file_;
  std::vector<InputProblem> list_;
};

/// Shortest text that reads back as `x` (1e+308, not 309 digits; 0.5, not 0.500000).
inline std::string fmt_num(double x) {
  return fmt::format("{}", x);
}

inline std::string indexed(std::string_view key, std::size_t i) {
  return std::string(key) + "[" + std::to_string(i) + "]";
}

void require_positive(Problems& p, const std::string& key, double x);
void require_non_negative(Problems& p, const std::string& key, double x);
void require_count_in_range(Problems& p, const std::string& key, std::int64_t n, std::int64_t lo,
                            std::int64_t hi);
/// True if the arena's bounds are finite, ordered and within the coordinate limit.
bool arena_is_usable(const ArenaDef& a);
/// Reports `key` if q is outside the arena or inside an obstacle.
void validate_point(const ScenarioDef& d, Problems& p, const std::string& key, Vec2 q);

/// The robots section: parameters, overrides, placement, spacing and density.
void validate_robots(const ScenarioDef& d, Problems& p);
/// The robot pairs within the communication range, against their limit.
void validate_comm_pairs(const ScenarioDef& d, Problems& p);

}  // namespace endure::validate_detail
