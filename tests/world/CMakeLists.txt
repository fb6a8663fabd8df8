endure_add_test(world
  world_test.cpp
  invariants_test.cpp
  faults_test.cpp
)
