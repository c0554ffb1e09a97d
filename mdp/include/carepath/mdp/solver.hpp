// Reachability probabilities (Pmax/Pmin of F target and !avoid U target) and expected total rewards
// (Rmax/Rmin of F target) on a Model, with PRISM's semantics (see docs/semantics.md).
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/model_analysis.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace carepath::mdp {

enum class Objective { kMaximize, kMinimize };

/// How the strongly connected components of the undecided states are solved. Single-state SCCs are
/// always solved in closed form (the self-loop divided out); the graph precomputation is always run.
enum class Method {
  kAuto,              ///< SCCs with one choice per state: sparse LU; MDP SCCs: policy iteration with LU
                      ///< up to `exact_scc_limit` states, Gauss–Seidel (or interval, when sound) above —
                      ///< for minimizing SCCs, Gauss–Seidel from the values of the policy greedy after one
                      ///< sweep (kUsedPolicyEvaluation; docs/semantics.md).
  kExact,             ///< Every SCC by LU (DTMC SCCs) or policy iteration with LU evaluation (MDP SCCs).
  kValueIteration,    ///< Gauss–Seidel value iteration in every SCC of more than one state.
  kIntervalIteration  ///< Interval iteration in every SCC of more than one state (implies sound).
};

enum class SolveStatus {
  kConverged,     ///< the stopping criterion was met (or the value is exact)
  kIterationCap,  ///< max_iterations reached: the value is the last iterate
  kCancelled      ///< the cancel flag was raised, or the deadline passed
};

/// Which algorithm produced the values; a solve reports each one it used.
enum MethodUsed : std::uint32_t {
  kUsedGraph = 1u << 0,              ///< values fixed by Prob0/Prob1 precomputation
  kUsedClosedForm = 1u << 1,         ///< single-state SCCs, self-loop divided out
  kUsedLinearSolve = 1u << 2,        ///< DTMC SCCs solved by LU
  kUsedPolicyIteration = 1u << 3,    ///< MDP SCCs solved by policy iteration with LU evaluation
  kUsedGaussSeidel = 1u << 4,        ///< Gauss–Seidel value iteration (an estimate, not a bound)
  kUsedIntervalIteration = 1u << 5,  ///< interval iteration (sound bounds)
  kUsedStepBounded = 1u << 6,        ///< k Jacobi steps of a step-bounded property (exact in floating point)
  kUsedUniformisation = 1u << 7,     ///< CTMC transient analysis (a truncated Poisson sum: its error bound)
  kUsedSteadyState = 1u << 8,        ///< stationary distributions of BSCCs (GTH or LU)
  kUsedPolicyEvaluation = 1u << 9,   ///< Gauss–Seidel continued from a greedy policy's values (by LU, block by block)
  kUsedCertifiedBounds = 1u << 10    ///< sound mode: bounds guessed around such an estimate, each certified by sweeps
                                     ///< rounded outward (a post- and a pre-fixpoint; docs/semantics.md)
};

/// Plain options with in-code defaults. No global state.
struct SolverOptions {
  Method method = Method::kAuto;
  double epsilon = 1e-6;                     ///< stopping threshold of iterative methods
  bool relative = true;                      ///< epsilon relative to the value (PRISM's default) or absolute
  std::uint64_t max_iterations = 1'000'000;  ///< per SCC, for iterative methods
  bool sound = false;           ///< return guaranteed bounds [lower, upper]: interval iteration, and direct answers
                                ///< widened by a bound on their rounding error (Guarantee::kSoundBounds)
  bool produce_policy = false;  ///< fill Result::policy
  /// kAuto: largest MDP SCC given to policy iteration (exact evaluations by LU), above which Gauss–Seidel or,
  /// when sound, interval iteration runs (why 20000: docs/benchmarks.md).
  std::uint32_t exact_scc_limit = 20000;
  const std::atomic<bool>* cancel = nullptr;  ///< polled between sweeps
  /// The solve stops at the first sweep after this time (SolveStatus::kCancelled, as when `cancel` is
  /// raised), with what it reached: in sound mode bounds that still hold (states not yet solved widened
  /// to [0, 1], or [0, inf] for rewards), otherwise an estimate. The clock is read only when it is set.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool measure_time = true;  ///< fill Result::precompute_seconds / solve_seconds / sweep_seconds (a few clock reads)
  /// Iterative sweeps use fused multiply-adds where the CPU has them (x86-64 with FMA): faster where
  /// Gauss–Seidel's order makes a state wait on the one just updated (docs/benchmarks.md).
  /// Iterates then differ in the last bits from a machine without FMA; false gives the same iterates everywhere.
  bool fused_multiply_add = true;
  /// Threads a solve may use: 1, the calling thread only; 2 or more (0: one per core, by
  /// std::thread::hardware_concurrency), a second thread scans and builds half of the equations of each SCC
  /// of 65,536 states or more — the same equations, so the same values, bounds and iterations for any count.
  unsigned threads = 1;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// What a Result's numbers are worth (as Storm's SolverGuarantee).
enum class Guarantee {
  kDirect,       ///< direct methods only (graph analysis, closed form, LU, policy iteration), outside sound mode:
                 ///< exact but for floating-point rounding (not a rational: see exact.hpp for those);
                 ///< lower == upper == value, which are not bounds
  kSoundBounds,  ///< sound mode: lower <= true value <= upper (interval iteration; direct answers widened by a
                 ///< bound on their rounding error). An upper bound may be infinite where none was found
  kEstimate      ///< an iterate (Gauss–Seidel's stopping test, or the iteration cap or cancellation): no bound
};

/// The guarantee of a figure made from two results: the weaker (an estimate, then sound bounds, then exact).
[[nodiscard]] constexpr Guarantee weaker(Guarantee a, Guarantee b) noexcept {
  return a > b ? a : b;
}

struct Result {
  double value = 0.0;  ///< at the initial state
  double lower = 0.0;  ///< with kSoundBounds: a lower bound at the initial state; otherwise == value
  double upper = 0.0;  ///< with kSoundBounds: an upper bound at the initial state; otherwise == value
  Guarantee guarantee = Guarantee::kDirect;
  SolveStatus status = SolveStatus::kConverged;
  std::uint64_t iterations = 0;      ///< sweeps of iterative methods plus policy-iteration rounds
  std::uint32_t methods = 0;         ///< bitwise OR of MethodUsed
  std::uint64_t nonzero_sweeps = 0;  ///< transition updates by iterative sweeps, one per transition of the SCC's
                                     ///< equations and iterate (a pass updating both bounds counts twice; the
                                     ///< equations' zero-probability padding is not counted); for ns/nonzero/sweep
  std::vector<double> values;        ///< every state's value (the midpoint of the bounds when sound)
  std::vector<double> lower_values;  ///< every state's lower bound, filled when sound
  std::vector<double> upper_values;  ///< every state's upper bound, filled when sound
  /// With produce_policy: an optimal choice per state (index within the state; 0 where every choice is
  /// optimal, e.g. target states). For max, the policy also reaches the target with the optimal probability.
  std::vector<std::uint32_t> policy;
  double precompute_seconds = 0.0;
  double solve_seconds = 0.0;
  double sweep_seconds = 0.0;  ///< the part of solve_seconds spent in iterative sweeps (nonzero_sweeps of them)
};

/// "direct", "sound-bounds" or "estimate".
[[nodiscard]] std::string_view guarantee_name(Guarantee guarantee);
/// Human-readable name of a set of MethodUsed bits, e.g. "graph+closed-form+lu".
[[nodiscard]] std::string method_names(std::uint32_t methods);
[[nodiscard]] std::string_view status_name(SolveStatus status);

/// A reusable solver: its workspace grows to the largest model seen and is then reused, so repeated
/// solves of same-size models allocate nothing (beyond LU factorisations of SCCs that need them).
/// One Solver per thread.
class Solver {
 public:
  Solver();
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  /// About how many bytes a query's workspace and result take on a model of this size, when its undecided
  /// states are iterated in place (the largest common case), with the predecessor lists a model's first
  /// query builds: 80 per state, 16 per choice, 20 per transition, and in sound mode 16 per state and 8 per
  /// choice more. A guide for faulting memory in ahead (the CLI
  /// does, while it reads the model), not a bound: an SCC solved through its local equations takes more.
  [[nodiscard]] static std::size_t workspace_bytes_hint(std::uint64_t states, std::uint64_t choices,
                                                        std::uint64_t transitions, bool sound);

  /// P{max,min} of (!avoid U target); avoid may be nullptr for F target. `result` is overwritten;
  /// passing the same Result again reuses its vectors.
  void reachability(const Model& model, const BitSet* avoid, const BitSet& target, Objective objective,
                    const SolverOptions& options, Result& result);
  /// R{max,min} of F target: expected total reward until the first target visit (infinite where the
  /// target is missed with positive probability, as PRISM defines it). Rewards must be >= 0 (check() refuses
  /// a structure with a negative one; here, on the hot path, it is the caller's precondition).
  void total_reward(const Model& model, const RewardStructure& reward, const BitSet& target, Objective objective,
                    const SolverOptions& options, Result& result);

  /// The same two on analysis.model(), reusing what `analysis` kept from earlier queries on it (predecessor
  /// lists, Prob0/Prob1 sets, SCC decompositions) and keeping what this one computes: the same values and
  /// iteration counts as without it, less work for a properties file's later properties.
  void reachability(ModelAnalysis& analysis, const BitSet* avoid, const BitSet& target, Objective objective,
                    const SolverOptions& options, Result& result);
  void total_reward(ModelAnalysis& analysis, const RewardStructure& reward, const BitSet& target, Objective objective,
                    const SolverOptions& options, Result& result);

  /// P{max,min} of (!avoid U<=k target): reached within k steps (k Jacobi steps from the target's indicator;
  /// PRISM's step-bounded semantics).
  void bounded_reachability(const Model& model, const BitSet* avoid, const BitSet& target, std::uint64_t steps,
                            Objective objective, const SolverOptions& options, Result& result);

  /// Convenience wrappers returning a fresh Result.
  [[nodiscard]] Result reachability(const Model& model, const BitSet* avoid, const BitSet& target, Objective objective,
                                    const SolverOptions& options = {});
  [[nodiscard]] Result total_reward(const Model& model, const RewardStructure& reward, const BitSet& target,
                                    Objective objective, const SolverOptions& options = {});

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace carepath::mdp
