// A learning environment over the simulation: each step, one action per robot picks its task
// (carry on, fetch a treasure site, charge at a station); the world then runs as always (barrier,
// energy, arrivals). ForagingEnv is one world; VectorEnv steps M independent worlds across the
// cores. The Python package wraps both in the Gymnasium and PettingZoo shapes (docs/python.md).
#pragma once

#include <atomic>
#include <barrier>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "endure/scenario/scenario.hpp"
#include "endure/world/command.hpp"

namespace endure {

class Simulation;

struct EnvOptions {
  std::int64_t iterations_per_step = 1;  ///< simulator iterations per env step (0.033 s each)
  std::int64_t max_steps = 3000;         ///< steps before the episode is truncated
  double death_penalty = 10.0;           ///< subtracted from a robot's reward when it dies
};

/// Action a of a robot: 0 carry on; 1..S fetch treasure site a-1; S+1..S+K charge to 100% at
/// station a-1-S. A fetch while carrying, or any action of a dead robot, is ignored (counted).
struct ActionLayout {
  std::size_t sites = 0;
  std::size_t stations = 0;
  std::size_t count() const { return 1 + sites + stations; }
  /// The command of action `a`; throws std::out_of_range if a is not in [0, count()).
  Command command(std::int64_t a) const;
};

/// Observation of a robot, float32: x_m, y_m, cos(theta), sin(theta), energy (fraction of 100%),
/// carrying, fetching, charging, alive (0/1 each); then each treasure site's availability and
/// each station's busy flag (an occupant or a queue), so every robot sees the same world part.
inline constexpr std::size_t kOwnObservationSize = 9;

class ForagingEnv {
 public:
  ForagingEnv(Scenario scenario, EnvOptions options);
  ~ForagingEnv();
  ForagingEnv(ForagingEnv&&) noexcept;
  ForagingEnv& operator=(ForagingEnv&&) noexcept;

  /// A fresh world from `seed` (the same seed gives the same episode for the same actions).
  void reset(std::uint64_t seed);
  /// Applies `actions` (one per robot) and runs iterations_per_step iterations. Writes each
  /// robot's reward and termination to the spans (robot_count() each).
  void step(std::span<const std::int32_t> actions, std::span<float> reward,
            std::span<std::uint8_t> dead, bool& all_dead, bool& truncated);
  /// Writes robot_count() x observation_size() values, robot-major.
  void observe(std::span<float> out) const;

  std::size_t robot_count() const { return scenario_.robot_count(); }
  std::size_t observation_size() const;
  const ActionLayout& actions() const { return layout_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t ignored_actions() const { return ignored_actions_; }
  const Simulation& simulation() const { return *sim_; }

 private:
  Scenario scenario_;
  EnvOptions options_;
  ActionLayout layout_;
  std::unique_ptr<Simulation> sim_;
  std::vector<Command>* pending_ = nullptr;  // the external policy's commands for the next step
  std::int64_t steps_ = 0;
  std::int64_t ignored_actions_ = 0;
};

/// Threads kept for the life of a VectorEnv: run(work) calls work(k) on thread k = 0..n-1 (0 is
/// the caller) and returns when all are done. Kept threads keep their allocator caches warm,
/// which threads started per step do not.
class WorkerPool {
 public:
  explicit WorkerPool(unsigned threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }
  void run(const std::function<void(unsigned)>& work);

 private:
  std::barrier<> start_;
  std::barrier<> finish_;
  const std::function<void(unsigned)>* work_ = nullptr;
  std::atomic<bool> stop_{false};
  std::vector<std::jthread> workers_;
};

/// M independent worlds of one scenario. World m's k-th episode runs from seed
/// base_seed + m + k * M, so results do not depend on the number of threads. With `autoreset`, a
/// world whose episode ends (all dead or truncated) is reset within the same step and the
/// observation returned is its new episode's first; without, it is the last one of the ended
/// episode, and the world must be reset before it is stepped again.
class VectorEnv {
 public:
  VectorEnv(const Scenario& scenario, std::size_t num_envs, EnvOptions options,
            unsigned threads = 0, bool autoreset = true);

  void reset(std::uint64_t base_seed);
  /// actions: M x N; obs: M x N x D; reward: M x N; dead: M x N; done, truncated: M.
  void step(std::span<const std::int32_t> actions, std::span<float> obs, std::span<float> reward,
            std::span<std::uint8_t> dead, std::span<std::uint8_t> done,
            std::span<std::uint8_t> truncated);
  void observe(std::span<float> obs) const;

  std::size_t num_envs() const { return envs_.size(); }
  std::size_t robot_count() const { return envs_.front().robot_count(); }
  std::size_t observation_size() const { return envs_.front().observation_size(); }
  const ActionLayout& actions() const { return envs_.front().actions(); }
  unsigned threads() const { return pool_->size(); }
  std::int64_t ignored_actions() const;

 private:
  std::vector<ForagingEnv> envs_;
  std::vector<std::uint64_t> episodes_;  // episodes started per world
  std::uint64_t base_seed_ = 1;
  bool autoreset_ = true;
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace endure
