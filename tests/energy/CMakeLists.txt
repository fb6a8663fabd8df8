endure_add_test(energy
  energy_test.cpp
)
