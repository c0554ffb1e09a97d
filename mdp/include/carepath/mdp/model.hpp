// A Markov decision process in row-grouped CSR (Storm's SparseMatrix layout, 32-bit indices): a row group
// per state, a row per choice. A DTMC is an MDP with one choice per state. Generic: no homes, no robots.
#pragma once

#include <carepath/mdp/bit_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace carepath::mdp {

using StateIndex = std::uint32_t;
using ChoiceIndex = std::uint32_t;  ///< Global row index over all states' choices.

/// The kinds of model PRISM's explicit engine builds. A CTMC is stored as its embedded DTMC (values() are
/// rate / exit rate, what untimed properties use, as in PRISM) with its rates beside it (Model::rates()); an
/// LTS as an MDP whose choices each have one transition of probability 1.
enum class ModelType : std::uint8_t { kDtmc, kCtmc, kMdp, kLts };
[[nodiscard]] std::string_view model_type_name(ModelType type) noexcept;  ///< "dtmc", "ctmc", "mdp", "lts"

/// Invalid model: the message names the state and choice (and, for files, file:line).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A named reward structure: one value per choice (state rewards are folded into every choice of the
/// state, transition rewards into their choice's expectation — PRISM's expected-total-reward semantics;
/// for a CTMC, the embedded DTMC's: state rewards divided by the exit rate, as PRISM does).
struct RewardStructure {
  std::string name;
  std::vector<double> choice_reward;
  /// The structure as declared, where known (PRISM-language models; empty otherwise), for exporting what
  /// PRISM exports: one state reward per state, and the transition rewards of PRISM's .trew file — one per
  /// choice of an MDP, one per transition of a DTMC or CTMC.
  std::vector<double> state_reward{};
  std::vector<double> transition_reward{};
};

/// One variable's values in every state, each stored in the narrowest of 1, 2, 4 or 8 bytes that holds
/// every value appended so far (the column widens itself when a value does not fit): a .sta file's small
/// integers and booleans take a byte each, not eight (zeroconf_N1000_K6: 22 variables, 17.6 MB, not 140 MB).
class IntegerColumn {
 public:
  void reserve(std::size_t count) { bytes_.reserve(count * width_); }
  void push_back(std::int64_t value) {
    // bytes_ is kept as long as its capacity (size_ values used): one resize per reallocation, not per value.
    if (fits(value, width_) && (size_ + 1) * width_ <= bytes_.size()) [[likely]] {
      store(size_++, value);
      return;
    }
    grow_and_push(value);
  }
  [[nodiscard]] std::int64_t operator[](std::size_t i) const noexcept {
    const unsigned char* p = bytes_.data() + i * width_;
    switch (width_) {
      case 1:
        return static_cast<std::int8_t>(*p);
      case 2:
        return load<std::int16_t>(p);
      case 4:
        return load<std::int32_t>(p);
      default:
        return load<std::int64_t>(p);
    }
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] unsigned width() const noexcept { return width_; }  ///< bytes per value
  friend bool operator==(const IntegerColumn& a, const IntegerColumn& b) noexcept {
    if (a.size_ != b.size_) return false;
    for (std::size_t i = 0; i < a.size_; ++i) {
      if (a[i] != b[i]) return false;
    }
    return true;
  }

