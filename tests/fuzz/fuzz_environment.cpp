// libFuzzer target: york-env/1 environment files; one read is written back and read again.
#include "fuzz_common.hpp"

#include <carepath/core/environment_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  fuzz::expecting_input_errors([&] {
    const auto loaded = core::parse_environment(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    const auto again = core::parse_environment(core::environment_to_json(loaded.environment), "again.json");
    if (again.environment.node_count() != loaded.environment.node_count()) __builtin_trap();
  });
  return 0;
}
