// Runs the endure binary (ENDURE_CLI, set by the test's CMake target) as a user does, for tests
// that check exit codes and output.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace endure::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// A shell command whose stderr it sends to `err_path`: its exit code, stdout and that stderr.
inline CliResult run_shell_command(const std::string& command, const std::string& err_path) {
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  r.err.assign(std::istreambuf_iterator<char>(err), {});
  return r;
}

/// `endure <args>`: its exit code, stdout and stderr.
inline CliResult run_cli(const std::string& args) {
  // One stderr file per process and call: ctest runs tests in parallel processes that share
  // TempDir(), and a shared name let one test read another's stderr.
  static int calls = 0;
  const std::string err_path = testing::TempDir() + "cli_stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(calls++) + ".txt";
  return run_shell_command(std::string(ENDURE_CLI) + " " + args + " 2>" + err_path, err_path);
}

}  // namespace endure::test
