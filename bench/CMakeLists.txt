# Google Benchmark micro- and macro-benchmarks, on the same scenes as the tests.
# Each benchmark source is listed here explicitly.
set(ENDURE_BENCH_SOURCES "")
foreach(module core safety motion sim policy comms)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake OPTIONAL)
endforeach()
if(ENDURE_BENCH_SOURCES)
  add_executable(endure_bench ${ENDURE_BENCH_SOURCES})
  target_link_libraries(endure_bench PRIVATE endure benchmark::benchmark benchmark::benchmark_main)
endif()