 private:
  static bool fits(std::int64_t value, unsigned width) noexcept {
    if (width >= 8) return true;
    const std::int64_t limit = std::int64_t{1} << (8 * width - 1);
    return value >= -limit && value < limit;
  }
  template <class T>
  static std::int64_t load(const unsigned char* p) noexcept {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  void store(std::size_t i, std::int64_t value) noexcept {
    unsigned char* p = bytes_.data() + i * width_;
    switch (width_) {
      case 1: {
        const auto v = static_cast<std::int8_t>(value);
        std::memcpy(p, &v, 1);
        break;
      }
      case 2: {
        const auto v = static_cast<std::int16_t>(value);
        std::memcpy(p, &v, 2);
        break;
      }
      case 4: {
        const auto v = static_cast<std::int32_t>(value);
        std::memcpy(p, &v, 4);
        break;
      }
      default:
        std::memcpy(p, &value, 8);
    }
  }
  // push_back's slow path: the column widened (every value re-stored at the narrowest width that also holds
  // `value`; at most three times a column) or its storage grown, then the value appended.
  void grow_and_push(std::int64_t value);
  std::vector<unsigned char> bytes_;
  std::uint8_t width_ = 1;
  std::size_t size_ = 0;
};

/// The values of the model's variables in each state, as PRISM's .sta file gives them (for properties
/// such as `F (end & s=3)`). Integers as they are; booleans as 0 (false) and 1 (true).
struct StateValuations {
  std::vector<std::string> variables;
  std::vector<std::uint8_t> is_boolean;  ///< per variable
  std::vector<IntegerColumn> columns;    ///< per variable: its value in each state, columns[v][s]
  static constexpr std::size_t kNoVariable = static_cast<std::size_t>(-1);
  /// The index of a variable, or kNoVariable.
  [[nodiscard]] std::size_t variable_index(std::string_view name) const noexcept;
  [[nodiscard]] std::int64_t value(std::size_t state, std::size_t variable) const noexcept {
    return columns[variable][state];
  }
};

/// Predecessor lists (the backward graph): start[t] .. start[t+1]-1 index into sources, the distinct
/// states with a transition into t, ascending; choice_start[t] .. choice_start[t+1]-1 index into
/// choice_sources, the choices with a transition into t, ascending (what Prob0E and Prob1E follow), and
/// choice_source_states beside it, the state owning each (so a search need not look it up per edge).
struct BackwardGraph {
  std::vector<std::uint32_t> start;
  std::vector<StateIndex> sources;
  std::vector<std::uint32_t> choice_start;
  std::vector<std::uint32_t> choice_sources;
  std::vector<StateIndex> choice_source_states;
  [[nodiscard]] bool empty() const noexcept { return start.empty(); }
};

class Model {
 public:
  [[nodiscard]] std::size_t state_count() const noexcept { return group_start_.empty() ? 0 : group_start_.size() - 1; }
  [[nodiscard]] std::size_t choice_count() const noexcept { return row_start_.empty() ? 0 : row_start_.size() - 1; }
  [[nodiscard]] std::size_t transition_count() const noexcept { return columns_.size(); }
  [[nodiscard]] bool is_dtmc() const noexcept { return choice_count() == state_count(); }
  /// The model's type as set by whoever built it (set_type); unset, a DTMC when every state has one choice,
  /// else an MDP.
  [[nodiscard]] ModelType type() const noexcept {
    return has_type_ ? type_ : (is_dtmc() ? ModelType::kDtmc : ModelType::kMdp);
  }
  void set_type(ModelType type) noexcept {
    type_ = type;
    has_type_ = true;
  }
  [[nodiscard]] StateIndex initial_state() const noexcept { return initial_; }

  /// First choice of state s; the choices of s are group_start()[s] .. group_start()[s+1]-1.
  [[nodiscard]] std::span<const std::uint32_t> group_start() const noexcept { return group_start_; }
  /// First transition of choice c; its transitions are row_start()[c] .. row_start()[c+1]-1.
  [[nodiscard]] std::span<const std::uint32_t> row_start() const noexcept { return row_start_; }
  [[nodiscard]] std::span<const StateIndex> columns() const noexcept { return columns_; }
  [[nodiscard]] std::span<const double> values() const noexcept { return values_; }

  /// Predecessors of each state (backward graph, built by finish unless the builder was told not to):
  /// pred_start()[t] .. pred_start()[t+1]-1 index into predecessors(), which holds source states (with
  /// repeats removed per target). Empty spans when the model has none (see has_backward_graph()).
  [[nodiscard]] std::span<const std::uint32_t> pred_start() const noexcept { return backward_.start; }
  [[nodiscard]] std::span<const StateIndex> predecessors() const noexcept { return backward_.sources; }
  /// Choice-level predecessors: choice_pred_start()[t] .. choice_pred_start()[t+1]-1 index into
  /// predecessor_choices(), the choices with a transition into t (once per choice, ascending).
  [[nodiscard]] std::span<const std::uint32_t> choice_pred_start() const noexcept { return backward_.choice_start; }
  [[nodiscard]] std::span<const ChoiceIndex> predecessor_choices() const noexcept { return backward_.choice_sources; }
  [[nodiscard]] bool has_backward_graph() const noexcept { return !backward_.empty(); }
  [[nodiscard]] const BackwardGraph& backward_graph() const noexcept { return backward_; }
  /// State owning a choice.
  [[nodiscard]] StateIndex state_of_choice(ChoiceIndex c) const noexcept { return choice_state_[c]; }

  [[nodiscard]] std::span<const std::string> label_names() const noexcept { return label_names_; }
  /// The states carrying a label, or nullptr when no such label exists.
  [[nodiscard]] const BitSet* label(std::string_view name) const noexcept;

  [[nodiscard]] std::span<const RewardStructure> rewards() const noexcept { return rewards_; }
  /// The named reward structure; an empty name means the first one. nullptr when missing.
  [[nodiscard]] const RewardStructure* reward(std::string_view name) const noexcept;

