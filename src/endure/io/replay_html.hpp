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

/// The complete replay page of `recording`. Throws InputError if it has no frames.
std::string replay_html(const Recording& recording);

/// Writes replay_html(recording) to `path` atomically.
void write_replay_html(const std::string& path, const Recording& recording);

}  // namespace endure
