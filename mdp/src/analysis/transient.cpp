// CTMC transient analysis by uniformisation (Jensen's method; PRISM's CTMCModelChecker with FoxGlynn): the
// uniformised DTMC P = I + Q/q stepped as often as the Poisson weights of q*t need, their sum weighting
// each step.
#include <carepath/mdp/analysis.hpp>

#include "../cancellation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace carepath::mdp {

namespace {

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

PoissonWeights poisson_weights(double lambda, double accuracy) {
  PoissonWeights w;
  if (!(lambda >= 0.0) || !std::isfinite(lambda)) throw std::invalid_argument("Poisson rate must be finite and >= 0");
  if (lambda > kMaxUniformisationSteps)
    throw std::invalid_argument("Poisson rate " + shown(lambda) + " is above the 1e12 carepath sums over");
  if (lambda == 0.0) {
    w.weights = {1.0};
    return w;
  }
  // From the mode outwards (Fox & Glynn 1988 start there too): the mode's weight from log-gamma, the rest by
  // the ratios lambda/(i+1) and i/lambda, each tail stopped once a geometric bound of it is below accuracy/2.
  const auto mode = static_cast<std::uint64_t>(std::floor(lambda));
  const double md = static_cast<double>(mode);
  const double at_mode = std::exp(-lambda + md * std::log(lambda) - std::lgamma(md + 1.0));
  std::vector<double> below, above;
  double wi = at_mode;
  std::uint64_t left = mode;
  while (left > 0) {
    const double ratio = static_cast<double>(left) / lambda;  // w[left-1] / w[left] <= 1, falling leftwards
    const double tail_bound = wi * ratio / (1.0 - std::min(ratio, 1.0 - 1e-16));
    if (tail_bound < accuracy / 2) break;
    wi *= ratio;
    --left;
    below.push_back(wi);
  }
  wi = at_mode;
  std::uint64_t right = mode;
  for (;;) {
    const double ratio = lambda / static_cast<double>(right + 1);
    if (ratio < 1.0) {
      const double tail_bound = wi * ratio / (1.0 - ratio);
      if (tail_bound < accuracy / 2) break;
    }
    wi *= ratio;
    ++right;
    above.push_back(wi);
    if (right - mode > 100'000'000) throw std::runtime_error("Poisson window too wide");
  }
  w.left = left;
  w.right = right;
  w.weights.reserve(below.size() + 1 + above.size());
  w.weights.assign(below.rbegin(), below.rend());
  w.weights.push_back(at_mode);
  w.weights.insert(w.weights.end(), above.begin(), above.end());
  double total = 0.0;
  for (const double x : w.weights) total += x;
  w.truncated = std::max(0.0, 1.0 - total) + 1e-15 * static_cast<double>(w.weights.size());
  return w;
}

namespace {

struct Uniformised {
  const Model& model;
  const BitSet* absorbing;
  double q = 0.0;
  std::span<const double> rates, exits;

  Uniformised(const Model& m, const BitSet* a) : model(m), absorbing(a), rates(m.rates()), exits(m.exit_rates()) {
    if (rates.empty()) throw ModelError("transient analysis needs a CTMC (a model with rates)");
    double largest = 0.0;
    for (std::size_t s = 0; s < m.state_count(); ++s) {
      if (absorbing == nullptr || !absorbing->test(s)) largest = std::max(largest, exits[s]);
    }
    q = largest > 0.0 ? 1.02 * largest : 1.0;
  }