  /// Whether any choice has an action name.
  [[nodiscard]] bool has_action_names() const noexcept { return !action_ids_.empty(); }
  /// The action name of choice c ("" when unlabelled or when the model has none).
  [[nodiscard]] std::string_view action_name(ChoiceIndex c) const noexcept {
    return action_ids_.empty() ? std::string_view{} : std::string_view{action_table_[action_ids_[c]]};
  }
  /// Action names are stored once each: action_ids()[c] indexes action_table(), whose entry 0 is "".
  /// Both empty when the model has no action names.
  [[nodiscard]] std::span<const std::string> action_table() const noexcept { return action_table_; }
  [[nodiscard]] std::span<const std::uint32_t> action_ids() const noexcept { return action_ids_; }

  /// A CTMC's rates, one per transition beside values() (which hold the embedded DTMC's probabilities), and
  /// each state's exit rate (the sum of its rates). Empty spans for other models.
  [[nodiscard]] std::span<const double> rates() const noexcept { return rates_; }
  [[nodiscard]] std::span<const double> exit_rates() const noexcept { return exit_rates_; }
  /// Makes the model a CTMC with these rates (one per transition) and exit rates (one per state). Throws
  /// ModelError on a size mismatch.
  void set_rates(std::vector<double> rates, std::vector<double> exit_rates);

  /// Action names per transition, for DTMCs and CTMCs whose transitions carry them (PRISM keeps a DTMC's
  /// transitions apart by action): indices into action_table(); empty when the model has none.
  [[nodiscard]] std::span<const std::uint32_t> transition_action_ids() const noexcept { return transition_action_ids_; }
  [[nodiscard]] std::string_view transition_action_name(std::uint32_t transition) const noexcept {
    return transition_action_ids_.empty() ? std::string_view{}
                                          : std::string_view{action_table_[transition_action_ids_[transition]]};
  }
  /// Sets the action table (entry 0 must be "") and the per-transition actions. Throws ModelError on a size
  /// mismatch or an id outside the table.
  void set_transition_actions(std::vector<std::string> table, std::vector<std::uint32_t> ids);

  /// Moves the initial state (e.g. to the state of a file's "init" label). Throws ModelError if out of range.
  void set_initial_state(StateIndex s);
  /// Adds or replaces a label after construction (for targets built from expressions).
  void set_label(std::string name, BitSet states);
  /// Adds a reward structure after construction; vector size must equal choice_count().
  void add_reward(RewardStructure reward);

  /// The state valuations, or nullptr when the model has none (no .sta file was read).
  [[nodiscard]] const StateValuations* state_valuations() const noexcept {
    return valuations_.variables.empty() ? nullptr : &valuations_;
  }
  /// Sets them; throws ModelError unless there is a value of each variable for each state.
  void set_state_valuations(StateValuations valuations);

 private:
  friend class ModelBuilder;
  std::vector<std::uint32_t> group_start_;
  std::vector<std::uint32_t> row_start_;
  std::vector<StateIndex> columns_;
  std::vector<double> values_;
  std::vector<StateIndex> choice_state_;
  BackwardGraph backward_;
  StateIndex initial_ = 0;
  std::vector<std::string> label_names_;
  std::vector<BitSet> labels_;
  std::vector<RewardStructure> rewards_;
  std::vector<std::uint32_t> action_ids_;
  std::vector<std::string> action_table_;
  std::vector<std::uint32_t> transition_action_ids_;
  std::vector<double> rates_;
  std::vector<double> exit_rates_;
  StateValuations valuations_;
  ModelType type_ = ModelType::kMdp;
  bool has_type_ = false;
};

/// Builds a Model state by state: add_state(), then add_choice() and add_transition()s for it.
/// Rejects, naming state and choice: a probability not finite or outside (0, 1], a choice not summing to
/// 1 within 1e-12, a target out of range, a state without choices. clear() keeps capacity, so a builder
/// reused for same-size models allocates nothing, and finish_into() reuses the destination's storage.
class ModelBuilder {
 public:
  static constexpr double kSumTolerance = 1e-12;

  void reserve(std::size_t states, std::size_t choices, std::size_t transitions);
  void clear() noexcept;

