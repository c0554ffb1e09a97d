// libFuzzer target: PRISM-language models, parsed and (up to 2,000 states, one thread) built.
#include "fuzz_common.hpp"

#include <carepath/mdp/prism_language.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  fuzz::expecting_input_errors([&] {
    const auto source = mdp::prism::ModelSource::parse({reinterpret_cast<const char*>(data), size}, "fuzz.prism");
    if (!source.undefined_constants().empty()) return;
    mdp::prism::BuildOptions o;
    o.max_states = 2000;
    o.threads = 1;
    (void)mdp::prism::build(source, {}, o);
  });
  return 0;
}
