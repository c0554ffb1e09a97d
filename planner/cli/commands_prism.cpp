// `carepath prism ARGS...`: PRISM's command line over carepath's engine (the same as carepath-prism).
#include "commands.hpp"
#include "prism_cli.hpp"

#include <memory>
#include <string>
#include <vector>

namespace carepath::cli {

Command register_prism(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "prism",
      "PRISM's command line: MODEL [PROPS] -pctl P -const ... -exportmodel F ... (also installed as carepath-prism)");
  sub->prefix_command();  // every argument after "prism" is PRISM's, passed through as given
  return {sub, [sub] { return run_prism_command(sub->remaining(), stdout); }};
}

}  // namespace carepath::cli
