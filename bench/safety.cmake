# Safety module benchmarks: barrier filter and QP solver.
list(APPEND ENDURE_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/safety/barrier_bench.cpp)
