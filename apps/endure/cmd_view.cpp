#include "cmd_view.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/replay_html.hpp"

namespace endure::cli {

namespace {

struct ViewOptions {
  std::string recording;
  std::string out;
};

int view(const ViewOptions& o) {
  const std::string out =
      o.out.empty() ? std::filesystem::path(o.recording).replace_extension(".html").string()
                    : o.out;
  refuse_outputs_over_inputs({{"recording", o.recording}}, {{"--out", out}});
  // Frame by frame: the decoded recording is never held whole (docs/reliability.md).
  const ReplayPageSize size = write_replay_html_file(o.recording, out);
  std::cerr << "endure view: wrote " << out << " (" << size.frames << " frames, " << size.robots
            << " robots)\n";
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Write a self-contained HTML page that replays a recording (endure run --record)");
  cmd->add_option("recording", options->recording, "Recording file")->required();
  cmd->add_option("-o,--out", options->out,
                  "Output HTML file (default: the recording's name .html)");
  cmd->callback([options, &exit_code] { exit_code = guarded([&] { return view(*options); }); });
}

}  // namespace endure::cli
