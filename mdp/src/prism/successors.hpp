// Internal: a state's choices and transitions with PRISM's explicit-engine semantics (Updater.calculate-
// Transitions): unlabelled commands module by module, then each action in order of first use as a product of
// one enabled command per module that has it (the first module's varying fastest), probabilities multiplied
// left to right; a DTMC's normalised over all its choices; an MDP's duplicate choices dropped; a deadlock
// given a self-loop. One generator per thread; targets stay packed states until the caller interns them.
#pragma once

#include "compiled_model.hpp"
#include "state_store.hpp"

#include <cstdint>
#include <vector>

namespace carepath::mdp::prism::detail {

/// What a generator produced for a run of states, in order.
// Cache-line aligned: one per thread, side by side in a vector, each written at every transition.
struct alignas(64) SuccessorBuffer {
  std::vector<std::uint32_t> choice_count;       ///< per state
  std::vector<std::uint8_t> deadlock;            ///< per state: its self-loop was added
  std::vector<std::uint32_t> transition_count;   ///< per choice
  std::vector<std::uint32_t> choice_action;      ///< per choice (0: unlabelled)
  std::vector<std::uint32_t> target;             ///< per transition: its target's index in `pending`
  std::vector<double> value;                     ///< probability, or rate for a CTMC
  std::vector<std::uint32_t> transition_action;  ///< per transition, DTMCs and CTMCs only
  std::vector<std::uint64_t> pending;            ///< target states, packed (words each); pending_words in use
  std::size_t pending_words = 0;
  std::uint64_t normalised_states = 0;  ///< DTMC states with more than one choice (normalised)

  void clear() noexcept;
  [[nodiscard]] std::size_t pending_count(std::uint32_t words) const noexcept { return pending_words / words; }
};

class alignas(64) SuccessorGenerator {
 public:
  SuccessorGenerator(const CompiledModel& model, const StateStore& states);

  /// Appends the choices and transitions of `state` to `out`. Throws LanguageError for a fault found in it.
  void generate(std::uint32_t state, SuccessorBuffer& out);

 private:
  struct Enabled {
    std::uint32_t action, module, command;
  };
  // One choice before its outcomes are multiplied out: an action and one command per participating module,
  // in module order, at parts_[first .. first + count).
  struct Combination {
    std::uint32_t action = 0;
    std::uint32_t first = 0, count = 0;
  };
  struct RawTransition {
    std::uint32_t target = 0;
    double value = 0.0;
    std::uint32_t action = 0;
  };

  void collect_enabled();
  void default_combinations();
  void system_combinations();
  void evaluate_outcomes(std::uint32_t command);
  void expand(const Combination& combination, SuccessorBuffer& out);
  void finish_mdp_choice(std::uint32_t action, std::size_t first, SuccessorBuffer& out);
  std::uint32_t push_pending(const std::uint64_t* words, SuccessorBuffer& out) const;
  [[nodiscard]] bool pending_equals(const SuccessorBuffer& out, std::uint32_t pending,
                                    const std::uint64_t* words) const noexcept;
  [[nodiscard]] bool pending_less(const SuccessorBuffer& out, std::uint32_t a, std::uint32_t b) const noexcept;
  // Merging outcomes to the same target: a linear scan of the transitions so far while they are few, a hash
  // index over them (reset per merge run) once there are more (a synchronised DTMC step can have thousands).
  void reset_merge_index(std::size_t expected);
  /// The transition in [first, out.target.size()) to `words` with `action`, or SIZE_MAX; `add` inserts
  /// out.target.size() - 1 as the entry for `words` when none exists (after the caller pushed it).
  [[nodiscard]] std::size_t find_merge(const SuccessorBuffer& out, std::size_t first, const std::uint64_t* words,
                                       std::uint32_t action, bool check_action) const noexcept;
  void add_merge(const SuccessorBuffer& out, std::size_t first, std::size_t index);
  [[nodiscard]] std::uint64_t hash_words(const std::uint64_t* words, std::uint32_t action) const noexcept;

  const CompiledModel& model_;
  const StateStore& states_;
  const std::uint32_t words_;
  std::uint32_t current_ = 0;  // the state being expanded
  std::uint32_t stamp_value_ = 0;
  std::vector<std::int32_t> values_;
  std::vector<std::uint64_t> words_scratch_;
  std::vector<Enabled> enabled_;
  std::vector<std::uint32_t> stamp_;  // per command: stamp_value_ when its outcomes are evaluated for this state
  std::vector<std::uint32_t> outcome_start_, outcome_count_;
  std::vector<Outcome> outcomes_;
  std::vector<Delta> deltas_;
  std::vector<Combination> combinations_, previous_combinations_;
  std::vector<std::uint32_t> parts_;
  std::vector<std::uint32_t> digits_, counts_;
  std::vector<const Outcome*> bases_;
  std::vector<double> choice_sums_;
  std::vector<RawTransition> raw_;
  std::vector<std::uint32_t> state_choices_;  // first transition of each choice of the state so far, then its end
  std::vector<std::uint32_t> merge_slots_;    // open addressing: 1 + (transition - first), 0 empty
  std::size_t merge_mask_ = 0;
  bool merge_indexed_ = false;
};

}  // namespace carepath::mdp::prism::detail
