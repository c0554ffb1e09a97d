// libFuzzer target: Storm's DRN. A model read is written back and read again: the same counts.
#include "fuzz_common.hpp"

#include <carepath/mdp/explicit_io.hpp>

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  fuzz::expecting_input_errors([&] {
    const mdp::Model m = mdp::read_drn(fuzz::as_file({reinterpret_cast<const char*>(data), size}, ".drn"));
    std::ostringstream out;
    mdp::write_drn(out, m);  // may refuse a name (ModelError), never write what cannot be read
    const mdp::Model back = mdp::read_drn(fuzz::as_file(out.str(), ".back.drn"));
    if (back.state_count() != m.state_count() || back.transition_count() != m.transition_count() ||
        back.choice_count() != m.choice_count() || back.label_names().size() < m.label_names().size())
      __builtin_trap();
  });
  return 0;
}
