// `endure render FILE`: one frame of a recording as PNG/SVG (--at ITERATION -o frame.png), the
// whole run as a video through ffmpeg (--video out.mp4), or its battery plot (--battery-plot).
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `render` subcommand; sets exit_code when it runs.
void add_render_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
