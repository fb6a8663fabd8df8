endure_add_test(world
  world_test.cpp
)
