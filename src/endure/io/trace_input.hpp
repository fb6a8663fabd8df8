// Reading `endure trace` inputs (docs/robotarium-conformance.md): a JSON object
// {"profile", "iterations", "controller", "barrier", "initial_poses", "goals"}.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "endure/sim/trace.hpp"

namespace endure {

/// Largest accepted `iterations` (a guard against typos that would print gigabytes).
inline constexpr std::int64_t kMaxTraceIterations = 10'000'000;
/// Largest accepted number of robots (the Robotarium itself allows 50).
inline constexpr std::size_t kMaxTraceRobots = 10'000;
/// Largest accepted number of robots with the barrier on: its solve grows faster than the cube
/// of the team (3 iterations: 0.35 s of CPU at 100 robots, 8.5 s at 200; docs/reliability.md).
inline constexpr std::size_t kMaxTraceBarrierRobots = 100;
/// Inputs above this size are refused before parsing (10,000 robots take about 1 MB).
inline constexpr std::size_t kMaxTraceFileBytes = 16u * 1024u * 1024u;

/// Parses a trace input from JSON text. `file` names the source in error messages.
/// Throws InputError listing every problem with its key (e.g. `initial_poses[2]`).
TraceInput parse_trace_input(std::string_view json_text, const std::string& file);

/// Reads and parses the trace input file at `path`; a missing or unreadable file is an
/// InputError too.
TraceInput load_trace_input(const std::string& path);

}  // namespace endure
