// PRISM's own command line over carepath's engine (`carepath prism ARGS...`, `carepath-prism ARGS...`):
// PRISM's usual switches, PRISM-style log lines and `Result: ...` lines, so that scripts written against
// PRISM (the seed's Prism.py reads the token after "Result:") run unchanged. docs/cli.md lists which
// switches are honoured, mapped or ignored.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace carepath::cli {

/// Runs one PRISM-style invocation (args without the program name). Returns PRISM's exit code: 0, or 1
/// after printing "Error: ..." on `out` (PRISM prints its errors there too).
int run_prism_command(const std::vector<std::string>& args, std::FILE* out);

}  // namespace carepath::cli
