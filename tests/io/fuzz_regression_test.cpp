// Every input the fuzzers (fuzz/, docs/reliability.md) found crashing, hanging or exhausting
// memory, and every hand-made input that crashed a reader or a consumer of what it read, is kept
// in tests/data/fuzz/<target>/ and read here the way its fuzz target reads it. (Inputs too big
// to keep, such as the 200,000-level dotted key, are generated in input_limits_test.cpp.)
// Each must now end in an InputError whose problems name the file and say what is wrong (the
// expected words are in the table below), or load cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/experiments/sweep.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/io/sweep_toml.hpp"
#include "endure/io/trace_input.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(ENDURE_SOURCE_DIR) / "tests" / "data" / "fuzz";

/// What each kept input must now say; "" means it must load without an error.
const std::map<std::string, std::string>& expected_messages() {
  static const std::map<std::string, std::string> kExpected = {
      // Before the reader checked indices, `endure render` read robot 5 of 5 out of bounds
      // (found by reading render.cpp while writing fuzz_recording: the bad index only hurt a
      // later consumer, so the reader's fuzz target alone could not see it).
      {"station_occupant_out_of_range.rec",
       "not a valid endure recording: station occupant robot 5 out of range (there are 5)"},
      {"carried_treasure_out_of_range.rec",
       "not a valid endure recording: carried treasure 8 out of range (there are 5)"},
  };
  return kExpected;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The target's reading of `bytes`, as the fuzz target in fuzz/<target>_fuzz.cpp does it.
void load_as(const std::string& target, const std::string& bytes, const std::string& name) {
  if (target == "scenario_toml") {
    make_scenario(parse_scenario_toml(bytes, name), name);
  } else if (target == "sweep_toml") {
    const SweepDef def = parse_sweep_toml(bytes, name, "/nonexistent");
    if (def.scenario_file.empty()) plan_sweep(def);
  } else if (target == "trace_input") {
    parse_trace_input(bytes, name);
  } else {
    parse_recording(bytes, name);
  }
}

std::vector<fs::path> kept_inputs(const std::string& target) {
  std::vector<fs::path> files;
  if (fs::exists(kData / target))
    for (const auto& e : fs::directory_iterator(kData / target))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, KeptInputsEndInAClearErrorNotACrash) {
  for (const fs::path& file : kept_inputs(GetParam())) {
    const std::string name = file.filename().string();
    SCOPED_TRACE(GetParam() + "/" + name);
    const auto expected = expected_messages().find(name);
    ASSERT_NE(expected, expected_messages().end())
        << "list the message this input must give in expected_messages()";
    std::string problems;
    try {
      load_as(GetParam(), read_bytes(file), name);
    } catch (const InputError& e) {
      for (const InputProblem& p : e.problems()) {
        EXPECT_EQ(p.file, name);
        EXPECT_FALSE(p.message.empty());
        problems += p.to_string() + "\n";
      }
    }
    if (expected->second.empty())
      EXPECT_EQ(problems, "");
    else
      EXPECT_NE(problems.find(expected->second), std::string::npos) << problems;
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression,
                         ::testing::Values("scenario_toml", "sweep_toml", "trace_input",
                                           "recording"));

}  // namespace
}  // namespace endure
