// carepath-parallel-sweeps: whether two threads help Gauss–Seidel on a large model here (issue 24). Pmin of
// F LABEL on a corpus model: one thread's Gauss–Seidel against block-Jacobi over two fixed halves of the
// same order, run by one thread and by two (the same iterates either way: deterministic for any thread count).
#include <carepath/mdp/graph.hpp>

#include "corpus_case.hpp"

#include <algorithm>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

using namespace carepath::mdp;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The undecided states' equations in sweep order, self-loops divided out: x_i = min over the choices of i of
// b_c + sum p_j x_{target_j}.
struct System {
  std::size_t n = 0;
  std::vector<std::uint32_t> state_start, choice_start, target;
  std::vector<double> p, b;
};

System build_system(const Model& m, const BitSet& zero, const BitSet& one) {
  const std::size_t n_all = m.state_count();
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  const auto vals = m.values();
  const BackwardGraph& back = m.backward_graph();
  // Order: backward breadth-first from the states of value 1 (the exits first, as the solver's Pmin order).
  std::vector<std::uint32_t> order, local(n_all, UINT32_MAX);
  std::vector<char> seen(n_all, 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < n_all; ++s) {
    if (one.test(s)) {
      queue.push_back(s);
      seen[s] = 1;
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t t = queue[head];
    for (std::uint32_t i = back.start[t]; i < back.start[t + 1]; ++i) {
      const std::uint32_t s = back.sources[i];
      if (seen[s] || zero.test(s) || one.test(s)) continue;
      seen[s] = 1;
      queue.push_back(s);
      local[s] = static_cast<std::uint32_t>(order.size());
      order.push_back(s);
    }
  }
  System sys;
  sys.n = order.size();
  sys.state_start.push_back(0);
  sys.choice_start.push_back(0);
  for (const std::uint32_t s : order) {
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      double self = 0.0, constant = 0.0;
      const auto first = sys.target.size();
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        const std::uint32_t t = cols[j];
        if (t == s) {
          self += vals[j];
        } else if (one.test(t)) {
          constant += vals[j];
        } else if (local[t] != UINT32_MAX) {
          sys.target.push_back(local[t]);
          sys.p.push_back(vals[j]);
        }
      }
      const double rest = 1.0 - self;
      for (auto k = first; k < sys.p.size(); ++k) sys.p[k] /= rest;
      sys.b.push_back(rest > 0.0 ? constant / rest : 0.0);
      sys.choice_start.push_back(static_cast<std::uint32_t>(sys.target.size()));
    }
    sys.state_start.push_back(static_cast<std::uint32_t>(sys.b.size()));
  }
  return sys;
}

// One sweep of states [first, last): their own values read from x as updated, the others' from `others`.
// Returns whether every value moved by at most epsilon relatively.
bool sweep(const System& sys, std::vector<double>& x, const std::vector<double>& others, std::size_t first,
           std::size_t last, double epsilon) {
  bool converged = true;
  for (std::size_t i = first; i < last; ++i) {
    double best = 1.0;
    for (std::uint32_t c = sys.state_start[i]; c < sys.state_start[i + 1]; ++c) {
      double v = sys.b[c];
      for (std::uint32_t j = sys.choice_start[c]; j < sys.choice_start[c + 1]; ++j) {
        const std::uint32_t t = sys.target[j];
        v += sys.p[j] * (t >= first && t < last ? x[t] : others[t]);
      }
      best = std::min(best, v);
    }
    if (std::abs(best - x[i]) > epsilon * std::abs(best)) converged = false;
    x[i] = best;
  }
  return converged;
}

struct Outcome {
  std::uint64_t sweeps = 0;
  double seconds = 0.0, value = 0.0;
};

