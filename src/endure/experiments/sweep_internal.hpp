// Shared by the sweep's sources (sweep.cpp, sweep_summary.cpp); not part of the library's
// interface.
#pragma once

#include <cstdlib>
#include <string>

namespace endure::sweep_detail {

/// The number in `s` (all of it), with ok = false if `s` is not one.
inline double parse_number(const std::string& s, bool& ok) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  ok = !s.empty() && end == s.c_str() + s.size();
  return v;
}

}  // namespace endure::sweep_detail
