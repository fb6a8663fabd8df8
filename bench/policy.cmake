# Policy benchmarks: one allocation round per policy and team size.
list(APPEND ENDURE_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/policy/auction_bench.cpp)
