// Exact rational model checking (PRISM's explicit engine with -exact; Storm's sparse exact solver): the
// graph precomputation of the floating-point solver (Prob0/Prob1 are properties of the graph), then policy
// iteration whose evaluations are dense Gaussian elimination in GMP rationals.
#include <carepath/mdp/exact.hpp>
#include <carepath/mdp/graph.hpp>

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>

namespace carepath::mdp {
namespace {

// The simplest rational strictly inside (lo, hi), 0 <= lo < hi, hi possibly infinite (no value): by the
// continued-fraction recursion, made iterative: x = a0 + 1/(a1 + 1/(...)).
mpq_class simplest_between(mpq_class lo, std::optional<mpq_class> hi) {
  std::vector<mpz_class> terms;
  for (int guard = 0; guard < 4096; ++guard) {
    mpz_class fl;
    mpz_fdiv_q(fl.get_mpz_t(), lo.get_num_mpz_t(), lo.get_den_mpz_t());
    const mpz_class next = fl + 1;
    if (!hi || mpq_class(next) < *hi) {
      terms.push_back(next);
      break;
    }
    // lo and hi share the integer part fl: recurse on 1/(hi - fl), 1/(lo - fl) (the latter infinite when lo
    // is that integer).
    terms.push_back(fl);
    const mpq_class new_lo = 1 / (*hi - fl);
    const mpq_class lo_frac = lo - fl;
    std::optional<mpq_class> new_hi;
    if (lo_frac != 0) new_hi = 1 / lo_frac;
    lo = new_lo;
    hi = new_hi;
  }
  mpq_class x(terms.back());
  for (std::size_t i = terms.size() - 1; i-- > 0;) x = mpq_class(terms[i]) + 1 / x;
  x.canonicalize();
  return x;
}

constexpr int kUlpWindow = 8;

mpq_class rational_of(double x) {
  if (x == 0.0) return 0;
  if (!std::isfinite(x)) throw ModelError("exact arithmetic: a probability or reward that is not finite");
  const bool negative = x < 0;
  const double a = std::abs(x);
  // A few units in the last place either side: what a probability computed in floating point (1-0.7 is
  // 0.30000000000000004) may have drifted from the fraction written (3/10).
  double below = a, above = a;
  for (int k = 0; k < kUlpWindow; ++k) {
    below = std::nextafter(below, 0.0);
    above = std::nextafter(above, std::numeric_limits<double>::infinity());
  }
  const mpq_class lo(below), hi(above);
  mpq_class r = simplest_between(lo, hi);
  return negative ? mpq_class(-r) : r;
}

ExactValue to_value(const mpq_class& q) {
  ExactValue v;
  v.text = q.get_den() == 1 ? q.get_num().get_str() : q.get_num().get_str() + "/" + q.get_den().get_str();
  v.approximate = q.get_d();
  return v;
}

ExactValue infinite_value() {
  ExactValue v;
  v.text = "Infinity";
  v.approximate = std::numeric_limits<double>::infinity();
  v.infinite = true;
  return v;
}

// A square system A y = b in rationals, solved by Gaussian elimination (rows as dense vectors).
struct RationalSystem {
  std::size_t n = 0;
  std::vector<mpq_class> a, b;
  void reset(std::size_t size) {
    n = size;
    a.assign(size * size, 0);
    b.assign(size, 0);
  }
  bool solve() {
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t pivot = k;
      while (pivot < n && a[pivot * n + k] == 0) ++pivot;
      if (pivot == n) return false;
      if (pivot != k) {
        for (std::size_t j = 0; j < n; ++j) std::swap(a[k * n + j], a[pivot * n + j]);
        std::swap(b[k], b[pivot]);
      }
      const mpq_class inverse = 1 / a[k * n + k];
      for (std::size_t i = k + 1; i < n; ++i) {
        if (a[i * n + k] == 0) continue;
        const mpq_class f = a[i * n + k] * inverse;
        for (std::size_t j = k; j < n; ++j) {
          if (a[k * n + j] != 0) a[i * n + j] -= f * a[k * n + j];
        }
        b[i] -= f * b[k];
      }
    }
    for (std::size_t k = n; k-- > 0;) {
      mpq_class sum = b[k];
      for (std::size_t j = k + 1; j < n; ++j) {
        if (a[k * n + j] != 0) sum -= a[k * n + j] * b[j];
      }
      b[k] = sum / a[k * n + k];
    }
    return true;
  }
};

// Marks, in `reach`, every state with a path to one already marked along `predecessors` (breadth first
// from `queue`, which holds the marked states to start from).
void backward_closure(const std::vector<std::vector<StateIndex>>& predecessors, std::deque<StateIndex>& queue,
                      std::vector<bool>& reach) {
  while (!queue.empty()) {
    const StateIndex t = queue.front();
    queue.pop_front();
    for (const StateIndex s : predecessors[t]) {
      if (!reach[s]) {
        reach[s] = true;
        queue.push_back(s);
      }
    }
  }
}

struct ExactModel {
  const Model& m;
  std::vector<mpq_class> probability;  // per transition

