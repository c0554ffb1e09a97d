// The PRISM modelling language read natively: model text -> the engine's Model, with PRISM's semantics
// (PRISM manual, "The PRISM Language"; its explicit engine's ConstructModel, states numbered sortStates-wise).
#pragma once

#include <carepath/mdp/model.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace carepath::mdp::prism {

/// An error in PRISM-language text: what() is "file:line:column: problem" (the line and column left out
/// where the fault has no place in the text, e.g. a constant given on the command line).
class LanguageError : public ModelError {
 public:
  LanguageError(std::string file, std::uint32_t line, std::uint32_t column, std::string problem);
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::uint32_t line() const noexcept { return line_; }
  [[nodiscard]] std::uint32_t column() const noexcept { return column_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  std::uint32_t line_ = 0;
  std::uint32_t column_ = 0;
  std::string problem_;
};

/// A construct carepath does not build or check (outside its scope, or not yet): PRISM may accept it. The
/// message names the construct; a regression run reports such a case as skipped, not failed.
class Unsupported : public LanguageError {
 public:
  using LanguageError::LanguageError;
};

/// PRISM's three value types. Integers are 32-bit, as in PRISM (an overflow is an error, as there).
enum class ValueType : std::uint8_t { kInt, kDouble, kBool };
[[nodiscard]] std::string_view type_name(ValueType type) noexcept;

struct Value {
  ValueType type = ValueType::kInt;
  std::int64_t integer = 0;  ///< kInt; kBool as 0 / 1
  double real = 0.0;         ///< kDouble
  [[nodiscard]] static Value of_int(std::int64_t v) noexcept { return {ValueType::kInt, v, 0.0}; }
  [[nodiscard]] static Value of_double(double v) noexcept { return {ValueType::kDouble, 0, v}; }
  [[nodiscard]] static Value of_bool(bool v) noexcept { return {ValueType::kBool, v ? 1 : 0, 0.0}; }
  [[nodiscard]] double to_double() const noexcept {
    return type == ValueType::kDouble ? real : static_cast<double>(integer);
  }
  /// As PRISM prints it: 3, 0.25, true.
  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const Value&, const Value&) = default;
};

/// Constant values by name (the undefined constants a caller gives, or every constant of a built model).
using ConstantValues = std::map<std::string, Value, std::less<>>;

/// One entry of PRISM's -const list: NAME=VALUE, or an experiment range NAME=LOW:HIGH or LOW:STEP:HIGH.
struct ConstantSetting {
  std::string name;
  std::string low, step, high;  ///< as written; step and high are empty for a single value
  [[nodiscard]] bool is_range() const noexcept { return !high.empty(); }
};
/// Splits "N=3,x=0:0.1:1,flag=true" into settings. Throws std::invalid_argument naming the entry.
[[nodiscard]] std::vector<ConstantSetting> parse_constant_settings(std::string_view text);

/// A constant that a file declares without a value, with its declared type.
struct UndefinedConstant {
  std::string name;
  ValueType type = ValueType::kInt;
};

/// Every combination of the settings' values, each typed by its declaration (ints 1:4 -> 1, 2, 3, 4;
/// doubles 0:0.1:1 -> 0, 0.1, ..., 1 as PRISM counts them; bools true/false), in PRISM's order (the last
/// setting varies fastest). Every `needed` constant must be set; a setting that names no declared constant
/// is an error unless `allow_extra` (when the rest go to a properties file). Throws std::invalid_argument.
[[nodiscard]] std::vector<ConstantValues> expand_constant_settings(const std::vector<ConstantSetting>& settings,
                                                                   const std::vector<UndefinedConstant>& needed,
                                                                   bool allow_extra = false);

using mdp::ModelType;

namespace detail {
struct ModelDefinition;
}

/// A parsed and checked PRISM model file (types, names, renamings, formulas expanded) whose undefined
/// constants are still open: build() it once per setting of them.
class ModelSource {
 public:
  /// Reads a model file (.prism, .pm, .nm, .sm). Throws LanguageError.
  [[nodiscard]] static ModelSource read(const std::filesystem::path& path);
  /// Parses model text; `name` stands for the file in messages.
  [[nodiscard]] static ModelSource parse(std::string_view text, std::string name = "<model>");

  [[nodiscard]] ModelType type() const noexcept;
  /// The same model read as another type (PRISM's -dtmc, -ctmc, -mdp): a DTMC's probabilities become a
  /// CTMC's rates, a DTMC's states one-choice MDP states, and so on.
  [[nodiscard]] ModelSource as_type(ModelType type) const;
  [[nodiscard]] const std::string& name() const noexcept;
  [[nodiscard]] const std::vector<UndefinedConstant>& undefined_constants() const noexcept;
  /// Notes PRISM would print as warnings (a guard never satisfied, ...), in file order.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept;
  [[nodiscard]] const detail::ModelDefinition& definition() const noexcept { return *definition_; }
  [[nodiscard]] const std::shared_ptr<const detail::ModelDefinition>& shared_definition() const noexcept {
    return definition_;
  }

