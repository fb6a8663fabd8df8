#include "cmd_render.hpp"

#include <iostream>
#include <limits>
#include <memory>

#include "cli_common.hpp"
#include "endure/core/errors.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/render.hpp"

namespace endure::cli {

namespace {

struct RenderCliOptions {
  std::string recording;
  std::int64_t at = -1;
  std::string out;
  std::string video;
  int fps = 30;
  std::int64_t stride = 0;
  RenderOptions render;
};

// Videos longer than this many frames are thinned by default (about a minute at 30 fps).
constexpr std::size_t kDefaultVideoFrames = 1800;

int render(const RenderCliOptions& o) {
  if (o.out.empty() && o.video.empty())
    throw InputError("", "render", "nothing to do: give -o FRAME or --video FILE");
  refuse_outputs_over_inputs({{"recording", o.recording}},
                             {{"--out", o.out}, {"--video", o.video}});
  const Recording recording = read_recording(o.recording);
  if (recording.frames.empty())
    throw InputError(o.recording, "", "the recording has no frames to draw");
  if (!o.out.empty()) {
    const std::size_t frame =
        o.at < 0 ? recording.frames.size() - 1 : recording.frame_at_iteration(o.at);
    render_frame_file(recording, frame, o.out, o.render);
    std::cerr << "endure render: wrote " << o.out << " (iteration "
              << recording.frames[frame].iteration << ")\n";
  }
  if (!o.video.empty()) {
    if (!ffmpeg_available()) {
      std::cerr << "endure render: cannot write " << o.video
                << ": the ffmpeg command-line tool is not installed (Debian: apt-get install "
                   "ffmpeg); single frames work without it (-o frame.png)\n";
      return 1;
    }
    const std::size_t stride =
        o.stride > 0
            ? static_cast<std::size_t>(o.stride)
            : std::max<std::size_t>(
                  1, (recording.frames.size() + kDefaultVideoFrames - 1) / kDefaultVideoFrames);
    render_video(recording, o.video, o.render, o.fps, stride);
    std::cerr << "endure render: wrote " << o.video << "\n";
  }
  return 0;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RenderCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw a recording: one frame (PNG/SVG) or a video (ffmpeg); `endure plot` charts it");
  cmd->add_option("recording", options->recording, "Recording file (endure run --record)")
      ->required();
  cmd->add_option("--at", options->at,
                  "Iteration to draw (the last recorded at or before it; default: the last)")
      ->check(whole_number_in(0, std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("-o,--out", options->out, "Frame picture, .png or .svg");
  cmd->add_option("--video", options->video, "Video file (e.g. out.mp4), encoded with ffmpeg");
  cmd->add_option("--fps", options->fps, "Video frames per second")->check(whole_number_in(1, 240));
  cmd->add_option("--stride", options->stride,
                  "Video: use every N-th recorded frame (default: at most 1800 frames)")
      ->check(whole_number_in(1, std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--width", options->render.width_px, "Picture width (px)")
      ->check(whole_number_in(64, 8192));
  cmd->add_option("--height", options->render.height_px, "Picture height (px)")
      ->check(whole_number_in(64, 8192));
  cmd->add_option("--trail", options->render.trail_s, "Trail length behind each robot (s)")
      ->check(real_number_in(0.0, 1e9));
  cmd->callback([options, &exit_code] { exit_code = guarded([&] { return render(*options); }); });
}

}  // namespace endure::cli
