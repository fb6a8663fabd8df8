#include "figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace endure::cli {

#ifdef ENDURE_PYTHON_EXECUTABLE
int run_plotter(const std::vector<std::string>& args, bool quiet) {
  std::vector<std::string> command = {ENDURE_PYTHON_EXECUTABLE, "-m", "endure.plot"};
  command.insert(command.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : command) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string python_path;
  if (std::filesystem::is_directory(ENDURE_PYTHON_PACKAGE_ROOT)) {
    python_path = ENDURE_PYTHON_PACKAGE_ROOT;
    if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0')
      python_path += std::string(":") + old;
  }
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) {
    std::cerr << "endure: error: cannot start " << command[0] << ": " << std::strerror(errno)
              << "\n";
    return 1;
  }
  if (pid == 0) {
    if (!python_path.empty()) ::setenv("PYTHONPATH", python_path.c_str(), 1);
    if (quiet) ::dup2(STDERR_FILENO, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    std::cerr << "endure: error: cannot start " << command[0] << ": " << std::strerror(errno)
              << "\n";
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}
#else
int run_plotter(const std::vector<std::string>&, bool) {
  std::cerr << "endure: error: this endure was built without its Python package "
               "(ENDURE_BUILD_PYTHON=OFF), which draws the figures\n";
  return 1;
}
#endif

void draw_result_figures(const std::string& dir, const std::string& command) {
  const std::string plots = (std::filesystem::path(dir) / "plots").string();
  if (run_plotter({dir, "--out", plots}, true) != 0)
    std::cerr << "endure " << command << ": warning: the figures were not drawn (above); the "
              << "results are complete, and `endure plot " << dir << "` draws them later\n";
}

}  // namespace endure::cli