  StateIndex add_state() {
    close_choice();
    if (!group_start_.empty() && group_start_.back() == row_start_.size()) [[unlikely]] {
      reject(static_cast<StateIndex>(group_start_.size() - 1), 0, "state has no choices");
    }
    group_start_.push_back(static_cast<std::uint32_t>(row_start_.size()));
    return static_cast<StateIndex>(group_start_.size() - 1);
  }
  /// Starts a new choice of the most recently added state.
  ChoiceIndex add_choice(std::string_view action = {}) {
    if (group_start_.empty()) [[unlikely]]
      throw ModelError("add_choice before any add_state");
    close_choice();
    row_start_.push_back(static_cast<std::uint32_t>(columns_.size()));
    choice_open_ = true;
    if (!action.empty() || any_action_) [[unlikely]]
      record_action(action);
    return static_cast<ChoiceIndex>(row_start_.size() - 1);
  }
  void add_transition(StateIndex target, double probability) {
    // !(p > 0 && p <= 1) also catches NaN; infinities fail p <= 1 or p > 0.
    if (!choice_open_ || !(probability > 0.0 && probability <= 1.0)) [[unlikely]]
      reject_transition(target, probability);
    columns_.push_back(target);
    values_.push_back(probability);
  }
  void set_initial_state(StateIndex s) noexcept { initial_ = s; }

  /// The model's arrays, written by index: `group_start[s]` is the first choice of state s, `row_start[c]`
  /// the first transition of choice c (no closing entries: finish adds them), `columns[j]`/`values[j]`
  /// the target and probability of transition j.
  struct Arrays {
    std::span<std::uint32_t> group_start;
    std::span<std::uint32_t> row_start;
    std::span<StateIndex> columns;
    std::span<double> values;
  };
  /// Clears the builder and sizes its arrays for exactly this many states, choices and transitions, to be
  /// filled by index instead of by the calls above (no per-call checks: the fastest way in). finish() and
  /// finish_into() then check every entry in one pass, with the calls' rejections (state and choice
  /// named), and that the offsets start at 0 and ascend. Entries left unwritten are 0.
  [[nodiscard]] Arrays fill(std::size_t states, std::size_t choices, std::size_t transitions);

  /// The tolerance of the sum check (default kSumTolerance). PRISM checks each command's sum to 1e-12
  /// relative, so a product of k synchronising commands may be off by k times that: the PRISM-language
  /// front end loosens it. Kept by clear() and fill().
  void set_sum_tolerance(double tolerance) noexcept { sum_tolerance_ = tolerance; }

  /// For fill()'s models: the action names, `table` (entry 0 must be "", the unlabelled action) and one id
  /// per choice into it; call it after fill(), which clears them. Checked at finish.
  void set_choice_actions(std::vector<std::string> table, std::vector<std::uint32_t> ids);

  /// Whether finish/finish_into build the predecessor lists (default true). Off saves their cost for models
  /// the solver answers by its topological pass (carepath's validation models); a solver that needs them
  /// builds them in its own workspace.
  void set_backward_graph(bool build) noexcept { backward_graph_ = build; }

  [[nodiscard]] std::size_t state_count() const noexcept { return group_start_.size(); }
  [[nodiscard]] std::size_t choice_count() const noexcept { return row_start_.size(); }

  /// Validates and returns the model. Labels and rewards can be attached to the result afterwards.
  [[nodiscard]] Model finish();
  /// Validates and moves the arrays into `model` (its old storage is recycled into this builder).
  void finish_into(Model& model);

 private:
  void close_choice() {
    if (!choice_open_) return;
    choice_open_ = false;
    // The sum is taken here, per choice, not kept running across calls: a running sum in memory would chain
    // every add_transition of the model into one long dependency.
    const std::size_t first = row_start_.back();
    double sum = 0.0;
    for (std::size_t j = first; j < values_.size(); ++j) sum += values_[j];
    if (first == columns_.size() || !(std::abs(sum - 1.0) <= sum_tolerance_)) [[unlikely]]
      reject_choice(sum);
  }
  [[noreturn]] void reject_choice(double sum) const;
  [[noreturn]] void reject_transition(StateIndex target, double probability) const;
  void record_action(std::string_view action);
  [[noreturn]] void reject(StateIndex s, std::size_t local_choice, const std::string& what) const;
  void check_filled() const;  // the whole-array validation of fill()'s models (sentinels appended)
  [[nodiscard]] bool filled_arrays_valid() const noexcept;  // its fast pass: no fault anywhere
  std::vector<std::uint32_t> group_start_;
  std::vector<std::uint32_t> row_start_;
  std::vector<StateIndex> columns_;
  std::vector<double> values_;
  std::vector<std::uint32_t> action_ids_;  // per choice, once any choice is named
  std::vector<std::string> action_table_;  // distinct names; [0] = ""
  std::unordered_map<std::string, std::uint32_t> action_index_;
  bool any_action_ = false;
  bool choice_open_ = false;
  bool backward_graph_ = true;
  std::vector<std::uint32_t> backward_last_, backward_cursor_;  // scratch of the predecessor lists' build
  bool filled_ = false;  // fill() was used: finish validates the arrays as a whole
  double sum_tolerance_ = kSumTolerance;
  StateIndex initial_ = 0;
};

}  // namespace carepath::mdp
