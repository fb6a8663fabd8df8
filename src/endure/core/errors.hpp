// Bad input (a scenario, a sweep file, a flag, a trace): every problem found, each naming the
// file, the key path and what is wrong. The CLI prints them all and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace endure {

struct InputProblem {
  std::string file;     ///< file name, "--set" or "<embedded paper scenario>"; may be empty
  std::string key;      ///< key path, e.g. "sites.stations[1].position_m"; may be empty
  std::string message;  ///< what is wrong, e.g. "outside the arena"

  /// "file: key: message", leaving out empty parts.
  std::string to_string() const;
};

/// Thrown for bad input; carries every problem found, not just the first.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputProblem> problems);
  InputError(std::string file, std::string key, std::string message);
  const std::vector<InputProblem>& problems() const { return problems_; }

 private:
  std::vector<InputProblem> problems_;
};

}  // namespace endure
