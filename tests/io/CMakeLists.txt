endure_add_test(io
  scenario_toml_test.cpp
  atomic_file_test.cpp
  recording_test.cpp
  render_test.cpp
  input_limits_test.cpp
  fuzz_regression_test.cpp
)
