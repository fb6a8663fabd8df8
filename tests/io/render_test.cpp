#include "endure/io/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <sys/wait.h>

#include "endure/core/errors.hpp"
#include "endure/io/replay_html.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kArenaFill = 0xf3f1ea;  // render.cpp's arena colour
constexpr std::uint32_t kWhite = 0xffffff;

// One robot in an empty default arena, one frame per pose given.
Recording one_robot(const std::vector<Pose>& poses, RobotState state, double energy_pct) {
  Recording rec;
  rec.meta.battery_capacity_pct = {100.0};
  rec.meta.min_energy_pct = 20.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    RecordingFrame f;
    f.iteration = static_cast<std::int64_t>(k + 1);
    f.pose = {poses[k]};
    f.energy_pct = {energy_pct};
    f.state = {state};
    f.task_kind = {Task::Kind::kNone};
    f.task_target = {-1};
    f.carrying = {-1};
    f.alive = {1};
    rec.frames.push_back(f);
  }
  return rec;
}

RenderOptions plain() {
  RenderOptions o;
  o.text = false;
  o.trail_s = 0.0;
  o.comm_edges = false;
  return o;
}

std::uint32_t rgb_at(const Image& image, Vec2 p) {
  return image.at(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))) &
         0xffffffU;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Render, RobotAtAKnownPoseLightsThePixelsThere) {
  const Pose pose{0.5, 0.3, 0.0};  // facing +x
  const Recording rec = one_robot({pose}, RobotState::kGoToTreasure, 100.0);
  const RenderOptions o = plain();
  const Image image = render_frame_image(rec, 0, o);
  ASSERT_EQ(image.width_px, o.width_px);
  const std::uint32_t body = state_color_rgb(RobotState::kGoToTreasure);
  const double r = kRobotDrawRadiusM;
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x, pose.y})), body);
  // The rear half is body colour; the heading bar marks the front in dark ink.
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x - 0.7 * r, pose.y})), body);
  const std::uint32_t front =
      rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x + 0.75 * r, pose.y}));
  EXPECT_NE(front, body);
  EXPECT_LT(front & 0xffU, 0x40U);
  // Nothing elsewhere: the mirrored position and the arena's corners are arena floor.
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {-pose.x, -pose.y})), kArenaFill);
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {-1.5, 0.9})), kArenaFill);
  // Outside the arena is the white page.
  EXPECT_EQ(image.at(2, 2) & 0xffffffU, kWhite);
}

TEST(Render, HeadingFollowsTheta) {
  const Pose pose{-0.4, -0.2, kPi / 2.0};  // facing +y (up in the picture)
  const Recording rec = one_robot({pose}, RobotState::kIdle, 100.0);
  const RenderOptions o = plain();
  const Image image = render_frame_image(rec, 0, o);
  const double r = kRobotDrawRadiusM;
  const std::uint32_t body = state_color_rgb(RobotState::kIdle);
  EXPECT_LT(rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x, pose.y + 0.75 * r})) & 0xffU, 0x40U);
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x, pose.y - 0.7 * r})), body);
  EXPECT_EQ(rgb_at(image, arena_to_pixel(rec.meta, o, {pose.x + 0.7 * r, pose.y})), body);
}

TEST(Render, BatteryBarShowsTheChargeLevel) {
  const Pose pose{0.0, 0.0, 0.0};
  const RenderOptions o = plain();
  const Vec2 c = arena_to_pixel(Recording{}.meta, o, {0.0, 0.0});
  const double r_px = kRobotDrawRadiusM * (arena_to_pixel(Recording{}.meta, o, {1.0, 0.0}).x - c.x);
  const double bar_y = c.y - r_px - 6.0;  // the bar is 4 px tall, 8 px above the rim
  const double left_x = c.x - r_px + 2.0;
  const double right_x = c.x + r_px - 2.0;
  const Image full = render_frame_image(one_robot({pose}, RobotState::kIdle, 100.0), 0, o);
  EXPECT_EQ(rgb_at(full, {left_x, bar_y}), 0x43a047U);  // green
  EXPECT_EQ(rgb_at(full, {right_x, bar_y}), 0x43a047U);
  const Image low = render_frame_image(one_robot({pose}, RobotState::kIdle, 10.0), 0, o);
  EXPECT_EQ(rgb_at(low, {left_x, bar_y}), 0xe53935U);   // red below E_min
  EXPECT_EQ(rgb_at(low, {right_x, bar_y}), 0x424242U);  // the empty part of the bar
}

