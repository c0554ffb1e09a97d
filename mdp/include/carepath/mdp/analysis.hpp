// Numerical analyses beside reachability and total reward, over every state at once: step-bounded
// iteration (X, U<=k, U[k1,k2], C<=k, I=k), steady state by BSCCs, CTMC transient analysis by uniformisation
// with Poisson (Fox–Glynn) weights — the algorithms of PRISM's explicit engine (DTMCModelChecker,
// MDPModelChecker, CTMCModelChecker), generic: no PRISM language, no homes.
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace carepath::mdp {

/// How far a step-bounded, transient or iterative analysis went: the steps (matrix-vector products, or
/// sweeps) it took, and its status: kConverged when it ran to the end (every step asked for, or a fixpoint,
/// which every later step would repeat, or the stopping test), kIterationCap when max_iterations stopped
/// it, kCancelled when SolverOptions::cancel was raised or its deadline passed first (then the values are
/// those of the last step taken: an estimate). The analyses poll the flag and the clock before each step.
struct StepsTaken {
  std::uint64_t steps = 0;
  SolveStatus status = SolveStatus::kConverged;
};

/// x[s] <- opt over the choices of s of sum_t p(s,t) x[t], `steps` times, where states outside `keep` (when
/// given) get 0 and states in `one` (when given) get 1: from x = [psi] with keep = phi and one = psi, the
/// probabilities of phi U<=k psi; from any x with keep = phi alone, k steps that must stay in phi. On a
/// CTMC the steps are the embedded DTMC's. `objective` is ignored on a DTMC. Stops early at a fixpoint, and
/// when `options` cancel it.
StepsTaken bounded_steps(const Model& model, std::vector<double>& x, std::uint64_t steps, const BitSet* keep,
                         const BitSet* one, Objective objective, const SolverOptions& options);

/// One step's probability of reaching `target` (X target), per state.
[[nodiscard]] std::vector<double> next_probabilities(const Model& model, const BitSet& target, Objective objective);

/// Values per state after a number of steps, and how far the steps went.
struct StepResult {
  std::vector<double> values;
  StepsTaken taken;
};

/// Expected reward accumulated in the first k steps (R[C<=k]) per state: each step earns its choice's reward
/// (state reward plus the choice's expected transition reward). Cancelled: the reward of the steps taken.
[[nodiscard]] StepResult cumulative_reward(const Model& model, const RewardStructure& reward, std::uint64_t steps,
                                           Objective objective, const SolverOptions& options);
/// Maximal expected total reward by value iteration from 0 (the least fixed point, what it converges to
/// monotonically where no end component with a rewarding choice is reachable); states in `infinite` are
/// infinity. Stops when no value changes by more than epsilon (relative, or absolute) in a sweep: an
/// estimate; or at max_iterations (kIterationCap), or when cancelled.
struct IterationResult {
  std::vector<double> values;
  StepsTaken taken;
};
[[nodiscard]] IterationResult max_total_reward(const Model& model, const RewardStructure& reward,
                                               const BitSet& infinite, const SolverOptions& options);

/// Expected state reward at step k (R[I=k]) per state, from the state rewards (one per state).
[[nodiscard]] StepResult instantaneous_reward(const Model& model, std::span<const double> state_reward,
                                              std::uint64_t steps, Objective objective, const SolverOptions& options);

/// The bottom strongly connected components of a DTMC or CTMC, each a list of states (ascending).
[[nodiscard]] std::vector<std::vector<StateIndex>> bottom_sccs(const Model& model);

/// The maximal end components of an MDP using only the choices in `allowed` (all when empty): each a set of
/// states and the choices that stay inside it (de Alfaro's iterated SCC refinement; Baier & Katoen 10.6.3).
struct EndComponent {
  std::vector<StateIndex> states;      ///< ascending
  std::vector<std::uint32_t> choices;  ///< global choice indices, each staying within `states`
};
[[nodiscard]] std::vector<EndComponent> maximal_end_components(const Model& model,
                                                               const std::vector<bool>& allowed = {});

/// The stationary distribution of one BSCC (of a DTMC, or of a CTMC by its rates), in the order of `states`:
/// GTH state reduction (Grassmann, Taksar & Heyman 1985; only non-negative quantities, so full relative
/// accuracy) up to kStationaryDenseLimit states, a sparse LU solve above.
inline constexpr std::size_t kStationaryDenseLimit = 1500;
[[nodiscard]] std::vector<double> stationary_distribution(const Model& model, std::span<const StateIndex> states);

/// Long-run values of a DTMC or CTMC: each state's limit of the expected value of `per_state` (the
/// fraction of time in a set, with its indicator; the long-run average reward, with reward rates):
/// sum over the BSCCs B of P(reach B) * sum_{s in B} pi_B(s) per_state(s). Reachability by `solver`.
struct LongRunResult {
  std::vector<double> values;
  Guarantee guarantee = Guarantee::kDirect;
  std::uint64_t iterations = 0;
  std::size_t bsccs = 0;
};
[[nodiscard]] LongRunResult long_run_values(const Model& model, std::span<const double> per_state,
                                            const SolverOptions& options, Solver& solver);

/// Poisson probabilities e^-lambda lambda^i / i! for i in [left, right] (weights[i - left]): the window the
/// transient sums need, cut where each tail holds less than `accuracy`; `truncated` is the mass outside the
/// window (1 - the sum of the weights), the error bound of a uniformisation sum over values in [0, 1].
/// A rate above kMaxUniformisationSteps is refused (std::invalid_argument): its window alone would be
/// tens of millions of weights, and the sum 10^12 matrix-vector products.
inline constexpr double kMaxUniformisationSteps = 1e12;
struct PoissonWeights {
  std::uint64_t left = 0, right = 0;
  std::vector<double> weights;
  double truncated = 0.0;
};
[[nodiscard]] PoissonWeights poisson_weights(double lambda, double accuracy);

/// CTMC transient analysis by uniformisation (rate q = 1.02 x the largest exit rate, as PRISM): results with
/// the truncation error bound of the Poisson sum and the number of matrix-vector products. A time bound
/// needing more than kMaxUniformisationSteps products (q t above it) is refused (std::invalid_argument
/// naming q and t) rather than run for days; a cancelled sum (`options`) is cut at the steps taken, and its
/// error bound counts the weight left out.
struct TransientResult {
  std::vector<double> values;
  double error_bound = 0.0;
  std::uint64_t iterations = 0;
  SolveStatus status = SolveStatus::kConverged;
};
/// x(s) <- E_s[x(X_t)], where states in `absorbing` (when given) do not move: from x = [psi] with absorbing
/// = psi or not phi, the probabilities of phi U<=t psi.
[[nodiscard]] TransientResult ctmc_transient(const Model& model, std::vector<double> x, double time,
                                             const BitSet* absorbing, const SolverOptions& options,
                                             double accuracy = 1e-12);
/// E_s[ integral_0^t rate(X_u) du ] (R[C<=t]), `rate` one reward rate per state.
[[nodiscard]] TransientResult ctmc_cumulative(const Model& model, std::span<const double> rate, double time,
                                              const SolverOptions& options, double accuracy = 1e-12);

}  // namespace carepath::mdp
