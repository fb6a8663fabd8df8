#include "endure/experiments/runner.hpp"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"

namespace endure {

Scenario make_run_scenario(const ScenarioDef& base, const RunSpec& spec, const std::string& file) {
  ScenarioDef def = base;
  apply_overrides(def, spec.overrides);
  // Seed and length go into the def too, so scenario_hash is the one `endure run` reports.
  def.seed = spec.seed;
  def.iterations = spec.iterations;
  return make_scenario(std::move(def), file);
}

unsigned resolve_jobs(unsigned jobs) {
  if (jobs > 0) return jobs;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

std::vector<RunRecord> run_all(const ScenarioDef& base, const std::vector<RunSpec>& specs,
                               unsigned jobs, const RunDone& on_done) {
  std::vector<RunRecord> records(specs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex mutex;

  auto worker = [&] {
    for (;;) {
      if (failed.load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= specs.size()) return;
      try {
        const Scenario scenario = make_run_scenario(base, specs[k]);
        RunRequest request;
        request.seed = specs[k].seed;
        request.iterations = specs[k].iterations;
        RunRecord record{specs[k], run_simulation(scenario, request)};
        // Slot k belongs to this thread alone; only the callback needs the lock.
        records[k] = std::move(record);
        if (on_done) {
          const std::lock_guard lock(mutex);
          on_done(records[k]);
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed.store(true);
        return;
      }
    }
  };

  const unsigned n = std::min<unsigned>(
      resolve_jobs(jobs), static_cast<unsigned>(std::max<std::size_t>(specs.size(), 1)));
  std::vector<std::thread> pool;
  pool.reserve(n);
  for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return records;
}

}  // namespace endure
