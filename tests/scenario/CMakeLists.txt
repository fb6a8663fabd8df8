endure_add_test(scenario
  validate_test.cpp
  scenario_test.cpp
)
