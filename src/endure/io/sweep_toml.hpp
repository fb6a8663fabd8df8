// Sweep files (`endure sweep SWEEP.toml`): a base scenario, seeds, iterations, and either a
// [grid] of key = [values] (cartesian product), a [[runs]] list, or both (each listed run crossed
// with the grid). Keys are scenario keys (as for `--set`) or `policy` (short for policy.name).
// experiments/*.toml are examples; docs/experiments.md documents the format.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace endure {

/// Sweep files above this size are refused before parsing.
inline constexpr std::size_t kMaxSweepFileBytes = 1024u * 1024u;
/// A sweep may not expand to more runs than this (a typo guard: a million runs of the paper
/// scenario are about a CPU-year).
inline constexpr std::size_t kMaxSweepRuns = 1'000'000;
/// Planning applies every point's overrides and validates it, and each run keeps a copy of its
/// point's overrides: points x keys per point, and runs x keys per point, are bounded too, so
/// that a valid-looking file cannot take minutes or gigabytes before the first run.
inline constexpr std::size_t kMaxSweepPointOverrides = 1'000'000;
inline constexpr std::size_t kMaxSweepRunOverrides = 10'000'000;

/// One grid axis: a scenario key and its values, each as TOML text ready for apply_override.
struct SweepAxis {
  std::string key;                  ///< e.g. "comms.comm_range_m"; `policy` becomes policy.name
  std::vector<std::string> values;  ///< e.g. {"0.5", "1.0"}
};

/// One explicit entry of [[runs]]: a label and its "key=value" overrides.
struct SweepRunDef {
  std::string name;                    ///< the `name` key; empty: derived from the overrides
  std::vector<std::string> overrides;  ///< "key=value", in key order
};

/// A parsed sweep file (syntax and types checked; scenario keys are checked by check_sweep()).
struct SweepDef {
  std::string source;                    ///< the file name, for problems
  std::string scenario_file;             ///< resolved against the sweep's folder; empty: paper
  std::vector<std::string> set;          ///< overrides applied to every run first
  std::vector<std::uint64_t> seeds;      ///< `seeds = N` means 1..N
  std::vector<std::int64_t> iterations;  ///< one or more run lengths
  std::vector<SweepAxis> grid;           ///< axes in key order; the last varies fastest
  std::vector<SweepRunDef> runs;         ///< empty: the grid alone
};

/// Reads and parses a sweep file. Throws InputError listing every problem (file, key, message).
SweepDef load_sweep_file(const std::string& path);

/// As load_sweep_file() on `text`; `source_name` names the input and `base_dir` resolves a
/// relative `scenario` path.
SweepDef parse_sweep_toml(std::string_view text, const std::string& source_name,
                          const std::string& base_dir);

}  // namespace endure
