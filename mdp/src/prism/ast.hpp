// Internal: the syntax tree of a PRISM model file and of PRISM expressions, as the parser builds it and the
// checker (model_definition.cpp) resolves it: names to constants, variables and formulas, types attached.
#pragma once

#include <carepath/mdp/prism_language.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace carepath::mdp::prism::detail {

struct Position {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

enum class ExprKind : std::uint8_t {
  kLiteral,     ///< value
  kIdentifier,  ///< name, before resolution (a constant, a formula or a variable)
  kVariable,    ///< resolved: index into the model's variable table
  kConstant,    ///< resolved: index into the model's constants (replaced by its value when the model is built)
  kLabel,       ///< "name" (properties only)
  kUnary,       ///< op kNot or kNegate, one operand
  kBinary,      ///< two operands
  kAnd,         ///< n-ary conjunction (chains of & are flat, so long guards do not nest deeply)
  kOr,          ///< n-ary disjunction
  kIte,         ///< c ? a : b
  kFunction,    ///< function, operands
  kOperator,    ///< a property operator (P, R, S, filter; properties only): `variable` indexes the properties
                ///< file's operator table, operands hold its sub-expressions
};

enum class Operator : std::uint8_t {
  kNot,
  kNegate,
  kImplies,
  kIff,
  kEq,
  kNe,
  kLt,
  kLe,
  kGt,
  kGe,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow
};
enum class Function : std::uint8_t { kMin, kMax, kFloor, kCeil, kRound, kPow, kMod, kLog };

struct Expression {
  ExprKind kind = ExprKind::kLiteral;
  Operator op = Operator::kNot;
  Function function = Function::kMin;
  ValueType type = ValueType::kInt;  ///< set for literals by the parser, for the rest by the checker
  Value value;                       ///< kLiteral
  std::string name;                  ///< kIdentifier, kLabel; kFunction as written
  std::int32_t variable = -1;        ///< kVariable: the variable; kConstant: the constant
  std::vector<Expression> operands;
  Position position;
  std::uint32_t depth = 1;  ///< of the tree below (set by the parser, which refuses trees too deep)

  [[nodiscard]] static Expression literal(Value v, Position at) {
    Expression e;
    e.kind = ExprKind::kLiteral;
    e.type = v.type;
    e.value = v;
    e.position = at;
    return e;
  }
  [[nodiscard]] bool is_literal() const noexcept { return kind == ExprKind::kLiteral; }
  [[nodiscard]] bool is_true() const noexcept {
    return kind == ExprKind::kLiteral && type == ValueType::kBool && value.integer != 0;
  }
  [[nodiscard]] bool is_false() const noexcept {
    return kind == ExprKind::kLiteral && type == ValueType::kBool && value.integer == 0;
  }
};

/// The expression as PRISM would print it (for messages): operators spaced as in PRISM's toString.
[[nodiscard]] std::string to_string(const Expression& e, const std::vector<std::string>* variable_names = nullptr);

struct ConstantDecl {
  std::string name;
  ValueType type = ValueType::kInt;
  std::optional<Expression> value;
  Position position;
};

struct NamedExpression {  ///< formula NAME = e; and label "NAME" = e;
  std::string name;
  Expression expression;
  Position position;
};

struct VariableDecl {
  std::string name;
  enum class Kind : std::uint8_t { kRange, kBool, kUnboundedInt, kClock } kind = Kind::kRange;
  std::optional<Expression> low, high;  ///< kRange
  std::optional<Expression> init;
  Position position;
};

struct Assignment {
  std::string variable;
  std::int32_t variable_index = -1;  ///< resolved
  Expression value;
  Position position;
};

struct Update {
  std::optional<Expression> probability;  ///< empty: probability (or rate) 1
  std::vector<Assignment> assignments;    ///< empty for "true"
  Position position;
};

struct Command {
  std::string action;  ///< empty when unlabelled
  Expression guard;
  std::vector<Update> updates;
  Position position;
  std::string_view text;  ///< the command as written, for messages (into ModelFile::source)
};

struct Module {
  std::string name;
  std::vector<VariableDecl> variables;
  std::vector<Command> commands;
  Position position;
  bool has_invariant = false;
  // A renamed module ("module M2 = M1 [a=b, ...] endmodule") until the checker expands it:
  std::string base;
  std::vector<std::pair<std::string, std::string>> renames;
  std::vector<Position> rename_positions;
  Position base_position;
  [[nodiscard]] bool is_renamed() const noexcept { return !base.empty(); }
};

struct RewardItem {
  bool transition = false;  ///< "[a] guard : value" (the action may be empty: "[] guard : value")
  std::string action;
  Expression guard;
  Expression value;
  Position position;
};

struct RewardStructDecl {
  std::string name;  ///< empty when unnamed
  std::vector<RewardItem> items;
  Position position;
};

/// system ... endsystem: PRISM's process-algebra operators over modules.
struct SystemExpr {
  enum class Kind : std::uint8_t {
    kModule,
    kReference,
    kFullParallel,
    kInterleaved,
    kParallel,
    kHide,
    kRename
  } kind = Kind::kModule;
  std::string name;                  ///< kModule, kReference
  std::vector<SystemExpr> operands;  ///< kFullParallel, kInterleaved: n; kParallel: 2; kHide, kRename: 1
  std::vector<std::string> actions;  ///< kParallel (synchronised), kHide (hidden)
  std::vector<std::pair<std::string, std::string>> renames;  ///< kRename: {a<-b} as (a, b)
  Position position;
};

enum class ModelKeyword : std::uint8_t { kDtmc, kCtmc, kMdp, kPta, kPomdp, kPopta };

struct ModelFile {
  std::string name;                           ///< the file, for messages
  std::shared_ptr<const std::string> source;  ///< the text (commands' texts are views into it)
  std::optional<ModelKeyword> keyword;
  Position keyword_position;
  std::vector<ConstantDecl> constants;
  std::vector<NamedExpression> formulas;
  std::vector<NamedExpression> labels;
  std::vector<VariableDecl> globals;
  std::vector<Module> modules;
  std::vector<RewardStructDecl> rewards;
  std::optional<Expression> init;
  Position init_position;
  std::optional<SystemExpr> system;
  Position system_position;
  bool has_observables = false;
  Position observables_position;
};

}  // namespace carepath::mdp::prism::detail
