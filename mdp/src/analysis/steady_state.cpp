// Steady state of DTMCs and CTMCs (PRISM's explicit DTMCModelChecker/CTMCModelChecker.computeSteadyStateProbs
// and computeLongRunAvg...): bottom SCCs, a stationary distribution per BSCC, weighted by the probability of
// reaching it.
#include <carepath/mdp/analysis.hpp>

#include "../linear.hpp"
#include "../tarjan.hpp"

#include <algorithm>
#include <ranges>
#include <stdexcept>

namespace carepath::mdp {

std::vector<std::vector<StateIndex>> bottom_sccs(const Model& model) {
  const auto n = static_cast<std::uint32_t>(model.state_count());
  const auto groups = model.group_start();
  const auto rows = model.row_start();
  const auto columns = model.columns();
  detail::TarjanScratch t;
  detail::tarjan(
      n, columns.data(),
      [&](std::uint32_t v) {
        return std::pair{rows[groups[v]], rows[groups[v + 1]]};
      },
      [](std::uint32_t) { return true; }, detail::AllNodes{n}, t);
  std::vector<std::uint32_t> component(n);
  for (std::uint32_t k = 0; k + 1 < t.start.size(); ++k) {
    for (std::uint32_t j = t.start[k]; j < t.start[k + 1]; ++j) component[t.nodes[j]] = k;
  }
  std::vector<std::vector<StateIndex>> out;
  for (std::uint32_t k = 0; k + 1 < t.start.size(); ++k) {
    bool bottom = true;
    for (std::uint32_t j = t.start[k]; j < t.start[k + 1] && bottom; ++j) {
      const std::uint32_t v = t.nodes[j];
      for (std::uint32_t e = rows[groups[v]]; e < rows[groups[v + 1]]; ++e) {
        if (component[columns[e]] != k) {
          bottom = false;
          break;
        }
      }
    }
    if (!bottom) continue;
    std::vector<StateIndex> states(t.nodes.begin() + t.start[k], t.nodes.begin() + t.start[k + 1]);
    std::sort(states.begin(), states.end());
    out.push_back(std::move(states));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return out;
}

std::vector<EndComponent> maximal_end_components(const Model& model, const std::vector<bool>& allowed_choices) {
  const auto n = static_cast<std::uint32_t>(model.state_count());
  const auto groups = model.group_start();
  const auto rows = model.row_start();
  const auto columns = model.columns();
  std::vector<bool> allowed = allowed_choices.empty() ? std::vector<bool>(model.choice_count(), true) : allowed_choices;
  std::vector<std::uint32_t> component(n, 0);
  detail::TarjanScratch t;
  std::vector<std::uint32_t> start(n + 1), targets;
  for (;;) {
    // The graph of the allowed choices.
    targets.clear();
    for (std::uint32_t s = 0; s < n; ++s) {
      start[s] = static_cast<std::uint32_t>(targets.size());
      for (std::uint32_t c = groups[s]; c < groups[s + 1]; ++c) {
        if (!allowed[c]) continue;
        for (std::uint32_t j = rows[c]; j < rows[c + 1]; ++j) targets.push_back(columns[j]);
      }
    }
    start[n] = static_cast<std::uint32_t>(targets.size());
    detail::tarjan(
        n, targets.data(),
        [&](std::uint32_t v) {
          return std::pair{start[v], start[v + 1]};
        },
        [](std::uint32_t) { return true; }, detail::AllNodes{n}, t);
    for (std::uint32_t k = 0; k + 1 < t.start.size(); ++k) {
      for (std::uint32_t j = t.start[k]; j < t.start[k + 1]; ++j) component[t.nodes[j]] = k;
    }
    // A choice leaving its state's SCC is in no end component inside it.
    bool changed = false;
    for (std::uint32_t s = 0; s < n; ++s) {
      for (std::uint32_t c = groups[s]; c < groups[s + 1]; ++c) {
        if (!allowed[c]) continue;
        for (std::uint32_t j = rows[c]; j < rows[c + 1]; ++j) {
          if (component[columns[j]] != component[s]) {
            allowed[c] = false;
            changed = true;
            break;
          }
        }
      }
    }
    if (!changed) break;
  }
  std::vector<EndComponent> out;
  std::vector<std::int64_t> index_of(t.start.empty() ? 0 : t.start.size() - 1, -1);
  for (std::uint32_t s = 0; s < n; ++s) {
    for (std::uint32_t c = groups[s]; c < groups[s + 1]; ++c) {
      if (!allowed[c]) continue;
      const std::uint32_t k = component[s];
      if (index_of[k] < 0) {
        index_of[k] = static_cast<std::int64_t>(out.size());
        out.emplace_back();
      }
      auto& ec = out[static_cast<std::size_t>(index_of[k])];
      if (ec.states.empty() || ec.states.back() != s) ec.states.push_back(s);
      ec.choices.push_back(c);
    }
  }
  return out;
}

namespace {

// The weight of each transition: a CTMC's rate, a DTMC's probability (the stationary distribution of either
// is what the same balance equations give).
std::span<const double> weights(const Model& model) {
  return model.type() == ModelType::kCtmc && !model.rates().empty() ? model.rates() : model.values();
}

// GTH: eliminate states n-1 .. 1, each one's outflow redistributed over the rest; back-substitute.
std::vector<double> stationary_gth(const Model& model, std::span<const StateIndex> states,
                                   const std::vector<std::uint32_t>& local) {
  const std::size_t n = states.size();
  std::vector<double> a(n * n, 0.0);
  const auto groups = model.group_start();
  const auto rows = model.row_start();
  const auto columns = model.columns();
  const auto w = weights(model);
  for (std::size_t i = 0; i < n; ++i) {
    const StateIndex s = states[i];
    for (std::uint32_t e = rows[groups[s]]; e < rows[groups[s + 1]]; ++e) {
      const std::uint32_t j = local[columns[e]];
      if (j != i) a[i * n + j] += w[e];
    }
  }
  for (std::size_t k = n - 1; k >= 1; --k) {
    double out = 0.0;
    for (std::size_t j = 0; j < k; ++j) out += a[k * n + j];
    a[k * n + k] = out;
    if (out <= 0.0) throw ModelError("steady state: a BSCC state without transitions inside its BSCC");
    for (std::size_t i = 0; i < k; ++i) {
      const double f = a[i * n + k] / out;
      if (f == 0.0) continue;
      for (std::size_t j = 0; j < k; ++j) a[i * n + j] += f * a[k * n + j];
    }
  }
  std::vector<double> pi(n, 0.0);
  pi[0] = 1.0;
  double total = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    double in = 0.0;
    for (std::size_t i = 0; i < k; ++i) in += pi[i] * a[i * n + k];
    pi[k] = in / a[k * n + k];
    total += pi[k];
  }
  for (double& p : pi) p /= total;
  return pi;
}

// Above the dense limit: the balance equations pi Q = 0 transposed, one replaced by sum pi = 1, by KLU.
std::vector<double> stationary_sparse(const Model& model, std::span<const StateIndex> states,
                                      const std::vector<std::uint32_t>& local) {
  const auto n = static_cast<std::uint32_t>(states.size());
  const auto groups = model.group_start();
  const auto rows = model.row_start();
  const auto columns = model.columns();
  const auto w = weights(model);
  detail::LinearSystem system;
  system.clear(n);
  // Row j of Q^T: sum_i pi_i q_ij = 0; row 0 replaced by the normalisation.
  for (std::uint32_t i = 0; i < n; ++i) {
    const StateIndex s = states[i];
    double out = 0.0;
    for (std::uint32_t e = rows[groups[s]]; e < rows[groups[s + 1]]; ++e) {
      const std::uint32_t j = local[columns[e]];
      if (j == i) continue;
      out += w[e];
      if (j != 0) system.add(j, i, w[e]);
    }
    if (i != 0) system.add(i, i, -out);
    system.add(0, i, 1.0);
  }
  system.rhs[0] = 1.0;
  if (!detail::solve_linear(system)) throw ModelError("steady state: the BSCC's balance equations are singular");
  std::vector<double> pi(system.rhs.begin(), system.rhs.end());
  for (double& p : pi) p = std::max(p, 0.0);
  return pi;
}

}  // namespace

std::vector<double> stationary_distribution(const Model& model, std::span<const StateIndex> states) {
  if (states.size() == 1) return {1.0};
  std::vector<std::uint32_t> local(model.state_count(), static_cast<std::uint32_t>(-1));
  for (std::size_t i = 0; i < states.size(); ++i) local[states[i]] = static_cast<std::uint32_t>(i);
  return states.size() <= kStationaryDenseLimit ? stationary_gth(model, states, local)
                                                : stationary_sparse(model, states, local);
}

LongRunResult long_run_values(const Model& model, std::span<const double> per_state, const SolverOptions& options,
                              Solver& solver) {
  const std::size_t n = model.state_count();
  LongRunResult out;
  out.values.assign(n, 0.0);
  const auto bsccs = bottom_sccs(model);
  out.bsccs = bsccs.size();
  Result reach;
  for (const auto& b : bsccs) {
    const auto pi = stationary_distribution(model, b);
    double value = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) value += pi[i] * per_state[b[i]];
    if (value == 0.0) continue;
    BitSet target(n);
    for (const StateIndex s : b) target.set(s);
    if (bsccs.size() == 1 && b.size() == n) {
      for (double& v : out.values) v += value;
      continue;
    }
    solver.reachability(model, nullptr, target, Objective::kMaximize, options, reach);
    out.guarantee =
        weaker(out.guarantee, reach.guarantee == Guarantee::kSoundBounds ? Guarantee::kEstimate : reach.guarantee);
    out.iterations += reach.iterations;
    for (std::size_t s = 0; s < n; ++s) out.values[s] += value * reach.values[s];
  }
  return out;
}

}  // namespace carepath::mdp
