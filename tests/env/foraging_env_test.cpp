// The learning environment: actions become tasks, rewards add up to what the world delivered,
// deaths cost the penalty once, episodes end and restart by their seeds, and M worlds give the
// same numbers on one thread or two.
#include "endure/env/foraging_env.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <vector>

#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace {

using endure::EnvOptions;
using endure::ForagingEnv;
using endure::VectorEnv;

endure::Scenario paper() {
  return endure::make_scenario(endure::paper_scenario_def());
}

struct Outcome {
  std::vector<float> reward;
  std::vector<std::uint8_t> dead;
  bool all_dead = false;
  bool truncated = false;
};

Outcome step(ForagingEnv& env, const std::vector<std::int32_t>& actions) {
  Outcome o;
  o.reward.resize(env.robot_count());
  o.dead.resize(env.robot_count());
  env.step(actions, o.reward, o.dead, o.all_dead, o.truncated);
  return o;
}

// A simple rule as an agent would give it: an idle robot fetches site i % S, a low one charges.
std::vector<std::int32_t> fetch_or_charge(const ForagingEnv& env) {
  const auto& r = env.simulation().world().robots;
  const auto& layout = env.actions();
  std::vector<std::int32_t> a(env.robot_count(), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (r.energy_pct[i] < 40.0 && r.task[i].kind != endure::Task::Kind::kCharge)
      a[i] = static_cast<std::int32_t>(1 + layout.sites + i % layout.stations);
    else if (r.task[i].kind == endure::Task::Kind::kNone)
      a[i] = static_cast<std::int32_t>(1 + i % layout.sites);
  }
  return a;
}

TEST(ForagingEnv, ActionsBecomeTasksAndRewardsAddUpToTheValueDelivered) {
  ForagingEnv env(paper(), EnvOptions{});
  ASSERT_EQ(env.actions().count(), 1 + 5 + 2u);  // keep, 5 sites, 2 stations
  step(env, {1, 2, 0, 6, 7});
  const auto& task = env.simulation().world().robots.task;
  EXPECT_EQ(task[0].kind, endure::Task::Kind::kTreasure);
  EXPECT_EQ(task[0].treasure.index(), 0u);
  EXPECT_EQ(task[1].treasure.index(), 1u);
  EXPECT_EQ(task[2].kind, endure::Task::Kind::kNone);
  EXPECT_EQ(task[3].kind, endure::Task::Kind::kCharge);
  EXPECT_EQ(task[3].station.index(), 0u);
  EXPECT_EQ(task[4].station.index(), 1u);
  double total = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Outcome o = step(env, fetch_or_charge(env));
    total += std::accumulate(o.reward.begin(), o.reward.end(), 0.0);
  }
  EXPECT_GT(total, 0.0);
  EXPECT_NEAR(total, env.simulation().world().treasure_value_delivered, 1e-3);
}

TEST(ForagingEnv, ADeathCostsThePenaltyOnceAndLasts) {
  endure::ScenarioDef def = endure::paper_scenario_def();
  def.robots.params.initial_energy_pct = 0.5;  // 50 iterations of idle drain
  ForagingEnv env(endure::make_scenario(def), EnvOptions{1, 3000, 7.0});
  double total = 0.0;
  Outcome o;
  int steps = 0;
  while (!o.all_dead && steps < 200) {
    o = step(env, std::vector<std::int32_t>(5, 0));
    total += std::accumulate(o.reward.begin(), o.reward.end(), 0.0);
    ++steps;
  }
  EXPECT_TRUE(o.all_dead);
  EXPECT_FALSE(o.truncated);
  EXPECT_DOUBLE_EQ(total, -7.0 * 5);
  for (std::uint8_t d : o.dead) EXPECT_EQ(d, 1);
  // Actions of the dead are ignored and counted.
  const std::int64_t before = env.ignored_actions();
  step(env, {1, 1, 1, 1, 1});
  EXPECT_EQ(env.ignored_actions(), before + 5);
}

