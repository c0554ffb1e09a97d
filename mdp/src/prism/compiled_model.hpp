// Internal: a checked PRISM model compiled for one setting of its constants: the state layout (variables
// bit-packed, the first variable highest, so packed order is PRISM's state order), commands with their
// guards indexed per module, updates split into constant word patches and per-state assignments.
#pragma once

#include "model_definition.hpp"
#include "state_function.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace carepath::mdp::prism::detail {

struct Layout {
  std::int64_t low = 0, high = 0;
  std::uint32_t word = 0, shift = 0, bits = 0;
  std::uint64_t mask = 0;
  bool boolean = false;
};

/// Packs and unpacks states: a variable's value minus its low end, in its bits of its word.
class StateCodec {
 public:
  StateCodec() = default;
  explicit StateCodec(std::vector<Layout> layout);

  [[nodiscard]] std::uint32_t words() const noexcept { return words_; }
  [[nodiscard]] std::size_t variables() const noexcept { return layout_.size(); }
  [[nodiscard]] const Layout& layout(std::size_t v) const noexcept { return layout_[v]; }
  [[nodiscard]] const std::vector<Layout>& layouts() const noexcept { return layout_; }
  /// Bits in use in each word (the highest ones).
  [[nodiscard]] const std::vector<std::uint32_t>& used_bits() const noexcept { return used_bits_; }

  void encode(const std::int32_t* values, std::uint64_t* words) const noexcept;
  void decode(const std::uint64_t* words, std::int32_t* values) const noexcept {
    const Field* f = fields_.data();
    const std::size_t n = fields_.size();
    for (std::size_t v = 0; v < n; ++v) {
      values[v] =
          static_cast<std::int32_t>(static_cast<std::int64_t>((words[f[v].word] >> f[v].shift) & f[v].mask) + f[v].low);
    }
  }
  void set(std::uint64_t* words, std::uint32_t variable, std::int32_t value) const noexcept {
    const Layout& l = layout_[variable];
    words[l.word] =
        (words[l.word] & ~(l.mask << l.shift)) | ((static_cast<std::uint64_t>(value - l.low) & l.mask) << l.shift);
  }
  [[nodiscard]] std::int32_t get(const std::uint64_t* words, std::size_t variable) const noexcept {
    const Field& f = fields_[variable];
    return static_cast<std::int32_t>(static_cast<std::int64_t>((words[f.word] >> f.shift) & f.mask) + f.low);
  }

 private:
  struct Field {  // the layout compacted for decode(), the innermost loop of every state
    std::uint32_t mask;
    std::int32_t low;
    std::uint16_t word;
    std::uint8_t shift;
  };
  std::vector<Layout> layout_;
  std::vector<Field> fields_;
  std::vector<std::uint32_t> used_bits_;
  std::uint32_t words_ = 1;
};

/// A constant assignment, applied to a packed state with one and-or: word = (word & ~clear) | set.
struct WordPatch {
  std::uint32_t word = 0;
  std::uint64_t clear = 0, set = 0;
};

struct CompiledAssignment {
  std::uint32_t variable = 0;
  StateFunction value;
};

struct CompiledUpdate {
  bool has_probability = false;
  StateFunction probability;
  std::vector<WordPatch> patches;           ///< the constant assignments, one patch per word they touch
  std::vector<CompiledAssignment> dynamic;  ///< the assignments whose value depends on the state
  std::int32_t out_of_range = -1;           ///< a constant assignment outside its variable's range (an error if taken)
  const Update* source = nullptr;
};

/// One outcome of a command in a state: its probability (or rate), its update, and the values its dynamic
/// assignments take (at deltas[delta_start ..), in the generator's buffer).
struct Outcome {
  double probability = 0.0;
  const CompiledUpdate* update = nullptr;
  std::uint32_t delta_start = 0, delta_count = 0;
};

struct Delta {
  std::uint32_t variable = 0;
  std::int32_t value = 0;
};

