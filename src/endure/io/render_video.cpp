// Videos (render.hpp): frames rendered one by one and piped to ffmpeg, moved into place once
// it has encoded them all.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "endure/core/errors.hpp"
#include "endure/io/render.hpp"

namespace endure {

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  const std::string dirs(path);
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / "ffmpeg";
    std::error_code ec;
    const auto status = std::filesystem::status(candidate, ec);
    if (!ec && std::filesystem::is_regular_file(status) &&
        (status.permissions() & std::filesystem::perms::others_exec) !=
            std::filesystem::perms::none)
      return true;
    start = end + 1;
  }
  return false;
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

void render_video(const Recording& recording, const std::string& path, const RenderOptions& options,
                  int fps, std::size_t stride) {
  if (!ffmpeg_available())
    throw std::runtime_error(
        "ffmpeg is not installed (not found on PATH): install it (Debian: apt-get install ffmpeg) "
        "to encode videos, or render single frames with --at ITERATION -o frame.png");
  if (recording.frames.empty()) throw InputError(path, "", "the recording has no frames");
  RenderOptions o = options;
  // yuv420p needs even dimensions.
  o.width_px -= o.width_px % 2;
  o.height_px -= o.height_px % 2;
  const std::filesystem::path target(path);
  const std::filesystem::path partial =
      target.parent_path() /
      ("." + target.stem().string() + ".partial" + target.extension().string());
  const std::string command = fmt::format(
      "ffmpeg -y -loglevel error -f rawvideo -pix_fmt bgra -s {}x{} -r {} -i - -pix_fmt yuv420p {}",
      o.width_px, o.height_px, std::max(1, fps), shell_quote(partial.string()));
  // A failing ffmpeg closes the pipe; report it instead of dying of SIGPIPE.
  const auto previous = std::signal(SIGPIPE, SIG_IGN);
  FILE* pipe = popen(command.c_str(), "w");
  if (pipe == nullptr) {
    std::signal(SIGPIPE, previous);
    throw std::runtime_error("cannot start ffmpeg");
  }
  bool write_ok = true;
  for (std::size_t k = 0; k < recording.frames.size() && write_ok;
       k += std::max<std::size_t>(1, stride)) {
    const Image image = render_frame_image(recording, k, o);
    write_ok = std::fwrite(image.argb.data(), 4, image.argb.size(), pipe) == image.argb.size();
  }
  const int status = pclose(pipe);
  std::signal(SIGPIPE, previous);
  std::error_code ec;
  if (!write_ok || status != 0) {
    std::filesystem::remove(partial, ec);
    throw std::runtime_error(path + ": ffmpeg failed to encode the video (exit status " +
                             std::to_string(status) + ")");
  }
  std::filesystem::rename(partial, target, ec);
  if (ec) throw std::runtime_error(path + ": cannot move the video into place: " + ec.message());
}

}  // namespace endure
