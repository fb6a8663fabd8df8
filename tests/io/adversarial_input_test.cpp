// Inputs an adversarial user gives the readers: special files, non-finite numbers inside a
// recording, repeated keys and values. Each must end in an InputError naming the file and what
// is wrong, before any work starts.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "endure/core/errors.hpp"
#include "endure/io/input_file.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/replay_html.hpp"
#include "endure/io/sweep_toml.hpp"
#include "endure/io/trace_input.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"
#include "support/input_problems.hpp"
#include "support/temp_dir.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;
using test::problems_of;

class AdversarialInputTest : public test::TempDirTest {
 protected:
  AdversarialInputTest() : TempDirTest("endure_adversarial_") {}
};

// A short recording of the paper scenario, as `endure run --record` writes it.
RecordingWriter paper_recording_writer(std::int64_t iterations) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  Simulation sim(scenario, "energy-aware", 1);
  RecordingWriter writer(make_recording_meta(scenario, "energy-aware", 1, 1));
  for (std::int64_t k = 0; k < iterations; ++k) {
    sim.step();
    writer.observe(sim);
  }
  return writer;
}

TEST_F(AdversarialInputTest, AFifoIsRefusedWithoutBlocking) {
  // Opening a FIFO for reading blocks until a writer comes; the reader must not even try.
  // (Were it to block, the test would hang: the ctest timeout is the guard.)
  const fs::path fifo = dir_ / "runs.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string message = problems_of([&] { RecordingReader reader(fifo.string()); });
  EXPECT_NE(message.find(fifo.string() + ": is a FIFO (named pipe), not a regular file"),
            std::string::npos)
      << message;
  EXPECT_NE(problems_of([&] { read_recording(fifo.string()); }).find("FIFO"), std::string::npos);
  EXPECT_NE(problems_of([&] { refuse_special_file(fifo.string(), "runs.csv"); }).find("FIFO"),
            std::string::npos);
  EXPECT_NE(problems_of([&] { read_recording(dir_.string()); }).find("is a folder"),
            std::string::npos);
  refuse_special_file((dir_ / "missing").string(), "runs.csv");  // a missing file passes
}

TEST_F(AdversarialInputTest, AFileWithoutTheSignatureIsRefusedAfterItsFirstBytes) {
  // 64 MiB of zeros (sparse): refused after reading the signature, not after reading it all.
  const fs::path zeros = dir_ / "zeros.bin";
  { std::ofstream(zeros) << ""; }
  fs::resize_file(zeros, 64u << 20);
  const std::string message = problems_of([&] { RecordingReader reader(zeros.string()); });
  EXPECT_NE(message.find(zeros.string() + ": not an endure recording"), std::string::npos)
      << message;
}

TEST_F(AdversarialInputTest, NonFinitePosesInARecordingAreRefused) {
  RecordingWriter writer = paper_recording_writer(3);
  const std::string good = writer.bytes();
  const Recording decoded = parse_recording(good);
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    RecordingWriter copy(decoded.meta);
    for (RecordingFrame f : decoded.frames) {
      if (f.iteration == 2) f.pose[1].y = bad;
      copy.add_frame(f);
    }
    const std::string message = problems_of([&] { parse_recording(copy.bytes(), "r.bin"); });
    EXPECT_NE(message.find("r.bin: not a valid endure recording: robot 1 of iteration 2 has a "
                           "pose or energy that is not a finite number"),
              std::string::npos)
        << message;
  }
}

TEST_F(AdversarialInputTest, TheStreamedReaderDecodesWhatTheWholeFileReaderDoes) {
  RecordingWriter writer = paper_recording_writer(200);
  const fs::path path = dir_ / "r.bin";
  writer.write(path.string());
  const Recording whole = parse_recording(writer.bytes(), path.string());
  const Recording streamed = read_recording(path.string());
  ASSERT_EQ(streamed.frames.size(), whole.frames.size());
  EXPECT_EQ(recording_meta_json(streamed.meta), recording_meta_json(whole.meta));
  // Re-encoding is exact, so equal encodings mean equal frames.
  RecordingWriter a(whole.meta);
  RecordingWriter b(streamed.meta);
  for (const RecordingFrame& f : whole.frames) a.add_frame(f);
  for (const RecordingFrame& f : streamed.frames) b.add_frame(f);
  EXPECT_EQ(a.bytes(), b.bytes());
  // A truncated file names the byte where it ends.
  const std::string bytes = writer.bytes();
  std::ofstream(dir_ / "cut.bin", std::ios::binary) << bytes.substr(0, bytes.size() - 7);
  EXPECT_NE(problems_of([&] { read_recording((dir_ / "cut.bin").string()); }).find("truncated"),
            std::string::npos);
}

