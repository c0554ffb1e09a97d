// libFuzzer target: PRISM's explicit files. The input is a .tra, then (after a line "----") its .lab; both
// are read, and a model read is checked once (Pmax of its first label).
#include "fuzz_common.hpp"

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  const auto parts = fuzz::split_parts(data, size);  // (not a structured binding: the lambda captures it)
  const std::string_view tra = parts.first, lab = parts.second;
  fuzz::expecting_input_errors([&] {
    mdp::PrismExplicitFiles files;
    files.tra = fuzz::as_file(tra, ".tra");
    if (!lab.empty()) files.lab = fuzz::as_file(lab, ".lab");
    const mdp::Model m = mdp::read_prism_explicit(files);
    if (m.state_count() > 5000) return;
    mdp::Solver solver;
    mdp::SolverOptions o;
    o.sound = true;
    const mdp::Result r = mdp::check(m, mdp::parse_property("Pmax=? [F \"init\"]"), o, solver);
    if (!(r.lower <= r.upper) || r.lower < 0.0 || r.upper > 1.0 + 1e-9) __builtin_trap();
  });
  return 0;
}
