// `endure reproduce`: the paper's Tables 1 and 2 over many seeds, with statistics and verdicts.
// Also the stderr progress bar that `reproduce` and `sweep` share.
#pragma once

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `reproduce` subcommand; sets exit_code when it runs.
void add_reproduce_command(CLI::App& app, int& exit_code);

/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  /// Redraws with `done` of `total` runs finished.
  void update(std::size_t done, std::size_t total);

 private:
  std::string label_;
  bool enabled_ = false;
  bool drawn_ = false;
};

}  // namespace endure::cli
