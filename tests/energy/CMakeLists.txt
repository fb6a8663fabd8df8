endure_add_test(energy
  budget_test.cpp
  energy_test.cpp
)
