// Crash-safe file output: readers see either the old file or the complete new one, never a
// half-written file (results, summaries and canonical scenarios are written this way).
#pragma once

#include <string>
#include <string_view>

namespace endure {

/// Writes `contents` to a temporary file in the same directory as `path`, fsyncs it, renames it
/// over `path` and fsyncs the directory. Throws std::runtime_error naming `path` on failure, and
/// then leaves no temporary file behind and any previous `path` untouched.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace endure
