#include "endure/env/foraging_env.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "endure/policy/policy.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

// The policy of an env: it hands on the commands the actions gave, once, then carries on.
class ExternalCommands final : public Policy {
 public:
  explicit ExternalCommands(std::size_t robots) : pending_(robots) {}
  std::string_view name() const override { return "external"; }
  void decide(const PolicyView&, std::vector<Command>& commands) override {
    std::copy(pending_.begin(), pending_.end(), commands.begin());
    std::fill(pending_.begin(), pending_.end(), Command{});
  }
  std::vector<Command>& pending() { return pending_; }

 private:
  std::vector<Command> pending_;
};

}  // namespace

Command ActionLayout::command(std::int64_t a) const {
  if (a < 0 || static_cast<std::size_t>(a) >= count())
    throw std::out_of_range("action " + std::to_string(a) + " is not in [0, " +
                            std::to_string(count()) + ")");
  const auto k = static_cast<std::size_t>(a);
  if (k == 0) return Command{};
  if (k <= sites) return Command::fetch(TreasureId{k - 1});
  return Command::charge(StationId{k - 1 - sites}, 100.0);
}

ForagingEnv::ForagingEnv(Scenario scenario, EnvOptions options)
    : scenario_(std::move(scenario)),
      options_(options),
      layout_{scenario_.def().sites.treasures.size(), scenario_.def().sites.stations.size()} {
  if (options_.iterations_per_step < 1)
    throw std::invalid_argument("iterations_per_step must be at least 1");
  if (options_.max_steps < 1) throw std::invalid_argument("max_steps must be at least 1");
  reset(scenario_.def().seed);
}

ForagingEnv::~ForagingEnv() = default;
ForagingEnv::ForagingEnv(ForagingEnv&&) noexcept = default;
ForagingEnv& ForagingEnv::operator=(ForagingEnv&&) noexcept = default;

void ForagingEnv::reset(std::uint64_t seed) {
  ExternalCommands* external = nullptr;
  sim_ = std::make_unique<Simulation>(
      scenario_,
      [&external](const PolicySetup& setup) {
        auto policy = std::make_unique<ExternalCommands>(setup.model.scenario().robot_count());
        external = policy.get();
        return policy;
      },
      seed);
  pending_ = &external->pending();
  steps_ = 0;
}

std::size_t ForagingEnv::observation_size() const {
  return kOwnObservationSize + layout_.sites + layout_.stations;
}

void ForagingEnv::step(std::span<const std::int32_t> actions, std::span<float> reward,
                       std::span<std::uint8_t> dead, bool& all_dead, bool& truncated) {
  const std::size_t n = robot_count();
  if (actions.size() != n || reward.size() != n || dead.size() != n)
    throw std::invalid_argument("step: expected " + std::to_string(n) + " actions");
  const RobotColumns& robots = sim_->world().robots;
  for (std::size_t i = 0; i < n; ++i) {
    Command c = layout_.command(actions[i]);
    const bool ignored =
        c.kind != Command::Kind::kKeep &&
        (!robots.alive[i] || (c.kind == Command::Kind::kFetch && robots.carrying[i].valid()));
    if (ignored) {
      ++ignored_actions_;
      c = Command{};
    }
    (*pending_)[i] = c;
  }
  std::fill(reward.begin(), reward.end(), 0.0F);
  for (std::int64_t k = 0; k < options_.iterations_per_step; ++k) {
    sim_->step();
    for (const Delivery& d : sim_->events().deliveries)
      reward[d.robot.index()] += static_cast<float>(d.value);
    for (const RobotId r : sim_->events().deaths)
      reward[r.index()] -= static_cast<float>(options_.death_penalty);
  }
  ++steps_;
  all_dead = true;
  for (std::size_t i = 0; i < n; ++i) {
    dead[i] = robots.alive[i] ? 0 : 1;
    all_dead = all_dead && dead[i] != 0;
  }
  truncated = steps_ >= options_.max_steps;
}

