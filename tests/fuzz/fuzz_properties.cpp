// libFuzzer target: the property parsers. The input is a property for the explicit checker (parsed,
// evaluated and checked on a small MDP) and, as a properties file, for the PRISM-language front end.
#include "fuzz_common.hpp"

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include <chrono>

namespace {

const carepath::mdp::Model& small_mdp() {
  static const carepath::mdp::Model model = [] {
    using namespace carepath::mdp;
    ModelBuilder b;
    for (StateIndex s = 0; s < 4; ++s) {
      b.add_state();
      b.add_choice("a");
      b.add_transition((s + 1) % 4, 0.5);
      b.add_transition(s, 0.5);
      b.add_choice("b");
      b.add_transition(3, 1.0);
    }
    Model m;
    b.finish_into(m);
    BitSet goal(4);
    goal.set(3);
    m.set_label("goal", goal);
    m.add_reward(RewardStructure{"r", std::vector<double>(m.choice_count(), 1.0)});
    return m;
  }();
  return model;
}

const char* kModel =
    "mdp\nconst int N = 3;\nmodule m\n  s : [0..N] init 0;\n  [a] s<N -> 0.5 : (s'=s+1) + 0.5 : true;\n"
    "  [b] true -> (s'=N);\nendmodule\nlabel \"goal\" = s=N;\nrewards \"r\" true : 1; endrewards\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace carepath;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A property may ask for 10^9 steps (C<=21*51*811*118*11 once did, for 15 s): each check stops at a
  // deadline, as `carepath check --timeout` does (a check cut short is a result, not a finding).
  const auto deadline = [] { return std::chrono::steady_clock::now() + std::chrono::milliseconds(500); };
  fuzz::expecting_input_errors([&] {
    const mdp::Property p = mdp::parse_property(text);
    mdp::Solver solver;
    mdp::SolverOptions o;
    o.sound = true;
    o.max_iterations = 10000;
    o.deadline = deadline();
    const mdp::Result r = mdp::check(small_mdp(), p, o, solver);
    if (!(r.lower <= r.upper)) __builtin_trap();
  });
  static const mdp::prism::ModelSource source = mdp::prism::ModelSource::parse(kModel, "fuzz.nm");
  static const mdp::prism::BuiltModel built = mdp::prism::build(source, {}, {});
  fuzz::expecting_input_errors([&] {
    const auto props = mdp::prism::PropertySource::parse(text, source, "fuzz.props");
    mdp::Solver solver;
    mdp::SolverOptions o;
    o.max_iterations = 10000;
    o.deadline = deadline();
    for (std::size_t i = 0; i < props.size(); ++i) {
      if (!props.refusal(i).empty() || !props.undefined_constants().empty()) continue;
      fuzz::expecting_input_errors([&] { (void)props.check(i, built, {}, o, solver); });
    }
  });
  return 0;
}
