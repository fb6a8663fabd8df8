// Pictures of runs with cairo: one frame of a recording as PNG or SVG, and a video through the
// ffmpeg command-line tool. The state colours match the HTML viewer (replay_html.cpp). Charts of
// results are drawn with matplotlib by the Python package (python/endure/plot.py).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/io/recording.hpp"

namespace endure {

/// How a frame is drawn. The arena keeps its aspect ratio inside the picture.
struct RenderOptions {
  int width_px = 960;
  int height_px = 640;
  double trail_s = 4.0;    ///< length of the trail behind each robot (simulated seconds)
  bool comm_edges = true;  ///< draw communication edges
  bool text = true;        ///< header line, site values and robot numbers
};

/// An ARGB32 picture in memory (premultiplied, 0xAARRGGBB per pixel, row-major from the top).
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint32_t> argb;
  std::uint32_t at(int x, int y) const {
    return argb[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                static_cast<std::size_t>(x)];
  }
};

/// Robot body radius drawn (m): the GRITSbot's footprint (robotarium-model.md).
inline constexpr double kRobotDrawRadiusM = 0.055;

/// 0xRRGGBB colour of a robot state, shared with the HTML viewer.
std::uint32_t state_color_rgb(RobotState state);

/// Where arena point `p_m` lands in a frame drawn with `options` (pixels, y down).
Vec2 arena_to_pixel(const RecordingMeta& meta, const RenderOptions& options, Vec2 p_m);

/// Draws frame `frame` of `recording` into memory.
Image render_frame_image(const Recording& recording, std::size_t frame,
                         const RenderOptions& options = {});

/// Draws frame `frame` to `path`, PNG or SVG by its extension (InputError for any other),
/// written atomically.
void render_frame_file(const Recording& recording, std::size_t frame, const std::string& path,
                       const RenderOptions& options = {});

/// True if an executable `ffmpeg` is on PATH.
bool ffmpeg_available();

/// Encodes every `stride`-th frame as H.264 video at `fps` frames per second with ffmpeg.
/// Throws std::runtime_error with an install hint if ffmpeg is missing or fails.
void render_video(const Recording& recording, const std::string& path, const RenderOptions& options,
                  int fps = 30, std::size_t stride = 1);

}  // namespace endure
