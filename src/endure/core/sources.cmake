# Sources of the core module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  core/errors.cpp
  core/geometry.cpp
  core/near_pairs.cpp
  core/rng.cpp
  core/spatial_grid.cpp
)