  explicit ExactModel(const Model& model) : m(model) {
    probability.reserve(m.values().size());
    for (const double p : m.values()) probability.push_back(rational_of(p));
    // Read as fractions, each distribution must still sum to 1 exactly.
    for (std::uint32_t c = 0; c < m.choice_count(); ++c) {
      mpq_class sum = 0;
      for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) sum += probability[j];
      if (sum != 1)
        throw ModelError("exact arithmetic: the probabilities of state " + std::to_string(m.state_of_choice(c)) +
                         " (choice " + std::to_string(c - m.group_start()[m.state_of_choice(c)]) +
                         "), read as fractions, sum to " + sum.get_str() + ", not 1");
    }
  }
};

// Policy iteration over the `unknown` states; `known` values fixed elsewhere. `reward` per choice (empty for
// probabilities); `allowed` the choices a policy may use (empty: all).
struct PolicyIteration {
  const ExactModel& em;
  const ExactOptions& options;
  Objective objective;
  const std::vector<mpq_class>* reward = nullptr;
  const std::vector<bool>* allowed = nullptr;
  std::vector<mpq_class>& x;  // every state's value (unknown states overwritten)
  ExactResult& result;

  mpq_class choice_value(std::uint32_t c) const {
    const Model& m = em.m;
    mpq_class sum = reward != nullptr ? (*reward)[c] : mpq_class(0);
    for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
      sum += em.probability[j] * x[m.columns()[j]];
    return sum;
  }

  // The unknown states that, under the policy, reach a known state of positive value (the rest are 0):
  // probabilities only (a policy of a reward query is proper).
  std::vector<bool> reaching(const std::vector<StateIndex>& unknown, const std::vector<std::uint32_t>& policy,
                             const std::vector<bool>& is_unknown) const {
    const Model& m = em.m;
    std::vector<bool> reach(m.state_count(), false);
    if (reward != nullptr) {
      for (const StateIndex s : unknown) reach[s] = true;
      return reach;
    }
    // Backward search over the policy's edges.
    std::vector<std::vector<StateIndex>> predecessors(m.state_count());
    std::deque<StateIndex> queue;
    for (const StateIndex s : unknown) {
      const std::uint32_t c = m.group_start()[s] + policy[s];
      for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) {
        const StateIndex t = m.columns()[j];
        if (is_unknown[t])
          predecessors[t].push_back(s);
        else if (x[t] > 0 && !reach[s]) {
          reach[s] = true;
          queue.push_back(s);
        }
      }
    }
    backward_closure(predecessors, queue, reach);
    return reach;
  }

  void evaluate(const std::vector<StateIndex>& unknown, const std::vector<std::uint32_t>& policy,
                const std::vector<bool>& is_unknown) {
    const Model& m = em.m;
    const std::vector<bool> reach = reaching(unknown, policy, is_unknown);
    std::vector<std::uint32_t> index(m.state_count(), static_cast<std::uint32_t>(-1));
    std::vector<StateIndex> solved;
    for (const StateIndex s : unknown) {
      if (reach[s]) {
        index[s] = static_cast<std::uint32_t>(solved.size());
        solved.push_back(s);
      } else {
        x[s] = 0;
      }
    }
    if (solved.size() > options.max_unknowns)
      throw ModelError("exact arithmetic: " + std::to_string(solved.size()) + " unknowns in one system, above the " +
                       std::to_string(options.max_unknowns) + " carepath eliminates exactly");
    RationalSystem system;
    system.reset(solved.size());
    const std::size_t n = solved.size();
    for (std::size_t i = 0; i < n; ++i) {
      const StateIndex s = solved[i];
      const std::uint32_t c = m.group_start()[s] + policy[s];
      system.a[i * n + i] += 1;
      if (reward != nullptr) system.b[i] += (*reward)[c];
      for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) {
        const StateIndex t = m.columns()[j];
        if (index[t] != static_cast<std::uint32_t>(-1))
          system.a[i * n + index[t]] -= em.probability[j];
        else if (!is_unknown[t])
          system.b[i] += em.probability[j] * x[t];
      }
    }
    if (!system.solve()) throw ModelError("exact arithmetic: a singular system (the policy does not end)");
    for (std::size_t i = 0; i < n; ++i) x[solved[i]] = system.b[i];
    ++result.linear_solves;
    result.largest_system = std::max(result.largest_system, n);
  }

  void run(const std::vector<StateIndex>& unknown, std::vector<std::uint32_t> policy) {
    const Model& m = em.m;
    std::vector<bool> is_unknown(m.state_count(), false);
    for (const StateIndex s : unknown) is_unknown[s] = true;
    for (std::uint64_t round = 0;; ++round) {
      evaluate(unknown, policy, is_unknown);
      bool changed = false;
      for (const StateIndex s : unknown) {
        const std::uint32_t first = m.group_start()[s];
        const std::uint32_t last = m.group_start()[s + 1];
        if (last - first == 1) continue;
        mpq_class best = choice_value(first + policy[s]);
        for (std::uint32_t c = first; c < last; ++c) {
          if (allowed != nullptr && !(*allowed)[c]) continue;
          const mpq_class v = choice_value(c);
          if (objective == Objective::kMaximize ? v > best : v < best) {
            best = v;
            policy[s] = c - first;
            changed = true;
          }
        }
      }
      if (!changed) break;
      ++result.policy_rounds;
      if (round > 100000) throw ModelError("exact arithmetic: policy iteration did not settle");
    }
  }
};

