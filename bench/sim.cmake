# Whole-iteration benchmarks on the paper scenario.
list(APPEND ENDURE_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sim/step_bench.cpp)
