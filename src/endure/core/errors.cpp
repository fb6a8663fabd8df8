#include "endure/core/errors.hpp"

namespace endure {

std::string InputProblem::to_string() const {
  std::string out;
  for (const std::string* part : {&file, &key}) {
    if (part->empty()) continue;
    out += *part;
    out += ": ";
  }
  out += message;
  return out;
}

namespace {
std::string join(const std::vector<InputProblem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.to_string();
  }
  return out;
}
}  // namespace

InputError::InputError(std::vector<InputProblem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

InputError::InputError(std::string file, std::string key, std::string message)
    : InputError(std::vector<InputProblem>{{std::move(file), std::move(key), std::move(message)}}) {
}

}  // namespace endure
