// Plots of `endure reproduce` and `endure sweep` (ENDURE_CLI is the built binary): the PNGs exist
// where docs/experiments.md says, are real PNGs (decoded with cairo) and show something.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "endure/experiments/plots.hpp"
#include "endure/experiments/reproduce.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace {

namespace fs = std::filesystem;

class PlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("endure_plots_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int cli(const std::string& args) const {
    const std::string cmd = std::string(ENDURE_CLI) + " " + args + " > " +
                            (dir_ / "stdout.txt").string() + " 2> " +
                            (dir_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path dir_;
};

// The file starts with the 8-byte PNG signature, cairo decodes it, and it has more than a
// handful of distinct colours (a blank or single-colour picture has one or two).
void expect_drawn_png(const fs::path& path) {
  ASSERT_TRUE(fs::exists(path)) << path;
  std::ifstream in(path, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
  const int w = cairo_image_surface_get_width(s);
  const int h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < h; y += 2)
    for (int x = 0; x < w; x += 2) {
      std::uint32_t px = 0;
      std::memcpy(&px, data + y * stride + x * 4, 4);
      colours.insert(px);
    }
  cairo_surface_destroy(s);
  EXPECT_GT(w, 100) << path;
  EXPECT_GT(h, 100) << path;
  EXPECT_GT(colours.size(), 8u) << path << " looks blank";
}

TEST_F(PlotsTest, ReproduceWritesIndexPlotsPerRunLengthAndBatteryPerConfiguration) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(cli("reproduce --seeds 2 --iterations 100,150 --jobs 1 --out " + out.string()), 0);
  for (const char* n : {"100", "150"})
    for (const endure::PaperIndex& index : endure::paper_indices())
      expect_drawn_png(out / "plots" / n / (index.metric + ".png"));
  for (const endure::PaperConfiguration& c : endure::paper_configurations())
    expect_drawn_png(out / "plots" / ("battery_" + c.name + ".png"));
}

TEST_F(PlotsTest, ReproduceWithBadInputWritesNoPlots) {
  const fs::path out = dir_ / "out";
  EXPECT_EQ(cli("reproduce --set robots.count=-3 --seeds 2 --iterations 100 --out " + out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotsTest, SweepAndCollateWriteMainMetricPlots) {
  const fs::path sweep = dir_ / "s.toml";
  std::ofstream(sweep) << "seeds = 3\niterations = 120\n[grid]\npolicy = [\"greedy\", "
                          "\"energy-aware\"]\n";
  ASSERT_EQ(cli("sweep " + sweep.string() + " --jobs 1 --out " + (dir_ / "s").string()), 0);
  ASSERT_EQ(cli("collate " + (dir_ / "s").string() + " --out " + (dir_ / "c").string()), 0);
  for (const std::string& m : endure::sweep_plot_metrics()) {
    expect_drawn_png(dir_ / "s" / "plots" / (m + ".png"));
    expect_drawn_png(dir_ / "c" / "plots" / (m + ".png"));
  }
}

// The battery trace samples iteration 0 (full batteries) and then every 10 iterations, and the
// batteries drain in between: a run of 100 iterations has 11 samples per robot.
TEST(BatteryTrace, SamplesEveryTenIterationsFromFullBatteries) {
  const endure::ScenarioDef base = endure::paper_scenario_def();
  const endure::BatteryTrace t = endure::record_battery(base, {0, "x", {}, 1, 100}, 10);
  ASSERT_EQ(t.time_s.size(), 11u);
  EXPECT_DOUBLE_EQ(t.time_s.front(), 0.0);
  EXPECT_NEAR(t.time_s.back(), 100 * base.dt_s, 1e-9);
  ASSERT_EQ(t.energy_pct.size(), static_cast<std::size_t>(base.robots.count));
  for (const auto& e : t.energy_pct) {
    ASSERT_EQ(e.size(), 11u);
    EXPECT_DOUBLE_EQ(e.front(), base.robots.params.initial_energy_pct);
    EXPECT_LT(e.back(), e.front());
  }
  EXPECT_DOUBLE_EQ(t.min_energy_pct, base.policy.min_energy_pct);
}

}  // namespace
