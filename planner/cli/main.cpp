// carepath: the command-line tool, a thin layer over carepath::core, carepath::mdp and carepath::planner.
// Exit codes: 0 success, 1 bad input or failed command (one line on stderr), 2 usage error.
#include "commands.hpp"

#include <carepath/core/error.hpp>
#include <carepath/version.hpp>

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"carepath: plan and verify the paths of an assistive-care robot (native MDP verification)", "carepath"};
  app.set_version_flag("--version", std::string("carepath ") + carepath::kVersion);
  app.require_subcommand(0, 1);

  const std::vector<carepath::cli::Command> commands{
      carepath::cli::register_info(app),          carepath::cli::register_check(app),
      carepath::cli::register_plan(app),          carepath::cli::register_mission(app),
      carepath::cli::register_export(app),        carepath::cli::register_render(app),
      carepath::cli::register_simulate(app),      carepath::cli::register_merge(app),
      carepath::cli::register_compare(app),       carepath::cli::register_prism(app),
      carepath::cli::register_test(app),          carepath::cli::register_convert(app),
      carepath::cli::register_generate_home(app), carepath::cli::register_generate_missions(app),
  };

  auto command_names = [&app] {
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    return names;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    // A first word that names no command: say so, and list the commands.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      fmt::print(stderr, "carepath: error: unknown command '{}' (commands: {}; carepath --help)\n", argv[1],
                 command_names());
      return 2;
    }
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (app.get_subcommands().empty()) {
    // No command: the help, on stderr, and the usage error's exit status.
    fmt::print(stderr, "{}", app.help());
    return 2;
  }
  try {
    for (const auto& command : commands) {
      if (command.subcommand->parsed()) return command.run();
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "carepath: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