std::vector<std::uint32_t> starting_policy(const Model& m, const ExactOptions& options) {
  if (options.initial_policy.size() == m.state_count()) return options.initial_policy;
  return std::vector<std::uint32_t>(m.state_count(), 0);
}

}  // namespace

std::string simplest_fraction(double x) {
  return to_value(rational_of(x)).text;
}

ExactResult exact_reachability(const Model& m, const BitSet* avoid, const BitSet& target, Objective objective,
                               const ExactOptions& options) {
  const std::size_t n = m.state_count();
  GraphScratch g;
  BitSet zero, one;
  if (objective == Objective::kMaximize) {
    prob0a(m, avoid, target, zero, g);
    prob1e(m, avoid, target, one, g);
  } else {
    prob0e(m, avoid, target, zero, g);
    prob1a(m, avoid, target, zero, one, g);
  }
  ExactModel em(m);
  std::vector<mpq_class> x(n, 0);
  std::vector<StateIndex> unknown;
  for (StateIndex s = 0; s < n; ++s) {
    if (one.test(s))
      x[s] = 1;
    else if (!zero.test(s))
      unknown.push_back(s);
  }
  ExactResult result;
  std::vector<std::uint32_t> policy = starting_policy(m, options);
  // A policy's choice into a zero state is never better than staying with one that is not; start from one
  // whose choices each lead somewhere that is not surely 0, where there is one.
  PolicyIteration pi{em, options, objective, nullptr, nullptr, x, result};
  if (!unknown.empty()) pi.run(unknown, std::move(policy));
  result.values.reserve(n);
  for (const auto& v : x) result.values.push_back(to_value(v));
  return result;
}

