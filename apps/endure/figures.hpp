// Figures are drawn by the Python package (`python3 -m endure.plot`, python/endure/plot.py) with
// matplotlib; these run it from the CLI with the interpreter endure was built for.
#pragma once

#include <string>
#include <vector>

namespace endure::cli {

/// Runs `python3 -m endure.plot ARGS...` with the build tree's package first on PYTHONPATH (an
/// installed package is found without it) and returns its exit code: 0 drawn, 2 bad input, 1 or
/// more otherwise (it also prints why). With `quiet`, its stdout goes to stderr.
int run_plotter(const std::vector<std::string>& args, bool quiet = false);

/// Draws the figures of results folder `dir` into `dir`/plots after a sweep, collate or
/// reproduce. A failure is a warning naming what is missing: the results are written already.
void draw_result_figures(const std::string& dir, const std::string& command);

}  // namespace endure::cli
