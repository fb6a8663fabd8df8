endure_add_test(sim
  golden_test.cpp
  trace_test.cpp
  soak_test.cpp
)
