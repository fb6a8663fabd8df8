// `endure view`: a recording as one self-contained HTML page (no network, no external scripts)
// that replays the run with canvas 2D. The page is io/viewer/viewer.html, embedded at build time;
// the run's columns are inlined as base64 typed arrays so the browser decodes them once.
#pragma once

#include <string>
#include <string_view>

#include "endure/io/recording.hpp"

namespace endure {

/// The viewer page as written in io/viewer/viewer.html, with its data marker (generated source).
std::string_view viewer_html_template();

/// The marker in the template that replay_html() replaces with the run's data.
inline constexpr std::string_view kViewerDataMarker = "/*@ENDURE_DATA@*/";

/// The complete replay page of `recording`. Throws InputError naming `source` if it has no
/// frames or an iteration above 2^31.
std::string replay_html(const Recording& recording, const std::string& source = "");

/// Writes replay_html(recording) to `path` atomically.
void write_replay_html(const std::string& path, const Recording& recording);

/// The same page from a recording file, without holding the decoded recording: frames are
/// read one at a time into the page's columns, and the page is written to `html_path`
/// (atomically) piece by piece. Peak memory is about the recording's encoded size (the
/// columns), not the decoded frames'.
struct ReplayPageSize {
  std::size_t frames = 0;
  std::size_t robots = 0;
};
ReplayPageSize write_replay_html_file(const std::string& recording_path,
                                      const std::string& html_path);

}  // namespace endure