namespace {

// Each choice's reward, from the structure as declared where known (exact sums of exact terms).
std::vector<mpq_class> choice_rewards(const ExactModel& em, const RewardStructure& reward) {
  const Model& m = em.m;
  std::vector<mpq_class> out(m.choice_count(), 0);
  const bool declared = !reward.state_reward.empty();
  for (StateIndex s = 0; s < m.state_count(); ++s) {
    for (std::uint32_t c = m.group_start()[s]; c < m.group_start()[s + 1]; ++c) {
      if (!declared) {
        out[c] = rational_of(reward.choice_reward[c]);
        continue;
      }
      mpq_class r = rational_of(reward.state_reward[s]);
      if (reward.transition_reward.size() == m.choice_count()) {
        r += rational_of(reward.transition_reward[c]);  // an MDP's: one per choice
      } else if (!reward.transition_reward.empty()) {
        for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
          r += em.probability[j] * rational_of(reward.transition_reward[j]);
      }
      out[c] = r;
    }
  }
  return out;
}

// The attractor of the target over the allowed choices: each unknown state takes a choice that leads one
// step closer (a proper policy: the target is reached with probability 1).
std::vector<std::uint32_t> attractor_policy(const Model& m, const BitSet& target,
                                            const std::vector<StateIndex>& unknown, const std::vector<bool>& allowed) {
  std::vector<bool> assigned(m.state_count(), false);
  target.for_each([&](std::size_t s) { assigned[s] = true; });
  std::vector<std::uint32_t> policy(m.state_count(), 0);
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<std::pair<StateIndex, std::uint32_t>> layer;
    for (const StateIndex s : unknown) {
      if (assigned[s]) continue;
      for (std::uint32_t c = m.group_start()[s]; c < m.group_start()[s + 1]; ++c) {
        if (!allowed[c]) continue;
        bool closer = false;
        for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
          closer = closer || assigned[m.columns()[j]];
        if (closer) {
          layer.emplace_back(s, c - m.group_start()[s]);
          break;
        }
      }
    }
    for (const auto& [s, c] : layer) {
      assigned[s] = true;
      policy[s] = c;
      progress = true;
    }
  }
  return policy;
}

// Whether every unknown state reaches the target under the policy (using allowed choices only).
bool is_proper(const Model& m, const BitSet& target, const std::vector<StateIndex>& unknown,
               const std::vector<std::uint32_t>& policy, const std::vector<bool>& allowed) {
  if (policy.size() != m.state_count()) return false;
  std::vector<std::vector<StateIndex>> predecessors(m.state_count());
  for (const StateIndex s : unknown) {
    const std::uint32_t c = m.group_start()[s] + policy[s];
    if (!allowed[c]) return false;
    for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) predecessors[m.columns()[j]].push_back(s);
  }
  std::vector<bool> reach(m.state_count(), false);
  std::deque<StateIndex> queue;
  target.for_each([&](std::size_t s) {
    reach[s] = true;
    queue.push_back(static_cast<StateIndex>(s));
  });
  backward_closure(predecessors, queue, reach);
  return std::all_of(unknown.begin(), unknown.end(), [&](StateIndex s) { return reach[s]; });
}

}  // namespace

ExactResult exact_total_reward(const Model& m, const RewardStructure& reward, const BitSet& target, Objective objective,
                               const ExactOptions& options) {
  const std::size_t n = m.state_count();
  GraphScratch g;
  // Finite where the target is reached almost surely: by some policy (min), by every policy (max).
  BitSet finite;
  if (objective == Objective::kMinimize) {
    prob1e(m, nullptr, target, finite, g);
  } else {
    BitSet zero;
    prob0e(m, nullptr, target, zero, g);
    prob1a(m, nullptr, target, zero, finite, g);
  }
  ExactModel em(m);
  std::vector<mpq_class> reward_of = choice_rewards(em, reward);
  // A policy of Rmin may only use choices that stay where the target is surely reachable.
  std::vector<bool> allowed(m.choice_count(), true);
  for (std::uint32_t c = 0; c < m.choice_count(); ++c) {
    for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) {
      if (!finite.test(m.columns()[j])) allowed[c] = false;
    }
  }
  std::vector<mpq_class> x(n, 0);
  std::vector<StateIndex> unknown;
  for (StateIndex s = 0; s < n; ++s) {
    if (finite.test(s) && !target.test(s)) unknown.push_back(s);
  }
  ExactResult result;
  if (!unknown.empty()) {
    // The given policy if it is proper, else the attractor's.
    std::vector<std::uint32_t> policy = options.initial_policy;
    if (!is_proper(m, target, unknown, policy, allowed)) policy = attractor_policy(m, target, unknown, allowed);
    PolicyIteration pi{em, options, objective, &reward_of, objective == Objective::kMinimize ? &allowed : nullptr,
                       x,  result};
    pi.run(unknown, std::move(policy));
  }
  result.values.reserve(n);
  for (StateIndex s = 0; s < n; ++s) result.values.push_back(finite.test(s) ? to_value(x[s]) : infinite_value());
  return result;
}

}  // namespace carepath::mdp