void ForagingEnv::observe(std::span<float> out) const {
  const std::size_t n = robot_count();
  const std::size_t d = observation_size();
  if (out.size() != n * d) throw std::invalid_argument("observe: wrong buffer size");
  const WorldState& world = sim_->world();
  const RobotColumns& r = world.robots;
  float* shared = out.data() + kOwnObservationSize;  // robot 0's copy of the world part
  for (std::size_t j = 0; j < layout_.sites; ++j) shared[j] = world.treasures[j].available;
  for (std::size_t s = 0; s < layout_.stations; ++s) {
    const StationState& station = world.stations[s];
    shared[layout_.sites + s] = station.occupant.valid() || !station.queue.empty();
  }
  for (std::size_t i = 0; i < n; ++i) {
    float* o = out.data() + i * d;
    o[0] = static_cast<float>(r.pose[i].x);
    o[1] = static_cast<float>(r.pose[i].y);
    o[2] = static_cast<float>(std::cos(r.pose[i].theta));
    o[3] = static_cast<float>(std::sin(r.pose[i].theta));
    o[4] = static_cast<float>(r.energy_pct[i] / 100.0);
    o[5] = r.carrying[i].valid();
    o[6] = r.task[i].kind == Task::Kind::kTreasure;
    o[7] = r.task[i].kind == Task::Kind::kCharge;
    o[8] = r.alive[i];
    if (i > 0) std::copy(shared, shared + (d - kOwnObservationSize), o + kOwnObservationSize);
  }
}

WorkerPool::WorkerPool(unsigned threads)
    : start_(static_cast<std::ptrdiff_t>(std::max(1U, threads))),
      finish_(static_cast<std::ptrdiff_t>(std::max(1U, threads))) {
  for (unsigned k = 1; k < threads; ++k)
    workers_.emplace_back([this, k] {
      for (;;) {
        start_.arrive_and_wait();
        if (stop_) return;
        (*work_)(k);
        finish_.arrive_and_wait();
      }
    });
}

WorkerPool::~WorkerPool() {
  stop_ = true;
  start_.arrive_and_wait();
}

void WorkerPool::run(const std::function<void(unsigned)>& work) {
  work_ = &work;
  start_.arrive_and_wait();
  work(0);
  finish_.arrive_and_wait();
}

VectorEnv::VectorEnv(const Scenario& scenario, std::size_t num_envs, EnvOptions options,
                     unsigned threads, bool autoreset)
    : autoreset_(autoreset) {
  if (num_envs == 0) throw std::invalid_argument("num_envs must be at least 1");
  envs_.reserve(num_envs);
  for (std::size_t m = 0; m < num_envs; ++m) envs_.emplace_back(scenario, options);
  episodes_.assign(num_envs, 0);
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  pool_ = std::make_unique<WorkerPool>(
      static_cast<unsigned>(std::min<std::size_t>(threads == 0 ? cores : threads, num_envs)));
  reset(scenario.def().seed);
}

void VectorEnv::reset(std::uint64_t base_seed) {
  base_seed_ = base_seed;
  for (std::size_t m = 0; m < envs_.size(); ++m) {
    episodes_[m] = 1;
    envs_[m].reset(base_seed + m);
  }
}

void VectorEnv::step(std::span<const std::int32_t> actions, std::span<float> obs,
                     std::span<float> reward, std::span<std::uint8_t> dead,
                     std::span<std::uint8_t> done, std::span<std::uint8_t> truncated) {
  const std::size_t m_count = envs_.size();
  const std::size_t n = robot_count();
  const std::size_t d = observation_size();
  if (actions.size() != m_count * n || obs.size() != m_count * n * d ||
      reward.size() != m_count * n || dead.size() != m_count * n || done.size() != m_count ||
      truncated.size() != m_count)
    throw std::invalid_argument("step: arrays must be shaped (num_envs, robots, ...)");
  // Checked here, before any worker starts: an exception must not leave a thread.
  for (const std::int32_t a : actions) (void)this->actions().command(a);
  const unsigned threads = pool_->size();
  const std::size_t chunk = (m_count + threads - 1) / threads;
  pool_->run([&](unsigned k) {
    const std::size_t end = std::min(m_count, (k + 1) * chunk);
    for (std::size_t m = k * chunk; m < end; ++m) {
      bool all_dead = false;
      bool cut = false;
      envs_[m].step(actions.subspan(m * n, n), reward.subspan(m * n, n), dead.subspan(m * n, n),
                    all_dead, cut);
      done[m] = all_dead || cut;
      truncated[m] = cut && !all_dead;
      if (done[m] && autoreset_) envs_[m].reset(base_seed_ + m + episodes_[m]++ * m_count);
      envs_[m].observe(obs.subspan(m * n * d, n * d));
    }
  });
}

void VectorEnv::observe(std::span<float> obs) const {
  const std::size_t n = robot_count() * observation_size();
  if (obs.size() != envs_.size() * n) throw std::invalid_argument("observe: wrong buffer size");
  for (std::size_t m = 0; m < envs_.size(); ++m) envs_[m].observe(obs.subspan(m * n, n));
}

std::int64_t VectorEnv::ignored_actions() const {
  std::int64_t total = 0;
  for (const ForagingEnv& e : envs_) total += e.ignored_actions();
  return total;
}

}  // namespace endure