TEST(ForagingEnv, EpisodesAreTruncatedAtMaxStepsAndReplayBySeed) {
  ForagingEnv a(paper(), EnvOptions{3, 10, 10.0});
  ForagingEnv b(paper(), EnvOptions{3, 10, 10.0});
  a.reset(42);
  b.reset(42);
  Outcome o;
  for (int k = 0; k < 10; ++k) {
    EXPECT_FALSE(o.truncated);
    o = step(a, fetch_or_charge(a));
    step(b, fetch_or_charge(b));
  }
  EXPECT_TRUE(o.truncated);
  EXPECT_EQ(a.simulation().world().iteration, 30);
  std::vector<float> oa(a.robot_count() * a.observation_size());
  std::vector<float> ob(oa.size());
  a.observe(oa);
  b.observe(ob);
  EXPECT_EQ(oa, ob);
  EXPECT_THROW(step(a, {8, 0, 0, 0, 0}), std::out_of_range);
  EXPECT_THROW(step(a, {-1, 0, 0, 0, 0}), std::out_of_range);
  EXPECT_THROW(step(a, {0, 0}), std::invalid_argument);
}

TEST(ForagingEnv, ObservationsDescribeTheRobotAndTheSharedWorld) {
  ForagingEnv env(paper(), EnvOptions{});
  const std::size_t d = env.observation_size();
  ASSERT_EQ(d, endure::kOwnObservationSize + 5 + 2);
  std::vector<float> obs(env.robot_count() * d);
  env.observe(obs);
  const auto& pose = env.simulation().world().robots.pose;
  for (std::size_t i = 0; i < env.robot_count(); ++i) {
    EXPECT_FLOAT_EQ(obs[i * d + 0], static_cast<float>(pose[i].x));
    EXPECT_FLOAT_EQ(obs[i * d + 4], 1.0F);                                          // full battery
    EXPECT_FLOAT_EQ(obs[i * d + 8], 1.0F);                                          // alive
    for (std::size_t j = 0; j < 5; ++j) EXPECT_FLOAT_EQ(obs[i * d + 9 + j], 1.0F);  // available
    EXPECT_FLOAT_EQ(obs[i * d + 14], 0.0F);  // no station busy yet
  }
}

struct VectorRun {
  std::vector<float> obs, reward;
  std::vector<std::uint8_t> dead, done, truncated;
};

VectorRun run_vector(unsigned threads) {
  VectorEnv env(paper(), 7, EnvOptions{2, 40, 10.0}, threads);
  env.reset(5);
  const std::size_t m = env.num_envs(), n = env.robot_count();
  VectorRun r{std::vector<float>(m * n * env.observation_size()), std::vector<float>(m * n),
              std::vector<std::uint8_t>(m * n), std::vector<std::uint8_t>(m),
              std::vector<std::uint8_t>(m)};
  std::vector<std::int32_t> actions(m * n);
  std::size_t episodes_ended = 0;
  for (int k = 0; k < 100; ++k) {
    for (std::size_t i = 0; i < actions.size(); ++i)
      actions[i] = static_cast<std::int32_t>((i * 7 + static_cast<std::size_t>(k)) % 8);
    env.step(actions, r.obs, r.reward, r.dead, r.done, r.truncated);
    episodes_ended += static_cast<std::size_t>(std::count(r.done.begin(), r.done.end(), 1));
  }
  EXPECT_EQ(episodes_ended, 7u * 2);  // 40 steps each: ended at steps 40 and 80, then reset
  return r;
}

TEST(VectorEnv, OneThreadOrTwoGiveTheSameNumbers) {
  const VectorRun one = run_vector(1);
  const VectorRun two = run_vector(2);
  EXPECT_EQ(one.obs, two.obs);
  EXPECT_EQ(one.reward, two.reward);
  EXPECT_EQ(one.dead, two.dead);
}

TEST(VectorEnv, WorldMStartsFromSeedPlusM) {
  VectorEnv env(paper(), 3, EnvOptions{}, 1);
  env.reset(10);
  std::vector<float> obs(3 * env.robot_count() * env.observation_size());
  env.observe(obs);
  ForagingEnv single(paper(), EnvOptions{});
  single.reset(12);
  std::vector<float> third(env.robot_count() * env.observation_size());
  single.observe(third);
  EXPECT_TRUE(std::equal(third.begin(), third.end(), obs.begin() + 2 * third.size()));
}

}  // namespace
