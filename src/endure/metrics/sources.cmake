# Sources of the metrics module, listed explicitly (paths relative to src/endure).
list(APPEND ENDURE_SOURCES
  metrics/run.cpp
  metrics/run_metrics.cpp
  metrics/metric_info.cpp
)
