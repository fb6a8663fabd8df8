# Benchmarks of the comms module.
list(APPEND ENDURE_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/comms/comm_graph_bench.cpp)
