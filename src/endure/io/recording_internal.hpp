// Shared by the recording writer (recording.cpp) and reader (recording_reader.cpp); not part
// of the library's interface.
#pragma once

#include <cstddef>
#include <string_view>

#include "endure/io/recording.hpp"

namespace endure::recording_detail {

// The trailing newline of the magic catches text-mode mangling (as PNG's does).
inline constexpr std::string_view kMagicBytes = kRecordingMagic;
// Robot, site and station indices are stored as int16.
inline constexpr std::size_t kMaxIndexCount = 32767;

}  // namespace endure::recording_detail
