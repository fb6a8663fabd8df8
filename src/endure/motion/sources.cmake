# Sources of the motion module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  motion/robotarium_profile.cpp
  motion/robotarium.cpp
  motion/obstacle_inflation.cpp
  motion/path_planner.cpp
  motion/path_planner_sparse.cpp
  motion/path_planner_reference.cpp
  motion/shape_tests.cpp
  motion/model.cpp
)
