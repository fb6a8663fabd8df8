#include "endure/io/toml_limits.hpp"

#include <algorithm>

namespace endure {
namespace {

/// Deepest nesting outside strings and comments, and the line where it peaks. Each '.' outside a
/// string adds one level until the next '=', ',', bracket or line end: dotted keys nest tables
/// just as brackets do. A float's decimal point counts too, which only ever adds one level.
struct Nesting {
  int depth = 0;
  std::size_t line = 1;
};

Nesting max_nesting(std::string_view text) {
  Nesting worst;
  int brackets = 0;
  int dots = 0;
  std::size_t line = 1;
  auto note = [&] {
    if (brackets + dots > worst.depth) worst = {brackets + dots, line};
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      dots = 0;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      // Skip the string; multi-line forms use tripled quotes, basic strings have escapes.
      const std::string_view triple = c == '"' ? std::string_view("\"\"\"") : "'''";
      const std::string_view close = text.substr(i, 3) == triple ? triple : triple.substr(0, 1);
      i += close.size();
      while (i < text.size() && text.substr(i, close.size()) != close) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') ++i;
        ++i;
      }
      i = std::min(text.size(), i + close.size()) - 1;
    } else if (c == '[' || c == '{') {
      ++brackets;
      dots = 0;
      note();
    } else if (c == ']' || c == '}') {
      brackets = std::max(0, brackets - 1);  // stray closers: toml++ reports them
      dots = 0;
    } else if (c == '=' || c == ',') {
      dots = 0;
    } else if (c == '.') {
      ++dots;
      note();
    }
  }
  return worst;
}

}  // namespace

std::optional<std::string> toml_limit_problem(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes)
    return "input is " + std::to_string(text.size()) + " bytes; the limit is " +
           std::to_string(max_bytes);
  const Nesting n = max_nesting(text);
  if (n.depth > kMaxTomlNesting)
    return "keys/arrays/tables nested " + std::to_string(n.depth) + " deep (line " +
           std::to_string(n.line) + "); the limit is " + std::to_string(kMaxTomlNesting);
  return std::nullopt;
}

}  // namespace endure
