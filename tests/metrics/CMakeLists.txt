endure_add_test(metrics
  metrics_test.cpp
)
