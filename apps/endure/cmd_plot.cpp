#include "cmd_plot.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace endure::cli {

namespace {

struct PlotOptions {
  std::string dir;
  std::string out_dir;
  std::vector<std::string> metrics;
};

#ifdef ENDURE_PYTHON_EXECUTABLE
// Replaces this process with `python3 -m endure.plot ...`, the build tree's package first on
// PYTHONPATH (an installed package is found without it). Returns only if that fails.
int plot(const PlotOptions& o) {
  std::vector<std::string> args = {ENDURE_PYTHON_EXECUTABLE, "-m", "endure.plot", o.dir};
  if (!o.out_dir.empty()) args.insert(args.end(), {"--out", o.out_dir});
  for (const std::string& m : o.metrics) args.insert(args.end(), {"--metric", m});
  if (std::filesystem::is_directory(ENDURE_PYTHON_PACKAGE_ROOT)) {
    std::string path = ENDURE_PYTHON_PACKAGE_ROOT;
    if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0')
      path += std::string(":") + old;
    ::setenv("PYTHONPATH", path.c_str(), 1);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  std::cerr << "endure: error: cannot start " << args[0] << ": " << std::strerror(errno) << "\n";
  return 1;
}
#else
int plot(const PlotOptions&) {
  std::cerr << "endure: error: this endure was built without its Python package "
               "(ENDURE_BUILD_PYTHON=OFF), which `endure plot` draws with\n";
  return 1;
}
#endif

}  // namespace

void add_plot_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Figures (PNG, SVG) of a sweep or reproduce folder's runs.csv, with matplotlib");
  cmd->add_option("dir", options->dir, "Results folder with runs.csv")->required();
  cmd->add_option("--out", options->out_dir, "Where the figures go (default DIR/figures)");
  cmd->add_option("--metric", options->metrics, "A runs.csv metric to plot (repeatable)");
  cmd->callback([options, &exit_code] { exit_code = plot(*options); });
}

}  // namespace endure::cli
