endure_add_test(safety
  qp_solver_test.cpp
  barrier_test.cpp
  barrier_scale_test.cpp
  energy_sufficiency_test.cpp
)
