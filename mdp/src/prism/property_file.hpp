// Internal: a parsed PRISM properties file (PrismParser.jj's PropertiesFile): its constants, labels and
// properties, as the property parser builds them and properties.cpp resolves and checks them.
#pragma once

#include <carepath/mdp/prism_properties.hpp>

#include "ast.hpp"
#include "model_definition.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism::detail {

/// PRISM's property operators (parser/ast/ExpressionProb, ExpressionReward, ExpressionSS, ExpressionFilter),
/// each an Expression of kind kOperator whose `variable` indexes PropertyFile::operators and whose operands
/// hold the operator's sub-expressions (so name resolution and type checking reach them).
/// kExistsPath / kAllPaths: CTL's E [path] and A [path] (PRISM's NonProbModelChecker), over the graph.
enum class OperatorKind : std::uint8_t { kProbability, kReward, kSteadyState, kFilter, kExistsPath, kAllPaths };
/// =? or a bound: P>=0.5 [...] is true in a state where the probability is at least 0.5.
enum class Relation : std::uint8_t { kQuery, kLess, kLessEqual, kGreater, kGreaterEqual };
/// The path formula of P (X, F, G, U, W, R) or of R (F: reachability, C<=t: cumulative, C: total,
/// I=t: instantaneous, S: long-run average).
enum class PathKind : std::uint8_t {
  kNext,
  kEventually,
  kGlobally,
  kUntil,
  kWeakUntil,
  kRelease,
  kReachReward,
  kCumulative,
  kTotal,
  kInstantaneous,
  kLongRun,
  kNone  ///< S [φ]: a state formula, no path
};
enum class FilterOp : std::uint8_t {
  kMin,
  kMax,
  kArgmin,
  kArgmax,
  kCount,
  kSum,
  kAvg,
  kFirst,
  kRange,
  kForall,
  kExists,
  kState,
  kPrint,
  kPrintAll
};
[[nodiscard]] std::string_view filter_name(FilterOp op) noexcept;

/// Operand slot: an index into the kOperator expression's operands, -1 when absent.
using OperandSlot = std::int32_t;
inline constexpr OperandSlot kNoOperand = -1;

struct OperatorNode {
  OperatorKind kind = OperatorKind::kProbability;
  std::optional<Objective> objective;  ///< min / max; empty for P=? and for bounds (min or max from the relation)
  Relation relation = Relation::kQuery;
  OperandSlot bound = kNoOperand;  ///< p of P>=p
  // R
  std::string reward_name;                ///< R{"name"}; empty: R{k} or the first structure
  OperandSlot reward_index = kNoOperand;  ///< R{k}
  // The path formula.
  PathKind path = PathKind::kNone;
  OperandSlot left = kNoOperand;   ///< φ of φ U ψ, φ W ψ, φ R ψ
  OperandSlot right = kNoOperand;  ///< ψ of the binary operators; the operand of X, F, G; S's state formula
  OperandSlot lower = kNoOperand,
              upper = kNoOperand;  ///< time bounds: F>=t, F<=t, F[t1,t2], F=t (both the same slot), I=t, C<=t
  bool lower_strict = false, upper_strict = false;
  // filter(op, filtered, states)
  FilterOp filter = FilterOp::kFirst;
  OperandSlot filtered = kNoOperand;
  OperandSlot states = kNoOperand;  ///< empty: every state
  Position position;
};

struct ParsedProperty {
  std::string name;  ///< "name": ...
  std::string text;  ///< as written
  Position position;
  Expression expression;
  Expression parsed;             ///< the expression as parsed (what references to the property by name copy)
  std::uint32_t after_line = 0;  ///< the line where the item before it ended: its comment lies in between
  std::string comment;           ///< the text between that item and this property (its comments)
  std::string refused;           ///< a construct carepath does not check (Unsupported's message); no expression
  Position refused_at;           ///< where the construct is
};

struct PropertyFile {
  std::shared_ptr<const ModelDefinition> model;
  std::string name;
  std::vector<ExtraConstant> constant_types;  ///< the file's constants, numbered after the model's
  std::vector<std::optional<Expression>> constant_values;
  std::vector<Position> constant_positions;
  std::vector<std::uint32_t> constant_order;  ///< evaluation order (indices into the file's constants)
  std::vector<UndefinedConstant> undefined;
  std::vector<NamedExpression> formulas;  ///< the file's own formulas (expanded where used)
  std::vector<NamedExpression> labels;
  std::vector<ParsedProperty> properties;
  std::vector<OperatorNode> operators;  ///< indexed by kOperator expressions
  std::uint32_t last_line = 0;          ///< where the last item parsed ended
  std::size_t last_offset = 0;          ///< the offset just after its last lexeme
};

/// Parses properties-file text into `file` (appending): constants, labels and properties; `single` refuses
/// more than one property (a -p argument). Throws LanguageError.
void parse_properties(std::string_view text, const std::string& name, PropertyFile& file, bool single);

}  // namespace carepath::mdp::prism::detail
