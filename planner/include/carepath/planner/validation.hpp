// Path validation in process (the paper's Algorithm 1, lines 5-6, and framework-spec §3): a path becomes a
// fixed policy, the policy a York-shaped MDP written straight into carepath::mdp's arrays, and the engine
// computes Pmax=? [F (end & s=final)] and the expected distance R{"distance"}min=? [F end].
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/mdp/solver.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace carepath::planner {

/// One move of a path: its distance and outcome triple.
struct Move {
  double distance = 0.0;
  core::OutcomeTriple outcome;
};

/// What a validation's numbers are worth. The first three are the solver's (mdp::SolveStatus); the others say
/// the input was refused before anything was solved — its probability 0 and infinite distance are placeholders,
/// not validated values, so a controller must test valid() (or the status) before it trusts them.
enum class ValidationStatus : std::uint8_t {
  kConverged,     ///< solved: the stopping criterion was met (the validation model is solved in closed form)
  kIterationCap,  ///< solved, but the solver stopped at its iteration cap
  kCancelled,     ///< solved, but cut short (cancel flag or deadline)
  kEmptyPath,     ///< refused: the path holds no node
  kUnknownNode,   ///< refused: path[invalid_at] is not a node of the environment
  kNotAWalk,      ///< refused: path[invalid_at] and path[invalid_at + 1] are not joined by an edge
  kNoPath,        ///< refused: the planner found no path between the two nodes, so there was nothing to validate
};
[[nodiscard]] std::string_view validation_status_name(ValidationStatus s) noexcept;
[[nodiscard]] constexpr ValidationStatus validation_status_of(mdp::SolveStatus s) noexcept {
  return s == mdp::SolveStatus::kConverged      ? ValidationStatus::kConverged
         : s == mdp::SolveStatus::kIterationCap ? ValidationStatus::kIterationCap
                                                : ValidationStatus::kCancelled;
}

/// What validation says of a path.
struct Validation {
  double success_probability = 0.0;  ///< Pmax=? [F (end & s=final)]
  double expected_distance = 0.0;    ///< R{"distance"}min=? [F end]: distance walked, stays included
  ValidationStatus status = ValidationStatus::kConverged;
  mdp::Guarantee guarantee = mdp::Guarantee::kDirect;  ///< the weaker of the two values' (mdp::weaker)
  std::uint32_t states = 0;                            ///< states of the validation model (0 when refused)
  std::uint32_t invalid_at = 0;                        ///< kUnknownNode, kNotAWalk: the offending node's index

  /// True when the path was validated (solved), whatever the solver's status; false when it was refused.
  [[nodiscard]] constexpr bool valid() const noexcept {
    return status == ValidationStatus::kConverged || status == ValidationStatus::kIterationCap ||
           status == ValidationStatus::kCancelled;
  }
  /// A refused input: probability 0 and infinite distance as placeholders, `status` saying why.
  [[nodiscard]] static Validation refused(ValidationStatus why, std::uint32_t at = 0) noexcept {
    Validation v;
    v.expected_distance = mdp::kInfinity;
    v.status = why;
    v.invalid_at = at;
    return v;
  }
};

/// One line on why a path was refused ("node 99 (path[1]) is not in the environment", "25 -> 17 (path[0..1]) is
/// not an edge", ...), for messages; "" for a validated path. Allocates: not for the hot path.
[[nodiscard]] std::string describe_refusal(const Validation& validation, std::span<const core::NodeId> path);

/// Builds and solves validation models. Thread-compatible: one per thread (a `const core::Environment` may be
/// shared by all). After the first path of a given length it allocates nothing, and it never throws: invalid
/// input gets a refusal status (Validation::valid() is false), never an exception.
class Validator {
 public:
  Validator();

  /// The model of framework-spec §3.2 restricted to what the fixed policy reaches, numbered in topological
  /// order: 0..k-1 the path's nodes (k = moves + 1; k-1 is `final`), k the failure state (York's s=0), then
  /// (end, fail) and (end, final). Each node's fixed move: success to the next node, stay, fail; `[end]` from
  /// the failure state and from final. (York's final node also keeps its own move, which neither Pmax nor
  /// Rmin ever takes.)
  Validation validate(std::span<const Move> moves);

  /// Validates a node path on the environment (through the overlay's triples when given). An empty path, an
  /// unknown node or consecutive nodes without an edge are refused (kEmptyPath, kUnknownNode, kNotAWalk, with
  /// `invalid_at`): nothing is solved. A one-node path is valid (already there: probability 1, distance 0).
  Validation validate(const core::Environment& environment, const core::HeatOverlay* overlay,
                      std::span<const core::NodeId> path);

  /// The last model built (for inspection and export).
  [[nodiscard]] const mdp::Model& model() const noexcept { return model_; }

 private:
  mdp::ModelBuilder builder_;
  mdp::Model model_;
  mdp::Solver solver_;
  mdp::Result result_;
  mdp::BitSet goal_, end_;
  mdp::RewardStructure distance_;
  std::vector<Move> moves_;
  mdp::SolverOptions options_;
};

}  // namespace carepath::planner
