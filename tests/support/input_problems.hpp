// The problems of an expected InputError as one string, for tests that match its messages.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "endure/core/errors.hpp"

namespace endure::test {

/// The problems of the InputError that `f` throws, one per line (fails the test if it throws
/// none).
template <class F>
std::string problems_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    std::string all;
    for (const InputProblem& p : e.problems()) all += p.to_string() + "\n";
    return all;
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

}  // namespace endure::test