 private:
  static ModelSource from_text(std::shared_ptr<const std::string> text, std::string name);
  std::shared_ptr<const detail::ModelDefinition> definition_;
};

struct BuildOptions {
  /// The most reachable states explored before the build stops with a clear error (a state-space
  /// explosion must not end in an out-of-memory kill). carepath check --max-states sets it.
  /// 20 million: some 3-7 GB at the case studies' 150-360 bytes per state (peak, while building).
  std::uint64_t max_states = 20'000'000;
  /// Also fill Model::state_valuations (one 64-bit value per variable and state; BuiltModel::states holds
  /// the same values packed, which is what the front end itself reads).
  bool state_valuations = false;
  /// Threads computing successors and labels: 0 for the machine's cores, 1 for none beside the caller. The
  /// model built is the same for every count.
  unsigned threads = 0;
};

struct VariableInfo {
  std::string name;
  ValueType type = ValueType::kInt;  ///< kInt or kBool
  std::int64_t low = 0, high = 1;    ///< the range (0..1 for booleans)
  std::string module;                ///< empty for a global variable
};

/// The variables' values of every state, bit-packed (a word or two per state), in the model's state order.
class StateSpace {
 public:
  struct Field {
    std::uint32_t word = 0, shift = 0;
    std::uint64_t mask = 0;
    std::int64_t low = 0;
  };
  StateSpace() = default;
  StateSpace(std::vector<Field> fields, std::uint32_t words, std::vector<std::uint64_t> packed);

  [[nodiscard]] std::size_t size() const noexcept { return words_ == 0 ? 0 : packed_.size() / words_; }
  [[nodiscard]] std::size_t variables() const noexcept { return fields_.size(); }
  [[nodiscard]] std::int32_t value(std::size_t state, std::size_t variable) const noexcept {
    const Field& f = fields_[variable];
    return static_cast<std::int32_t>(static_cast<std::int64_t>((packed_[state * words_ + f.word] >> f.shift) & f.mask) +
                                     f.low);
  }
  /// A state's values (booleans as 0 and 1) into out[0 .. variables()).
  void values(std::size_t state, std::int32_t* out) const noexcept {
    for (std::size_t v = 0; v < fields_.size(); ++v) out[v] = value(state, v);
  }

 private:
  std::vector<Field> fields_;
  std::uint32_t words_ = 0;
  std::vector<std::uint64_t> packed_;
};

struct BuildStatistics {
  std::uint64_t states = 0, choices = 0, transitions = 0, initial_states = 0, deadlocks = 0;
  double constants_seconds = 0.0;    ///< evaluating constants and compiling expressions
  double exploration_seconds = 0.0;  ///< reachable states and their transitions
  double numbering_seconds = 0.0;    ///< PRISM's state order and the model's arrays
  double labels_rewards_seconds = 0.0;
  double build_seconds = 0.0;  ///< all of the above
};

struct BuiltModel {
  /// The model: states in PRISM's order; labels "init", "deadlock" (the states whose missing choice got a
  /// self-loop, as PRISM's default "fix deadlocks" does), then the file's labels; reward structures in file
  /// order; state valuations; action names. CTMCs carry their rates (Model::rates()).
  Model model;
  ModelType type = ModelType::kMdp;
  std::vector<VariableInfo> variables;  ///< PRISM's order: globals, then each module's
  StateSpace states;                    ///< each state's variable values
  ConstantValues constants;             ///< every constant of the model file, with its value
  BuildStatistics statistics;
};

/// Builds the reachable state space of `source` with its undefined constants set by `constants` (extra
/// names are ignored, so one map can serve a model and its properties). Throws LanguageError for a fault
/// found while exploring (naming the command and the state's variable values), ModelError otherwise (too
/// many states), and std::invalid_argument when `constants` lacks an undefined constant or gives it a value
/// of the wrong type.
[[nodiscard]] BuiltModel build(const ModelSource& source, const ConstantValues& constants,
                               const BuildOptions& options = {});

/// The state valuations of a built model (for Model::set_state_valuations and the generic .sta writer).
[[nodiscard]] StateValuations state_valuations(const BuiltModel& built);

/// Writes what `prism -exportmodel DIR/BASE.all` writes: BASE.tra, .lab, .sta and, per reward structure,
/// .srew and .trew (BASE.srew/.trew for one structure, BASE1.srew, BASE2.srew, ... for several, as PRISM
/// names them). Each file is produced by `write(filename, contents)`, so the caller decides how files are
/// written (the CLI writes them atomically).
void export_explicit(const BuiltModel& built, const std::string& base,
                     const std::function<void(const std::string& filename, const std::string& contents)>& write);

}  // namespace carepath::mdp::prism
