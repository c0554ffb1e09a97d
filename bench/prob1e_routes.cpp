// carepath-prob1e-routes: Prob1E (Pmax = 1) on a corpus model by the decremental nested fixpoint, by plain
// rounds, and the maximal-end-component decomposition the MEC route would start from (docs/semantics.md).
#include <carepath/mdp/analysis.hpp>
#include <carepath/mdp/graph.hpp>

#include "corpus_case.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>

using namespace carepath::mdp;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr,
                 "usage: carepath-prob1e-routes EXPORT_DIR PROPS LABEL [REPETITIONS]\n"
                 "  e.g. ../shared/reference/benchmarks/zeroconf_N1000_K6 .../zeroconf_N1000_K6.props bm_used\n");
    return 2;
  }
  try {
    const carepath::bench::CorpusCase corpus = carepath::bench::read_corpus_case(argv[1], argv[2], argv[3]);
    const Model& m = corpus.model;
    const BitSet& target = corpus.target;
    const int repetitions = argc == 5 ? std::stoi(argv[4]) : 3;
    std::printf("%zu states, %zu choices, %zu transitions; target %zu states\n", m.state_count(), m.choice_count(),
                m.transition_count(), target.count());
    for (int rep = 0; rep < repetitions; ++rep) {
      GraphScratch decremental, rounds;
      rounds.decremental_prob1e_from = std::numeric_limits<std::size_t>::max();
      BitSet zero, one, one_by_rounds;
      auto t0 = Clock::now();
      prob0a(m, nullptr, target, zero, decremental);
      const double prob0a_s = seconds_since(t0);
      t0 = Clock::now();
      prob1e(m, nullptr, target, one, decremental);
      const double decremental_s = seconds_since(t0);
      t0 = Clock::now();
      prob1e(m, nullptr, target, one_by_rounds, rounds);
      const double rounds_s = seconds_since(t0);
      // The MEC route's first step: the end components of the states outside the target and Prob0A.
      std::vector<bool> allowed(m.choice_count(), false);
      const auto gs = m.group_start();
      for (std::size_t s = 0; s < m.state_count(); ++s) {
        if (target.test(s) || zero.test(s)) continue;
        for (auto c = gs[s]; c < gs[s + 1]; ++c) allowed[c] = true;
      }
      t0 = Clock::now();
      const std::vector<EndComponent> mecs = maximal_end_components(m, allowed);
      const double mec_s = seconds_since(t0);
      std::size_t in_mecs = 0;
      for (const EndComponent& e : mecs) in_mecs += e.states.size();
      std::printf(
          "prob0a %zu states %.4f s | prob1e decremental %zu states %.4f s | plain rounds %zu states %.4f s%s | "
          "MEC decomposition %zu MECs (%zu states) %.4f s\n",
          zero.count(), prob0a_s, one.count(), decremental_s, one_by_rounds.count(), rounds_s,
          one == one_by_rounds ? "" : " (DIFFERENT SETS)", mecs.size(), in_mecs, mec_s);
      if (one != one_by_rounds) return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carepath-prob1e-routes: %s\n", e.what());
    return 1;
  }
  return 0;
}
