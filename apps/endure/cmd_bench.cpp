#include "cmd_bench.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "endure/experiments/bench.hpp"
#include "endure/policy/policy.hpp"

namespace endure::cli {

namespace {

struct BenchOptions {
  std::vector<std::int64_t> robots;  ///< empty: default_bench_robot_counts()
  std::vector<std::string> policies{"greedy"};
  std::vector<std::string> set;
  double seconds = 1.0;
  std::int64_t repeat = 1;
  std::uint64_t seed = 1;
  bool json = false;
  bool in_process = false;
};

// Runs one measurement in a forked child, so the peak resident set is this scene's only, and
// reads the result back through a pipe (a plain struct: same binary on both ends).
BenchResult measure_in_child(const BenchRequest& request) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("bench: pipe() failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("bench: fork() failed");
  if (pid == 0) {
    close(fds[0]);
    int code = 0;
    try {
      const BenchResult r = run_bench(request);
      code = write(fds[1], &r, sizeof r) == static_cast<ssize_t>(sizeof r) ? 0 : 1;
    } catch (const std::exception& e) {
      std::cerr << "endure bench: " << e.what() << "\n";
      code = 1;
    }
    close(fds[1]);
    _exit(code);
  }
  close(fds[1]);
  BenchResult r;
  const ssize_t got = read(fds[0], &r, sizeof r);
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (got != static_cast<ssize_t>(sizeof r) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(
        fmt::format("bench: the measurement at {} robots failed", request.robots));
  return r;
}

void print_table(const BenchOptions& o, const std::string& policy,
                 const std::vector<BenchSummary>& rows, std::ostream& out) {
  out << fmt::format("endure bench: policy {}, scaled paper scene (paper density), barrier on",
                     policy);
  for (const std::string& s : o.set) out << ", " << s;
  out << "\n";
  if (o.repeat > 1)
    out << fmt::format(
        "(CPU time of one thread; each run a fresh process; median of {} interleaved runs)\n",
        o.repeat);
  else
    out << "(CPU time of one thread; each row a fresh process)\n";
  out << fmt::format("{:>7} {:>10} {:>14} {:>15} {:>12} {:>9}", "robots", "iterations",
                     "us/iteration", "robot-steps/s", "x real time", "peak MB");
  out << (o.repeat > 1 ? fmt::format(" {:>21}\n", "us/iteration range") : "\n");
  std::vector<BenchResult> medians;
  for (const BenchSummary& s : rows) {
    const BenchResult& r = s.median;
    out << fmt::format("{:>7} {:>10} {:>14.1f} {:>15.0f} {:>12.1f} {:>9.1f}", r.robots,
                       r.iterations, r.us_per_iteration, r.robot_steps_per_s, r.real_time_factor,
                       r.peak_memory_mb);
    out << (o.repeat > 1 ? fmt::format(" {:>10.1f} - {:<8.1f}\n", s.us_per_iteration_min,
                                       s.us_per_iteration_max)
                         : "\n");
    medians.push_back(r);
  }
  if (medians.size() >= 2 && medians.back().robots >= 1000)
    out << fmt::format("scaling exponent (us/iteration ~ N^k, N >= 100): k = {:.3f}\n",
                       scaling_exponent(medians, 100, medians.back().robots));
}

// Several policies side by side: us per iteration per robot count, and each policy's ratio to
// the first (greedy when `--policy all`).
void print_side_by_side(const BenchOptions& o, const std::vector<std::vector<BenchSummary>>& rows,
                        std::ostream& out) {
  out << "endure bench: scaled paper scene (paper density), barrier on";
  for (const std::string& s : o.set) out << ", " << s;
  out << fmt::format("\n(CPU us per iteration, {}; ratio to {})\n",
                     o.repeat > 1 ? fmt::format("median of {} interleaved runs", o.repeat)
                                  : std::string("one run each"),
                     o.policies.front());
  out << fmt::format("{:>7}", "robots");
  for (const std::string& p : o.policies) out << fmt::format(" {:>22}", p);
  out << "\n";
  for (std::size_t n = 0; n < rows.front().size(); ++n) {
    out << fmt::format("{:>7}", rows.front()[n].median.robots);
    const double base = rows.front()[n].median.us_per_iteration;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const double us = rows[k][n].median.us_per_iteration;
      out << (k == 0 ? fmt::format(" {:>22.1f}", us)
                     : fmt::format(" {:>13.1f} (x {:>5.2f})", us, base > 0.0 ? us / base : 0.0));
    }
    out << "\n";
  }
}

nlohmann::json summary_json(const std::string& policy, const BenchSummary& s) {
  const BenchResult& r = s.median;
  return {{"policy", policy},
          {"robots", r.robots},
          {"iterations", r.iterations},
          {"us_per_iteration", r.us_per_iteration},
          {"robot_steps_per_s", r.robot_steps_per_s},
          {"real_time_factor", r.real_time_factor},
          {"peak_memory_mb", r.peak_memory_mb},
          {"repeats", s.repeats},
          {"us_per_iteration_min", s.us_per_iteration_min},
          {"us_per_iteration_max", s.us_per_iteration_max}};
}

int run(BenchOptions o) {
  if (o.policies.size() == 1 && o.policies.front() == "all") {
    // The baseline first: every other policy's ratio is to greedy.
    o.policies = {"greedy"};
    for (const std::string& name : policy_names())
      if (name != "greedy") o.policies.push_back(name);
  }
  const std::vector<std::string> known = policy_names();
  for (const std::string& name : o.policies)
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError("", "--policy",
                       fmt::format("unknown policy \"{}\"; expected all or one of {}", name,
                                   fmt::join(known, ", ")));
  if (o.robots.empty())
    o.robots = o.policies.size() > 1 ? std::vector<std::int64_t>{5, 100, 1000}
                                     : default_bench_robot_counts();
  // requests[k][n]: policy k at robot count n.
  std::vector<std::vector<BenchRequest>> requests(o.policies.size());
  for (std::size_t k = 0; k < o.policies.size(); ++k)
    for (const std::int64_t n : o.robots) {
      BenchRequest request;
      request.robots = n;
      request.policy = o.policies[k];
      request.overrides = o.set;
      request.seed = o.seed;
      request.min_seconds = o.seconds;
      // Bad policies, --set keys or values are reported here, before anything runs (exit 2).
      bench_scenario(request, "--set");
      requests[k].push_back(request);
    }
  // Round by round over the policies and robot counts, so that the repeats of every cell see
  // the same drift of a shared machine.
  std::vector<std::vector<std::vector<BenchResult>>> runs(
      requests.size(), std::vector<std::vector<BenchResult>>(o.robots.size()));
  for (std::int64_t round = 0; round < o.repeat; ++round)
    for (std::size_t n = 0; n < o.robots.size(); ++n)
      for (std::size_t k = 0; k < requests.size(); ++k) {
        const BenchRequest& request = requests[k][n];
        runs[k][n].push_back(o.in_process ? run_bench(request) : measure_in_child(request));
        if (isatty(STDERR_FILENO))
          std::cerr << fmt::format("  {} at {} robots done\n", request.policy, request.robots);
      }
  std::vector<std::vector<BenchSummary>> rows(requests.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (std::vector<BenchResult>& r : runs[k]) rows[k].push_back(summarize_repeats(std::move(r)));
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < rows.size(); ++k)
      for (const BenchSummary& s : rows[k]) list.push_back(summary_json(o.policies[k], s));
    std::cout << list.dump(2) << "\n";
  } else if (rows.size() == 1) {
    print_table(o, o.policies.front(), rows.front(), std::cout);
  } else {
    print_side_by_side(o, rows, std::cout);
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the simulator on the paper scene scaled to N robots (barrier on)");
  cmd->add_option("--robots", options->robots,
                  "Robot counts to measure (default 5 ... 10000; 5, 100, 1000 for several "
                  "policies)")
      ->delimiter(',')
      ->check(whole_number_in(2, 100000));
  cmd->add_option("--policy", options->policies,
                  policy_option_help("Policy to run, a comma-separated list, or all (side by "
                                     "side, ratios to the first)"))
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--set", options->set, "Override a scenario key on the scene: key=value");
  cmd->add_option("--seconds", options->seconds, "Minimum timed seconds per robot count")
      ->check(real_number_in(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--repeat", options->repeat,
                  "Runs per robot count, interleaved; reports the median run and the range")
      ->check(whole_number_in(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "Seed of the scene's initial poses")
      ->check(whole_number_at_most(std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_flag("--json", options->json, "Print a JSON list, one object per robot count");
  cmd->add_flag("--in-process", options->in_process,
                "Measure in this process (peak memory is then cumulative)");
  cmd->callback([options, &exit_code] { exit_code = guarded([&] { return run(*options); }); });
}

}  // namespace endure::cli
