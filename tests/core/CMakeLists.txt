endure_add_test(core
  rng_test.cpp
  geometry_test.cpp
  near_pairs_test.cpp
  spatial_grid_test.cpp
)
