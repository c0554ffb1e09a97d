// carepath-prism: PRISM's command line over carepath's engine, for scripts written against PRISM (point them
// at this executable instead of `prism`). The same as `carepath prism ARGS...`.
#include "prism_cli.hpp"

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return carepath::cli::run_prism_command(args, stdout);
}