Outcome gauss_seidel(const System& sys, double epsilon) {
  std::vector<double> x(sys.n, 0.0);
  Outcome o;
  const auto t0 = Clock::now();
  for (bool done = false; !done;) {
    done = sweep(sys, x, x, 0, sys.n, epsilon);
    ++o.sweeps;
  }
  o.seconds = seconds_since(t0);
  o.value = sys.n == 0 ? 0.0 : *std::max_element(x.begin(), x.end());
  return o;
}

// Block-Jacobi over the two halves: each half Gauss–Seidel within itself, the other half's values from the
// sweep before. `threads` 1 or 2 computes the same iterates.
Outcome block_jacobi(const System& sys, double epsilon, int threads) {
  const std::size_t half = sys.n / 2;
  std::vector<double> x(sys.n, 0.0), previous(sys.n, 0.0);
  Outcome o;
  bool converged[2] = {false, false};
  const auto t0 = Clock::now();
  if (threads == 1) {
    for (;;) {
      converged[0] = sweep(sys, x, previous, 0, half, epsilon);
      converged[1] = sweep(sys, x, previous, half, sys.n, epsilon);
      ++o.sweeps;
      std::copy(x.begin(), x.end(), previous.begin());
      if (converged[0] && converged[1]) break;
    }
  } else {
    bool stop = false;
    auto decide = [&]() noexcept {
      ++o.sweeps;
      stop = converged[0] && converged[1];
    };
    std::barrier swept(2, decide);
    std::barrier copied(2);
    auto work = [&](int k) {
      const std::size_t first = k == 0 ? 0 : half, last = k == 0 ? half : sys.n;
      for (;;) {
        converged[k] = sweep(sys, x, previous, first, last, epsilon);
        swept.arrive_and_wait();  // both halves swept; decide() has said whether to stop
        std::copy(x.begin() + static_cast<std::ptrdiff_t>(first), x.begin() + static_cast<std::ptrdiff_t>(last),
                  previous.begin() + static_cast<std::ptrdiff_t>(first));
        if (stop) return;
        copied.arrive_and_wait();  // both copies made before the next sweep reads them
      }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
  }
  o.seconds = seconds_since(t0);
  o.value = sys.n == 0 ? 0.0 : *std::max_element(x.begin(), x.end());
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: carepath-parallel-sweeps EXPORT_DIR PROPS LABEL [REPETITIONS]\n");
    return 2;
  }
  try {
    const carepath::bench::CorpusCase corpus = carepath::bench::read_corpus_case(argv[1], argv[2], argv[3]);
    const Model& m = corpus.model;
    const BitSet* label = &corpus.target;
    GraphScratch g;
    BitSet zero, one;
    prob0e(m, nullptr, *label, zero, g);
    prob1a(m, nullptr, *label, zero, one, g);
    const System sys = build_system(m, zero, one);
    std::printf("Pmin=? [F \"%s\"]: %zu undecided states, %zu choices, %zu transitions among them\n", argv[3], sys.n,
                sys.b.size(), sys.target.size());
    const int repetitions = argc == 5 ? std::stoi(argv[4]) : 3;
    for (int rep = 0; rep < repetitions; ++rep) {
      const Outcome gs1 = gauss_seidel(sys, 1e-6);
      const Outcome bj1 = block_jacobi(sys, 1e-6, 1);
      const Outcome bj2 = block_jacobi(sys, 1e-6, 2);
      std::printf(
          "Gauss-Seidel 1 thread: %llu sweeps %.4f s | block-Jacobi 1 thread: %llu sweeps %.4f s | 2 threads: %llu "
          "sweeps %.4f s (%.2fx Gauss-Seidel) | max value %.6g %.6g %.6g\n",
          static_cast<unsigned long long>(gs1.sweeps), gs1.seconds, static_cast<unsigned long long>(bj1.sweeps),
          bj1.seconds, static_cast<unsigned long long>(bj2.sweeps), bj2.seconds, gs1.seconds / bj2.seconds, gs1.value,
          bj1.value, bj2.value);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carepath-parallel-sweeps: %s\n", e.what());
    return 1;
  }
  return 0;
}
