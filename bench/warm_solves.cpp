// carepath-warm-solves: one query on a corpus model solved several times by one Solver, each solve timed
// (precomputation, solve, sweeps): the first pays for fresh memory, the rest show the solver's own cost
// (docs/benchmarks.md, "Issue 24, second round").
#include <carepath/mdp/solver.hpp>

#include "corpus_case.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

using namespace carepath::mdp;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(
        stderr,
        "usage: carepath-warm-solves EXPORT_DIR PROPS LABEL min|max [--avoid LABEL] [--reward] [--exact] [--sound] "
        "[--threads N] [--repeat N]\n"
        "  P{min,max} of [!AVOID U] LABEL, or with --reward R{min,max} of F LABEL (the model's first reward\n"
        "  structure); e.g. ../shared/reference/benchmarks/zeroconf_N1000_K6 .../zeroconf_N1000_K6.props "
        "bm_used min\n");
    return 2;
  }
  try {
    const carepath::bench::CorpusCase corpus = carepath::bench::read_corpus_case(argv[1], argv[2], argv[3]);
    const std::string objective_name = argv[4];
    if (objective_name != "min" && objective_name != "max") throw std::runtime_error("objective: min or max");
    const Objective objective = objective_name == "max" ? Objective::kMaximize : Objective::kMinimize;
    const BitSet* avoid = nullptr;
    bool reward = false;
    int repeat = 5;
    SolverOptions options;
    // An option's count: digits only, from `least` to `most`.
    auto count_of = [](const std::string& option, const std::string& text, int least, int most) {
      const bool digits =
          !text.empty() && text.size() <= 6 && text.find_first_not_of("0123456789") == std::string::npos;
      const int value = digits ? std::stoi(text) : -1;
      if (value < least || value > most)
        throw std::runtime_error(option + ": \"" + text + "\" is not a count from " + std::to_string(least) + " to " +
                                 std::to_string(most));
      return value;
    };
    for (int i = 5; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--avoid" && i + 1 < argc) {
        avoid = corpus.model.label(argv[++i]);
        if (avoid == nullptr) throw std::runtime_error(std::string("--avoid: no label \"") + argv[i] + "\"");
      } else if (arg == "--reward") {
        reward = true;
      } else if (arg == "--exact") {
        options.method = carepath::mdp::Method::kExact;
      } else if (arg == "--sound") {
        options.sound = true;
      } else if (arg == "--threads" && i + 1 < argc) {
        options.threads = static_cast<unsigned>(count_of(arg, argv[++i], 0, 999));
      } else if (arg == "--repeat" && i + 1 < argc) {
        repeat = count_of(arg, argv[++i], 1, 999999);
      } else {
        throw std::runtime_error("unknown option " + arg);
      }
    }
    if (reward && corpus.model.rewards().empty()) throw std::runtime_error("--reward: the model has no rewards");
    Solver solver;
    Result result;
    for (int rep = 0; rep < repeat; ++rep) {
      const auto start = std::chrono::steady_clock::now();
      if (reward)
        solver.total_reward(corpus.model, corpus.model.rewards()[0], corpus.target, objective, options, result);
      else
        solver.reachability(corpus.model, avoid, corpus.target, objective, options, result);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("solve %d: %.4f s (precompute %.4f, solve %.4f, sweeps %.4f), %llu iterations, value %.12g\n", rep,
                  seconds, result.precompute_seconds, result.solve_seconds, result.sweep_seconds,
                  static_cast<unsigned long long>(result.iterations), result.value);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carepath-warm-solves: %s\n", e.what());
    return 1;
  }
  return 0;
}
