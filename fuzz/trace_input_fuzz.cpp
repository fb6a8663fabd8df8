// Fuzzes the `endure trace` input reader: JSON text -> TraceInput. A valid input with few robots
// and steps is also run (run_trace), as `endure trace` would; bigger ones only parse, so one
// input stays fast. Bad input must end in InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string_view>

#include "endure/core/errors.hpp"
#include "endure/io/trace_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  endure::TraceInput input;
  try {
    input = endure::parse_trace_input(text, "fuzz.json");
  } catch (const endure::InputError&) {
    return 0;
  }
  if (input.iterations <= 20 && input.initial_poses.size() <= 8) {
    std::ostringstream csv;
    endure::run_trace(input, csv);
  }
  return 0;
}