struct CompiledCommand {
  std::uint32_t module = 0;
  std::uint32_t action = 0;  ///< 0: unlabelled
  StateFunction guard;
  std::vector<CompiledUpdate> updates;
  const ModelDefinition::CommandDef* source = nullptr;
  std::uint32_t number = 0;  ///< 1-based within its module, as PRISM numbers commands in messages
  /// When every probability and assignment is constant (and in range), the outcomes are the same in every
  /// state: computed once. `static_fault` is the check that then fails (a sum not 1, ...), reported when
  /// the command is first enabled.
  bool is_static = false;
  std::vector<Outcome> static_outcomes;
  std::string static_fault;
};

/// A command a state of the dispatch key can enable, and what is left of its guard to test (-1: nothing).
struct DispatchEntry {
  std::uint32_t command = 0;
  std::int32_t residual = -1;
};

struct CompiledModule {
  std::vector<std::uint32_t> commands;  ///< global command ids, in order
  /// Guard index on up to two variables: the conjuncts of each guard that read only them are decided in
  /// advance for every pair of values (key = (v1 - low1) * size2 + (v2 - low2)); a state then tests only
  /// the entries of its key, and of their guards only the residual conjuncts. v1 < 0: no index.
  std::int32_t v1 = -1, v2 = -1;
  std::int64_t low1 = 0, low2 = 0;
  std::uint64_t size2 = 1;
  std::vector<std::uint32_t> entry_start;  ///< per key, and a closing entry
  std::vector<DispatchEntry> entries;
};

struct CompiledModel {
  // Moved, never copied: `summary` points into `commands`' outcomes.
  CompiledModel() = default;
  CompiledModel(const CompiledModel&) = delete;
  CompiledModel& operator=(const CompiledModel&) = delete;
  CompiledModel(CompiledModel&&) noexcept = default;
  CompiledModel& operator=(CompiledModel&&) noexcept = default;
  const ModelDefinition* definition = nullptr;
  std::vector<Value> constants;
  ModelType type = ModelType::kMdp;
  StateCodec codec;
  std::vector<VariableRange> ranges;  ///< each variable's [low, high], for compiling expressions
  std::vector<CompiledCommand> commands;
  /// What the exploration loop reads of each command, side by side (a CompiledCommand is hundreds of bytes):
  /// its action and module, and for a static command its outcomes (static_faulty: its check failed).
  struct CommandSummary {
    std::uint32_t action = 0, module = 0;
    const Outcome* static_outcomes = nullptr;  ///< null unless is_static
    std::uint32_t static_count = 0;
    bool is_static = false, static_faulty = false;
  };
  std::vector<CommandSummary> summary;
  std::vector<CompiledModule> modules;
  std::vector<StateFunction> residuals;  ///< the undecided parts of guards (CompiledModule::entries)
  std::vector<std::vector<std::uint32_t>> modules_with_action;  ///< per action: the modules whose alphabet has it
  bool guards_indexed = false;

  [[nodiscard]] bool is_chain() const noexcept { return type == ModelType::kDtmc || type == ModelType::kCtmc; }
  /// Folds an expression with the constants and prepares it for states. Throws LanguageError for a fault
  /// in its constant parts, saying where it is: `what` and, if not empty, `owner` ("the guard of",
  /// "command 3 of module M").
  [[nodiscard]] StateFunction compile(const Expression& e, std::string_view what, std::string_view owner = {}) const;

  [[noreturn]] void fail(Position at, const std::string& problem) const;
  [[nodiscard]] std::string describe_state(const std::int32_t* values) const;
  [[noreturn]] void fail_in_state(const CompiledCommand& c, const std::int32_t* values,
                                  const std::string& problem) const;
  /// For a function that faulted in a state: the tree evaluator's message, with the state (and command).
  [[noreturn]] void function_fault(const StateFunction& f, const std::string& context, const CompiledCommand* command,
                                   const std::int32_t* values) const;
};

/// Compiles `model` with `constants` (a value per constant of the model, file order). Guards are not
/// indexed yet (index_guards).
[[nodiscard]] CompiledModel compile_model(const ModelDefinition& model, std::vector<Value> constants);
/// Builds each module's guard index (CompiledModule::v1 ...): worth it once a model proves large, which is
/// when the builder calls it.
void index_guards(CompiledModel& model);

}  // namespace carepath::mdp::prism::detail