  // y = P x, P the uniformised chain (absorbing states kept where they are).
  void step(const std::vector<double>& x, std::vector<double>& y) const {
    const auto groups = model.group_start();
    const auto rows = model.row_start();
    const auto columns = model.columns();
    for (std::size_t s = 0; s < model.state_count(); ++s) {
      if (absorbing != nullptr && absorbing->test(s)) {
        y[s] = x[s];
        continue;
      }
      double sum = (1.0 - exits[s] / q) * x[s];
      for (std::uint32_t e = rows[groups[s]]; e < rows[groups[s + 1]]; ++e) sum += rates[e] / q * x[columns[e]];
      y[s] = sum;
    }
  }
};

// A time bound that needs more than kMaxUniformisationSteps matrix-vector products, refused with q and t.
void check_step_count(double q, double time) {
  if (q * time <= kMaxUniformisationSteps) return;
  throw std::invalid_argument("the time bound " + shown(time) + " needs about q*t = " + shown(q * time) +
                              " uniformisation steps (q = " + shown(q) +
                              ", 1.02 x the largest exit rate): more than the 1e12 carepath takes on");
}

}  // namespace

TransientResult ctmc_transient(const Model& model, std::vector<double> x, double time, const BitSet* absorbing,
                               const SolverOptions& options, double accuracy) {
  if (!(time >= 0.0)) throw std::invalid_argument("a time bound must be >= 0");
  const Uniformised u(model, absorbing);
  check_step_count(u.q, time);
  const PoissonWeights w = poisson_weights(u.q * time, accuracy);
  const std::size_t n = model.state_count();
  TransientResult out;
  out.values.assign(n, 0.0);
  std::vector<double> y(n);
  double left_out = 0.0;  // the weights of the terms a cancelled sum never added
  for (std::uint64_t i = 0;; ++i) {
    if (i >= w.left) {
      const double weight = w.weights[i - w.left];
      for (std::size_t s = 0; s < n; ++s) out.values[s] += weight * x[s];
    }
    if (i == w.right) break;
    if (detail::past_deadline_or_cancelled(options)) {
      for (std::uint64_t j = std::max(i + 1, w.left); j <= w.right; ++j) left_out += w.weights[j - w.left];
      out.status = SolveStatus::kCancelled;
      break;
    }
    u.step(x, y);
    const bool steady = x == y;  // the chain has settled (in floating point): later terms all weigh this vector
    x.swap(y);
    ++out.iterations;
    if (steady) {
      double rest = 0.0;
      for (std::uint64_t j = std::max(i + 1, w.left); j <= w.right; ++j) rest += w.weights[j - w.left];
      for (std::size_t s = 0; s < n; ++s) out.values[s] += rest * x[s];
      break;
    }
  }
  double largest = 0.0;
  for (const double v : x) largest = std::max(largest, std::abs(v));
  out.error_bound = (w.truncated + left_out) * std::max(largest, 1.0);
  return out;
}

TransientResult ctmc_cumulative(const Model& model, std::span<const double> rate, double time,
                                const SolverOptions& options, double accuracy) {
  if (!(time >= 0.0)) throw std::invalid_argument("a time bound must be >= 0");
  const Uniformised u(model, nullptr);
  check_step_count(u.q, time);
  const PoissonWeights w = poisson_weights(u.q * time, accuracy);
  const std::size_t n = model.state_count();
  TransientResult out;
  out.values.assign(n, 0.0);
  std::vector<double> x(rate.begin(), rate.end()), y(n);
  // E[integral_0^t r(X_u) du] = sum_i (1/q) P(N_t > i) (P^i r), N_t ~ Poisson(q t).
  double cumulative = 0.0;
  double largest = 0.0;
  for (const double r : rate) largest = std::max(largest, std::abs(r));
  double left_out = 0.0;  // the factors of the terms a cancelled sum never added
  for (std::uint64_t i = 0;; ++i) {
    if (i >= w.left) cumulative += w.weights[i - w.left];
    const double factor = std::max(0.0, 1.0 - cumulative) / u.q;
    for (std::size_t s = 0; s < n; ++s) out.values[s] += factor * x[s];
    if (i == w.right) break;
    const bool cancelled = detail::past_deadline_or_cancelled(options);
    bool steady = false;
    if (!cancelled) {
      u.step(x, y);
      steady = x == y;
      x.swap(y);
      ++out.iterations;
    }
    if (!steady && !cancelled) continue;
    // The factors of the rest of the sum: settled, they weigh this vector (added without stepping);
    // cancelled, they are what the sum left out.
    double rest = 0.0;
    for (std::uint64_t j = i + 1; j <= w.right; ++j) {
      if (j >= w.left) cumulative += w.weights[j - w.left];
      rest += std::max(0.0, 1.0 - cumulative) / u.q;
    }
    if (cancelled) {
      left_out = rest;
      out.status = SolveStatus::kCancelled;
    } else {
      for (std::size_t s = 0; s < n; ++s) out.values[s] += rest * x[s];
    }
    break;
  }
  // Beyond the window, P(N_t > i) sums to at most the truncated mass times the mean's tail: bound it by
  // t * truncated * max rate.
  out.error_bound = (w.truncated * time + 1e-15 * static_cast<double>(w.weights.size()) / u.q + left_out) * largest;
  return out;
}

}  // namespace carepath::mdp
