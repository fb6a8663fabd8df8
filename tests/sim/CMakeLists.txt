endure_add_test(sim
  trace_test.cpp
)
