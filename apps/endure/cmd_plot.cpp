#include "cmd_plot.hpp"

#include <memory>
#include <string>
#include <vector>

#include "figures.hpp"

namespace endure::cli {

namespace {

struct PlotOptions {
  std::string dir;
  std::string out_dir;
  std::vector<std::string> metrics;
};

int plot(const PlotOptions& o) {
  std::vector<std::string> args = {o.dir};
  if (!o.out_dir.empty()) args.insert(args.end(), {"--out", o.out_dir});
  for (const std::string& m : o.metrics) args.insert(args.end(), {"--metric", m});
  return run_plotter(args);
}

}  // namespace

void add_plot_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand("plot",
                                     "Figures (PNG, SVG) of a sweep or reproduce folder, or a "
                                     "recording's battery, with matplotlib");
  cmd->add_option("path", options->dir, "Results folder with runs.csv, or a recording")->required();
  cmd->add_option("--out", options->out_dir,
                  "Where the figures go (default DIR/plots, or the recording's folder)");
  cmd->add_option("--metric", options->metrics, "A runs.csv metric to plot (repeatable)");
  cmd->callback([options, &exit_code] { exit_code = plot(*options); });
}

}  // namespace endure::cli
