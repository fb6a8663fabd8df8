#include "cmd_policies.hpp"

#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "endure/policy/policy.hpp"

namespace endure::cli {

void add_policies_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("policies", "List the policies and the keys each reads");
  cmd->callback([&exit_code] {
    exit_code = guarded([] {
      for (const PolicyInfo& p : policy_table()) {
        std::cout << fmt::format("{} ({}): {}\n", p.name, to_string(p.kind), p.description);
        std::string keys;
        for (const std::string& key : p.parameter_keys) keys += (keys.empty() ? "" : ", ") + key;
        std::cout << fmt::format("    reads {}\n", keys.empty() ? "no policy keys" : keys);
      }
      return 0;
    });
  });
}

}  // namespace endure::cli
