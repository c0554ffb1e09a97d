// Internal: PRISM expressions after parsing: type checking (PRISM's rules: int / int is a double, ints
// promote to doubles, booleans never mix with numbers), evaluation with PRISM's semantics (32-bit integers
// whose overflow is an error, Java's rounding and min/max), constant folding and printing.
#pragma once

#include "ast.hpp"
#include "program.hpp"

#include <functional>
#include <span>
#include <string>

namespace carepath::mdp::prism::detail {

/// A fault while evaluating (integer overflow, mod by a non-positive number, ...): where, and what.
struct EvaluationError {
  Position position;
  std::string problem;
};

/// The types of names an expression may refer to, for type checking.
struct TypeContext {
  std::function<ValueType(std::int32_t)> variable_type;
  std::function<ValueType(std::int32_t)> constant_type;
  /// The type of a property operator, its operands typed already (throws for a type error); empty outside
  /// properties, where an operator is an error.
  std::function<ValueType(Expression&)> operator_type{};
};

/// Fills every node's type, or throws LanguageError(file, position, problem) for a type error.
void type_check(Expression& e, const TypeContext& context, const std::string& file);

/// Evaluates with PRISM's semantics. `constants` holds a value per constant index; `state` a value per
/// variable (booleans 0/1), or is empty when the expression may not read variables. Labels are refused.
/// Returns false and fills `error` on a fault.
bool evaluate(const Expression& e, std::span<const Value> constants, std::span<const std::int32_t> state, Value& out,
              EvaluationError& error);

/// The value converted to `type` as PRISM casts (int -> double; nothing else converts).
[[nodiscard]] Value cast_to(const Value& v, ValueType type);

/// One constant's value: its definition evaluated over the constants before it (`constants`), or, declared
/// without one, the caller's value by name (an int may stand for a double), cast to the declared type.
/// Throws LanguageError for a fault in the definition, std::invalid_argument for a missing or mistyped
/// given value; `file` names the model or properties file in the message.
[[nodiscard]] Value constant_value(const std::string& file, const std::string& name, ValueType type,
                                   const Expression* definition, std::span<const Value> constants,
                                   const ConstantValues& given);

/// Replaces constants by their values and folds every part that reads no variable (errors in a part that
/// is evaluated are reported as evaluate() does); simplifies true & x, false | x, ? : on a literal.
bool fold(Expression& e, std::span<const Value> constants, EvaluationError& error);

/// fold() of a copy, made without copying what folding throws away (the rest of a conjunction once one
/// operand is false, the branch a constant condition does not take).
bool folded_copy(const Expression& e, std::span<const Value> constants, Expression& out, EvaluationError& error);

/// A copy of the node itself (kind, operator, type, value, name, index, place, depth), without its operands.
[[nodiscard]] Expression node_without_operands(const Expression& e);

/// Calls f on every node (pre-order).
void visit(const Expression& e, const std::function<void(const Expression&)>& f);
void visit_mutable(Expression& e, const std::function<void(Expression&)>& f);

/// Whether the expression reads any variable.
[[nodiscard]] bool reads_variables(const Expression& e);
/// The variables an expression reads, each once, in order of first appearance.
[[nodiscard]] std::vector<std::int32_t> variables_read(const Expression& e);
/// The one variable e reads: its index; -1 when it reads none, -2 when it reads several (no allocation).
[[nodiscard]] std::int32_t single_variable(const Expression& e);
/// The value of `e` (which reads only `variable`) at each value low..high of it, as slots of e's type
/// (doubles in d, ints and booleans in i); false if one of them faults. `variables` sizes the state.
bool tabulate(const Expression& e, std::int32_t variable, std::int64_t low, std::int64_t high, std::size_t variables,
              std::vector<Slot>& out);

}  // namespace carepath::mdp::prism::detail
