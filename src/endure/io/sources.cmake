# Sources of the io module, listed explicitly.
list(APPEND ENDURE_SOURCES
  io/run_output.cpp
  io/trace_input.cpp
  io/atomic_file.cpp
  io/scenario_toml.cpp
)
