# libFuzzer targets for the input readers (docs/reliability.md, "Fuzzing"). Built only with
# -DENDURE_BUILD_FUZZ=ON and clang (the `fuzz` preset); scripts/fuzz builds and runs them.
# Each target is fuzz_<name> from <name>_fuzz.cpp; its seed corpus is fuzz/corpus/<name>/.
foreach(target scenario_toml sweep_toml trace_input recording)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE endure)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
