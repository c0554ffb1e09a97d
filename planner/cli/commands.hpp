// The carepath CLI's subcommands: each registers itself on the CLI11 app and runs over the libraries.
// Errors reach main() as exceptions and are printed as one line on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace carepath::cli {

/// A registered subcommand and its action, run by main() when the subcommand was parsed.
struct Command {
  CLI::App* subcommand = nullptr;
  std::function<int()> run;
};

Command register_info(CLI::App& app);
Command register_check(CLI::App& app);
Command register_plan(CLI::App& app);
Command register_mission(CLI::App& app);
Command register_export(CLI::App& app);
Command register_render(CLI::App& app);
Command register_simulate(CLI::App& app);
Command register_merge(CLI::App& app);
Command register_compare(CLI::App& app);
Command register_generate_home(CLI::App& app);
Command register_generate_missions(CLI::App& app);
Command register_prism(CLI::App& app);
Command register_test(CLI::App& app);
Command register_convert(CLI::App& app);

}  // namespace carepath::cli