TEST(Render, MovingRobotMovesItsPixels) {
  const Recording rec = one_robot({{0.5, 0.3, 0.0}, {-0.8, -0.4, 0.0}}, RobotState::kGoToBin, 80.0);
  const RenderOptions o = plain();
  const Image first = render_frame_image(rec, 0, o);
  const Image second = render_frame_image(rec, 1, o);
  const Vec2 a = arena_to_pixel(rec.meta, o, {0.5, 0.3});
  const Vec2 b = arena_to_pixel(rec.meta, o, {-0.8, -0.4});
  const std::uint32_t body = state_color_rgb(RobotState::kGoToBin);
  EXPECT_EQ(rgb_at(first, a), body);
  EXPECT_EQ(rgb_at(first, b), kArenaFill);
  EXPECT_EQ(rgb_at(second, a), kArenaFill);
  EXPECT_EQ(rgb_at(second, b), body);
}

// A short paper run, recorded every 10th iteration.
Recording paper_recording(std::int64_t iterations) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  Simulation sim(scenario, "energy-aware", 1);
  RecordingWriter writer(make_recording_meta(scenario, "energy-aware", 1, 10));
  for (std::int64_t k = 0; k < iterations; ++k) {
    sim.step();
    writer.observe(sim);
  }
  return parse_recording(writer.bytes());
}

TEST(Render, PaperFrameIsNotBlank) {
  const Recording rec = paper_recording(600);
  const Image image = render_frame_image(rec, rec.frames.size() - 1);
  std::size_t lit = 0;
  std::set<std::uint32_t> colours;
  for (std::uint32_t p : image.argb) {
    const std::uint32_t rgb = p & 0xffffffU;
    if (rgb != kWhite && rgb != kArenaFill) ++lit;
    colours.insert(rgb);
  }
  // Sites, five robots with bars, text and the arena border: well over 1% of the picture.
  EXPECT_GT(lit, image.argb.size() / 100);
  EXPECT_GT(colours.size(), 20U);
  // Every robot's body is drawn where the recording says it is.
  const RecordingFrame& f = rec.frames.back();
  for (std::size_t i = 0; i < f.pose.size(); ++i) {
    const std::uint32_t at =
        rgb_at(image, arena_to_pixel(rec.meta, {}, {f.pose[i].x, f.pose[i].y}));
    const RobotState shown = f.alive[i] != 0 ? f.state[i] : RobotState::kDead;
    if (f.carrying[i] < 0) {
      EXPECT_EQ(at, state_color_rgb(shown)) << "robot " << i;
    }
  }
}

class RenderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("endure_render_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderFiles, WritesPngAndSvgFrames) {
  const Recording rec = paper_recording(100);
  render_frame_file(rec, 3, (dir_ / "frame.png").string());
  render_frame_file(rec, 3, (dir_ / "frame.svg").string());
  EXPECT_EQ(read_file(dir_ / "frame.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  const std::string svg = read_file(dir_ / "frame.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_THROW(render_frame_file(rec, 3, (dir_ / "frame.gif").string()), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "frame.gif"));
}

TEST_F(RenderFiles, ReplayPageIsSelfContained) {
  const std::string html = replay_html(paper_recording(100));
  EXPECT_EQ(html.find(kViewerDataMarker), std::string::npos);
  EXPECT_NE(html.find("window.ENDURE_DATA"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_THROW(replay_html(Recording{}), InputError);
}

TEST_F(RenderFiles, EncodesVideoWithFfmpeg) {
  if (!ffmpeg_available()) GTEST_SKIP() << "ffmpeg is not installed";
  const Recording rec = paper_recording(150);
  RenderOptions o;
  o.width_px = 321;  // odd: the encoder needs even sizes, render_video must adjust
  o.height_px = 200;
  render_video(rec, (dir_ / "run.mp4").string(), o, 30, 1);
  const std::string mp4 = read_file(dir_ / "run.mp4");
  ASSERT_GT(mp4.size(), 1000U);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
}

TEST_F(RenderFiles, VideoWithoutFfmpegFailsWithAClearMessage) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  Simulation sim(scenario, "greedy", 1);
  RecordingWriter writer(make_recording_meta(scenario, "greedy", 1, 1));
  sim.step();
  writer.observe(sim);
  const fs::path rec = dir_ / "run.rec";
  writer.write(rec.string());
  const std::string command = "env PATH=/nonexistent " + std::string(ENDURE_CLI) + " render " +
                              rec.string() + " --video " + (dir_ / "out.mp4").string() + " 2> " +
                              (dir_ / "err.txt").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(read_file(dir_ / "err.txt").find("ffmpeg"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out.mp4"));
}

}  // namespace
}  // namespace endure
