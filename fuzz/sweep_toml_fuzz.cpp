// Fuzzes the sweep loader: TOML text -> SweepDef -> SweepPlan (every point applied to the paper
// scenario and validated), the way `endure sweep SWEEP.toml` reads it before running anything.
// A sweep naming a scenario file is only parsed (the fuzzer does not reach the file system).
// Bad input must end in InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "endure/core/errors.hpp"
#include "endure/experiments/sweep.hpp"
#include "endure/io/sweep_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const endure::SweepDef def = endure::parse_sweep_toml(text, "fuzz_sweep.toml", "/nonexistent");
    if (def.scenario_file.empty()) (void)endure::plan_sweep(def);
  } catch (const endure::InputError&) {
  }
  return 0;
}
