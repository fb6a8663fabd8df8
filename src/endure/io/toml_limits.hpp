// Checks a TOML text against size and nesting limits before toml++ parses it. toml++ builds
// nested tables and arrays recursively (and frees them recursively), so a key like a.a.a...
// 100,000 levels deep, or 100,000 nested brackets, overflows the stack: these inputs must be
// refused before the parser sees them (docs/reliability.md, input limits).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace endure {

/// Deepest nesting of TOML text accepted: brackets/braces plus the segments of a dotted key.
inline constexpr int kMaxTomlNesting = 16;

/// Why `text` may not be parsed (over `max_bytes`, or nested deeper than kMaxTomlNesting, with
/// the line), or nullopt if it may.
std::optional<std::string> toml_limit_problem(std::string_view text, std::size_t max_bytes);

}  // namespace endure
