// Shared by the path planner's sources (path_planner.cpp, path_planner_sparse.cpp,
// path_planner_reference.cpp); not part of the library's interface.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "endure/motion/path_planner.hpp"

namespace endure {

namespace planner_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline bool boxes_overlap(Vec2 lo1, Vec2 hi1, Vec2 lo2, Vec2 hi2) {
  return lo1.x <= hi2.x && lo2.x <= hi1.x && lo1.y <= hi2.y && lo2.y <= hi1.y;
}

}  // namespace planner_detail

// Other goals' trees kept by the sparse method (robots' own positions, escape points).
inline constexpr std::size_t kCachedGoalTrees = 16;

struct PathPlanner::GoalCache {
  std::mutex mutex;
  std::vector<std::shared_ptr<const GoalTree>> trees;  // oldest first
};

}  // namespace endure
