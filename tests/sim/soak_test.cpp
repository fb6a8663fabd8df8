// Soak: a long run of 50 robots under the energy-aware policy with every world
// invariant checked after every iteration and resident memory measured at the start and the
// end. The normal suite runs 20000 iterations; the full soak of 1,000,000 iterations is
// disabled by default (docs/reliability.md, "Soak"):
//   build/bin/test_sim --gtest_also_run_disabled_tests --gtest_filter='Soak.DISABLED_*'
// ENDURE_SOAK_ITERATIONS overrides its length; ENDURE_SOAK_SET adds `--set` overrides
// (semicolon-separated, e.g. "safety.barrier_solver=decentralized;comms.drop_probability=0.2").
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "endure/io/scenario_toml.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/invariants.hpp"

namespace endure {
namespace {

// Resident set size of this process (kB), from /proc/self/status; -1 if unavailable.
long resident_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return -1;
}

// Bytes the allocator has handed out and not had back (glibc mallinfo2): tells a leak (this
// grows) from fragmentation or caching (only VmRSS grows).
long heap_in_use_kb() {
  return static_cast<long>(mallinfo2().uordblks / 1024);
}

std::vector<std::string> env_overrides() {
  std::vector<std::string> out;
  const char* raw = std::getenv("ENDURE_SOAK_SET");
  std::stringstream in(raw ? raw : "");
  for (std::string item; std::getline(in, item, ';');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The paper scenario tiled to 50 robots (scaled_paper_scenario_def: ten copies of the paper
// arena, so density and distances are the paper's), under which the paper team is sustainable;
// the centralized barrier with its exact fast paths. Message
// loss and a station outage keep the fault paths in the loop.
ScenarioDef soak_def() {
  ScenarioDef def = scaled_paper_scenario_def(50);
  def.name = "soak-50";
  def.comms.drop_probability = 0.05;
  def.faults.station_outages = {{0, 100.0, 200.0}};
  apply_overrides(def, env_overrides());
  return def;
}

struct SoakResult {
  std::int64_t iterations = 0;
  long rss_start_kb = 0;  ///< after the warm-up iterations, once buffers have grown
  long rss_end_kb = 0;
  long rss_max_kb = 0;  ///< over checkpoints every 5% of the run
  std::string first_broken;
  std::int64_t alive_end = 0;
  std::int64_t delivered = 0;
};

// Buffers grow to their working size while clusters, queues and message backlogs first form
// (about 3 MB within the first 20000 iterations here); memory is judged after `warm_up`.
SoakResult soak(std::int64_t iterations, std::int64_t warm_up) {
  Simulation sim(make_scenario(soak_def()), "energy-aware", 1);
  SoakResult out;
  const std::int64_t checkpoint = std::max<std::int64_t>(1, iterations / 20);
  for (std::int64_t k = 1; k <= iterations; ++k) {
    sim.step();
    const auto broken = check_invariants(sim.scenario(), sim.world());
    if (!broken.empty()) {
      out.first_broken = "iteration " + std::to_string(k) + ": " + broken.front().name + ": " +
                         broken.front().detail;
      break;
    }
    if (k == warm_up) out.rss_start_kb = out.rss_max_kb = resident_kb();
    if (k > warm_up && k % checkpoint == 0) {
      const long rss = resident_kb();
      out.rss_max_kb = std::max(out.rss_max_kb, rss);
      std::int64_t alive = 0;
      for (std::uint8_t a : sim.world().robots.alive) alive += a;
      std::printf(
          "soak: %lld iterations, %lld alive, %lld delivered, VmRSS %ld kB, heap in use "
          "%ld kB\n",
          static_cast<long long>(k), static_cast<long long>(alive),
          static_cast<long long>(sim.world().treasures_delivered), rss, heap_in_use_kb());
      std::fflush(stdout);
    }
    out.iterations = k;
  }
  out.rss_end_kb = resident_kb();
  out.rss_max_kb = std::max(out.rss_max_kb, out.rss_end_kb);
  for (std::size_t i = 0; i < sim.world().robots.size(); ++i)
    out.alive_end += sim.world().robots.alive[i];
  out.delivered = sim.world().treasures_delivered;
  std::printf(
      "soak: %lld iterations, %lld of 50 alive, %lld delivered, VmRSS %ld kB after "
      "warm-up, %ld kB at the end, %ld kB at most\n",
      static_cast<long long>(out.iterations), static_cast<long long>(out.alive_end),
      static_cast<long long>(out.delivered), out.rss_start_kb, out.rss_end_kb, out.rss_max_kb);
  return out;
}

// Memory is flat if it grew by less than this after warm-up: a leak of one 64-byte block per
// iteration would exceed it after 16000 iterations.
constexpr long kFlatMemoryKb = 1024;

void expect_sound(const SoakResult& r, std::int64_t iterations) {
  EXPECT_EQ(r.first_broken, "");
  EXPECT_EQ(r.iterations, iterations);
  EXPECT_GT(r.delivered, 0);
  ASSERT_GT(r.rss_start_kb, 0) << "no VmRSS in /proc/self/status";
  EXPECT_LT(r.rss_max_kb - r.rss_start_kb, kFlatMemoryKb)
      << "resident memory grew from " << r.rss_start_kb << " kB to " << r.rss_max_kb << " kB";
}

std::int64_t iterations_from_env(std::int64_t fallback) {
  const char* raw = std::getenv("ENDURE_SOAK_ITERATIONS");
  return raw ? std::strtoll(raw, nullptr, 10) : fallback;
}

TEST(Soak, TwentyThousandIterationsOf50RobotsKeepEveryInvariantAndFlatMemory) {
  expect_sound(soak(20000, 10000), 20000);
}

TEST(Soak, DISABLED_MillionIterationsOf50RobotsKeepEveryInvariantAndFlatMemory) {
  const std::int64_t iterations = iterations_from_env(1000000);
  expect_sound(soak(iterations, std::min<std::int64_t>(50000, iterations / 2)), iterations);
}

}  // namespace
}  // namespace endure
