# Sources of the experiments module, listed explicitly. The sweep file reader and runs.csv
# reader/writer live in io/ (the only code that parses or writes files) but are listed here,
# with the module that owns them.
list(APPEND ENDURE_SOURCES
  experiments/bench.cpp
  experiments/stats.cpp
  experiments/runner.cpp
  experiments/sweep.cpp
  experiments/sweep_summary.cpp
  experiments/reproduce.cpp
  experiments/battery_trace.cpp
  io/sweep_toml.cpp
  io/results_csv.cpp
  io/folder_lock.cpp
)
