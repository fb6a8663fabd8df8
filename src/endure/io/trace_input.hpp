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
/// Largest accepted number of robots with the barrier on: its candidate pairs grow with the
/// square of a crowded team (3 iterations of 1000 robots: 0.5 s, 32 MB on a grid; 3000 robots
/// on the same grid: 3.9 s, 220 MB; docs/reliability.md).
inline constexpr std::size_t kMaxTraceBarrierRobots = 1000;
/// Inputs above this size are refused before parsing (10,000 robots take about 1 MB).
inline constexpr std::size_t kMaxTraceFileBytes = 16u * 1024u * 1024u;

/// Parses a trace input from JSON text. `file` names the source in error messages.
/// Throws InputError listing every problem with its key (e.g. `initial_poses[2]`).
TraceInput parse_trace_input(std::string_view json_text, const std::string& file);

/// Reads and parses the trace input file at `path`; a missing or unreadable file is an
/// InputError too.
TraceInput load_trace_input(const std::string& path);

}  // namespace endure