TEST_F(AdversarialInputTest, TheStreamedPageEqualsTheWholeRecordingPage) {
  RecordingWriter writer = paper_recording_writer(300);
  const fs::path rec = dir_ / "r.bin";
  writer.write(rec.string());
  const ReplayPageSize size = write_replay_html_file(rec.string(), (dir_ / "r.html").string());
  EXPECT_EQ(size.frames, writer.frame_count());
  EXPECT_EQ(size.robots, 5u);
  EXPECT_EQ(read(dir_ / "r.html"), replay_html(read_recording(rec.string())));
}

TEST_F(AdversarialInputTest, ARecordingWithoutFramesIsRefusedNamingTheFile) {
  const RecordingWriter writer = paper_recording_writer(1);
  RecordingWriter empty(parse_recording(writer.bytes()).meta);
  const fs::path rec = dir_ / "empty.bin";
  empty.write(rec.string());
  const std::string message =
      problems_of([&] { write_replay_html_file(rec.string(), (dir_ / "e.html").string()); });
  EXPECT_NE(message.find(rec.string() + ": the recording has no frames to replay"),
            std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(dir_ / "e.html"));
}

TEST(AdversarialTrace, DuplicateKeysAreRefusedNotSilentlyOverridden) {
  const std::string json =
      R"({"profile": "v1", "controller": "si_position", "iterations": 10,
          "initial_poses": [[0, 0, 0]], "goals": [[0.5, 0.5]], "goals": [[0.1, 0.1]]})";
  const std::string message = problems_of([&] { parse_trace_input(json, "t.json"); });
  EXPECT_NE(message.find("t.json: goals: the key appears more than once"), std::string::npos)
      << message;
}

TEST(AdversarialTrace, TheBarrierIsRefusedForMoreRobotsThanItCanSolveInTime) {
  const auto input = [](std::size_t robots, const std::string& barrier) {
    std::string poses;
    std::string goals;
    for (std::size_t i = 0; i < robots; ++i) {
      const std::string x = std::to_string(-1.5 + 0.01 * static_cast<double>(i));
      poses += (i ? "," : "") + ("[" + x + ", 0, 0]");
      goals += (i ? "," : "") + ("[" + x + ", 0.5]");
    }
    return R"({"profile": "v1", "controller": "si_position", "iterations": 3, "barrier": ")" +
           barrier + R"(", "initial_poses": [)" + poses + R"(], "goals": [)" + goals + "]}";
  };
  const std::string message = problems_of(
      [&] { parse_trace_input(input(kMaxTraceBarrierRobots + 1, "unicycle_with_boundary"), "t"); });
  EXPECT_NE(message.find("t: initial_poses: has 1001 robots; with the barrier at most 1000"),
            std::string::npos)
      << message;
  EXPECT_NO_THROW(parse_trace_input(input(kMaxTraceBarrierRobots, "unicycle_with_boundary"), "t"));
  EXPECT_NO_THROW(parse_trace_input(input(kMaxTraceBarrierRobots + 1, "none"), "t"));
}

TEST(AdversarialSweep, RepeatedRunLengthsAndGridValuesAreRefusedLikeRepeatedSeeds) {
  const auto problems = [](const std::string& text) {
    return problems_of([&] { parse_sweep_toml(text, "s.toml", "."); });
  };
  EXPECT_NE(problems("seeds = 2\niterations = [10, 10]\n")
                .find("s.toml: iterations[1]: run length 10 is listed twice"),
            std::string::npos);
  EXPECT_NE(problems("seeds = 2\niterations = 10\n[grid]\npolicy = [\"greedy\", \"greedy\"]\n")
                .find("s.toml: grid.policy[1]: the value \"greedy\" is listed twice"),
            std::string::npos)
      << problems("seeds = 2\niterations = 10\n[grid]\npolicy = [\"greedy\", \"greedy\"]\n");
  EXPECT_NE(problems("seeds = 2\niterations = 10\n[grid]\n\"robots.count\" = [3, 4, 3]\n")
                .find("grid.robots.count[2]: the value 3 is listed twice"),
            std::string::npos);
  // Distinct values still plan.
  EXPECT_NO_THROW(
      parse_sweep_toml("seeds = 2\niterations = [10, 20]\n[grid]\npolicy = "
                       "[\"greedy\", \"cbaa\"]\n",
                       "s.toml", "."));
}

}  // namespace
}  // namespace endure
