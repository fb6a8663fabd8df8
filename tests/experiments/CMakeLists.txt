endure_add_test(experiments
  bench_test.cpp
  stats_test.cpp
  runner_test.cpp
  sweep_test.cpp
  sweep_cli_test.cpp
  battery_trace_test.cpp
)

# Sharding without Slurm: shards as background processes (GNU parallel style), then collate.
add_test(NAME experiments.shards_in_parallel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shards_parallel_test.sh $<TARGET_FILE:endure_cli>
          ${CMAKE_SOURCE_DIR})
set_tests_properties(experiments.shards_in_parallel PROPERTIES LABELS experiments TIMEOUT 120)

# The same through a one-node Slurm on localhost (scripts/slurm-localhost); skipped with the
# reason printed when the Slurm binaries are not installed.
add_test(NAME experiments.slurm_job_array
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:endure_cli>
          ${CMAKE_SOURCE_DIR})
set_tests_properties(experiments.slurm_job_array PROPERTIES LABELS "slurm" SKIP_RETURN_CODE 77
  TIMEOUT 180)
