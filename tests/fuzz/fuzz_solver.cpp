// libFuzzer target (structured): the bytes describe a small MDP built through ModelBuilder; reachability
// is solved by every method, and the engine's invariants are checked: values in [0, 1], lower <= value <=
// upper in sound mode, and the direct methods' values inside interval iteration's bounds.
#include "fuzz_common.hpp"
#include "fuzzed_mdp.hpp"

#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  using namespace carepath::mdp;
  fuzz::FuzzedMdp f;
  if (!fuzz::fuzzed_mdp(data, size, f)) return 0;
  const std::string violation = fuzz::solver_invariant_violation(f);
  if (!violation.empty()) {
    std::fprintf(stderr, "%s\n", violation.c_str());
    __builtin_trap();
  }
  return 0;
}
