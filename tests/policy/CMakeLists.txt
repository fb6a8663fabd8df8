endure_add_test(policy
  greedy_baseline_test.cpp
  hungarian_test.cpp
  conformance_test.cpp
  cbaa_test.cpp
  centralized_test.cpp
)
