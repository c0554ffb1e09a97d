// PRISM expression values (ExpressionBinaryOp/ExpressionFunc.evaluate in floating-point mode: addExact-style
// 32-bit integers, Math.round, Math.min/max on doubles): evaluation, casts and constant folding.
#include "expression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace carepath::mdp::prism::detail {

namespace {
constexpr std::int64_t kIntMin = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kIntMax = std::numeric_limits<std::int32_t>::max();
}  // namespace

Value cast_to(const Value& v, ValueType type) {
  if (type == ValueType::kDouble && v.type == ValueType::kInt) return Value::of_double(static_cast<double>(v.integer));
  return v;
}

namespace {

struct Evaluator {
  std::span<const Value> constants;
  std::span<const std::int32_t> state;
  EvaluationError& error;

  bool fail(const Expression& e, std::string problem) {
    error.position = e.position;
    error.problem = std::move(problem);
    return false;
  }
  bool checked_int(const Expression& e, double v, Value& out) {
    if (!(v >= static_cast<double>(kIntMin) && v <= static_cast<double>(kIntMax))) {
      return fail(
          e, "the value of " + to_string(e) + " (" + Value::of_double(v).to_string() + ") is not a 32-bit integer");
    }
    out = Value::of_int(static_cast<std::int64_t>(v));
    return true;
  }
  bool int_result(const Expression& e, std::int64_t v, Value& out) {
    if (v < kIntMin || v > kIntMax) return fail(e, "integer overflow evaluating " + to_string(e));
    out = Value::of_int(v);
    return true;
  }

  bool run(const Expression& e, Value& out) {
    switch (e.kind) {
      case ExprKind::kLiteral:
        out = e.value;
        return true;
      case ExprKind::kConstant:
        if (e.variable < 0 || static_cast<std::size_t>(e.variable) >= constants.size())
          return fail(e, "constant " + e.name + " has no value");
        out = cast_to(constants[static_cast<std::size_t>(e.variable)], e.type);
        return true;
      case ExprKind::kVariable: {
        if (e.variable < 0 || static_cast<std::size_t>(e.variable) >= state.size())
          return fail(e, "'" + e.name + "' is a variable; a constant expression is needed here");
        const std::int32_t v = state[static_cast<std::size_t>(e.variable)];
        out = e.type == ValueType::kBool ? Value::of_bool(v != 0) : Value::of_int(v);
        return true;
      }
      case ExprKind::kIdentifier:
        return fail(e, "unknown name '" + e.name + "'");
      case ExprKind::kLabel:
        return fail(e, "a label cannot be evaluated here");
      case ExprKind::kUnary: {
        Value a;
        if (!run(e.operands[0], a)) return false;
        if (e.op == Operator::kNot) {
          out = Value::of_bool(a.integer == 0);
          return true;
        }
        if (a.type == ValueType::kDouble) {
          out = Value::of_double(-a.real);
          return true;
        }
        return int_result(e, -a.integer, out);
      }
      case ExprKind::kAnd:
        for (const auto& o : e.operands) {
          Value a;
          if (!run(o, a)) return false;
          if (a.integer == 0) {
            out = Value::of_bool(false);
            return true;
          }
        }
        out = Value::of_bool(true);
        return true;
      case ExprKind::kOr:
        for (const auto& o : e.operands) {
          Value a;
          if (!run(o, a)) return false;
          if (a.integer != 0) {
            out = Value::of_bool(true);
            return true;
          }
        }
        out = Value::of_bool(false);
        return true;
      case ExprKind::kIte: {
        Value c;
        if (!run(e.operands[0], c)) return false;
        if (!run(e.operands[c.integer != 0 ? 1 : 2], out)) return false;
        out = cast_to(out, e.type);
        return true;
      }
      case ExprKind::kBinary:
        return binary(e, out);
      case ExprKind::kFunction:
        return function(e, out);
      case ExprKind::kOperator:
        return fail(e, "a property operator (" + e.name + ") cannot be evaluated here");
    }
    return fail(e, "cannot evaluate");
  }

  bool binary(const Expression& e, Value& out) {
    Value a;
    if (!run(e.operands[0], a)) return false;
    if (e.op == Operator::kImplies) {
      if (a.integer == 0) {
        out = Value::of_bool(true);
        return true;
      }
      return run(e.operands[1], out);
    }
    Value b;
    if (!run(e.operands[1], b)) return false;
    const bool ints = a.type != ValueType::kDouble && b.type != ValueType::kDouble;
    const double x = a.to_double(), y = b.to_double();
    switch (e.op) {
      case Operator::kIff:
        out = Value::of_bool((a.integer != 0) == (b.integer != 0));
        return true;
      case Operator::kEq:
        out = Value::of_bool(ints ? a.integer == b.integer : x == y);
        return true;
      case Operator::kNe:
        out = Value::of_bool(ints ? a.integer != b.integer : x != y);
        return true;
      case Operator::kLt:
        out = Value::of_bool(ints ? a.integer < b.integer : x < y);
        return true;
      case Operator::kLe:
        out = Value::of_bool(ints ? a.integer <= b.integer : x <= y);
        return true;
      case Operator::kGt:
        out = Value::of_bool(ints ? a.integer > b.integer : x > y);
        return true;
      case Operator::kGe:
        out = Value::of_bool(ints ? a.integer >= b.integer : x >= y);
        return true;
      case Operator::kAdd:
        if (ints) return int_result(e, a.integer + b.integer, out);
        out = Value::of_double(x + y);
        return true;
      case Operator::kSub:
        if (ints) return int_result(e, a.integer - b.integer, out);
        out = Value::of_double(x - y);
        return true;
      case Operator::kMul:
        if (ints) return int_result(e, a.integer * b.integer, out);
        out = Value::of_double(x * y);
        return true;
      case Operator::kDiv:
        out = Value::of_double(x / y);
        return true;
      case Operator::kPow:
        return power(e, a, b, out);
      default:
        break;
    }
    return fail(e, "cannot evaluate");
  }

  bool power(const Expression& e, const Value& a, const Value& b, Value& out) {
    if (e.type == ValueType::kInt) {
      if (b.integer < 0)
        return fail(e, "negative exponent in the integer power " + to_string(e) + " (write a double base, e.g. 2.0)");
      const double p = std::pow(static_cast<double>(a.integer), static_cast<double>(b.integer));
      if (!(p >= static_cast<double>(kIntMin) && p <= static_cast<double>(kIntMax)))
        return fail(e, "integer overflow evaluating " + to_string(e));
      out = Value::of_int(static_cast<std::int64_t>(p));
      return true;
    }
    out = Value::of_double(std::pow(a.to_double(), b.to_double()));
    return true;
  }

  bool function(const Expression& e, Value& out) {
    Value a;
    if (!run(e.operands[0], a)) return false;
    switch (e.function) {
      case Function::kFloor:
        return checked_int(e, std::floor(a.to_double()), out);
      case Function::kCeil:
        return checked_int(e, std::ceil(a.to_double()), out);
      case Function::kRound: {
        // Java's Math.round: floor(x + 1/2) computed exactly (x - floor(x) is exact for doubles).
        const double x = a.to_double();
        const double f = std::floor(x);
        return checked_int(e, x - f >= 0.5 ? f + 1.0 : f, out);
      }
      case Function::kMin:
      case Function::kMax: {
        const bool is_min = e.function == Function::kMin;
        Value best = cast_to(a, e.type);
        for (std::size_t i = 1; i < e.operands.size(); ++i) {
          Value v;
          if (!run(e.operands[i], v)) return false;
          v = cast_to(v, e.type);
          if (e.type == ValueType::kInt) {
            if (is_min ? v.integer < best.integer : v.integer > best.integer) best = v;
          } else if (std::isnan(best.real) || std::isnan(v.real)) {
            best = Value::of_double(std::numeric_limits<double>::quiet_NaN());  // Math.min/max propagate NaN
          } else if (is_min ? (v.real < best.real || (v.real == best.real && std::signbit(v.real)))
                            : (v.real > best.real || (v.real == best.real && !std::signbit(v.real)))) {
            best = v;
          }
        }
        out = best;
        return true;
      }
      case Function::kPow: {
        Value b;
        if (!run(e.operands[1], b)) return false;
        return power(e, a, b, out);
      }
      case Function::kMod: {
        Value b;
        if (!run(e.operands[1], b)) return false;
        if (b.integer <= 0)
          return fail(e, "mod with a non-positive divisor (" + std::to_string(b.integer) + ") in " + to_string(e));
        const std::int64_t r = a.integer % b.integer;
        out = Value::of_int(r < 0 ? r + b.integer : r);
        return true;
      }
      case Function::kLog: {
        Value b;
        if (!run(e.operands[1], b)) return false;
        const double base = b.to_double();
        if (base <= 0.0 || base == 1.0 || std::isinf(base) || std::isnan(base)) {
          out = Value::of_double(std::numeric_limits<double>::quiet_NaN());
        } else {
          out = Value::of_double(std::log(a.to_double()) / std::log(base));
        }
        return true;
      }
    }
    return fail(e, "cannot evaluate");
  }
};

}  // namespace

bool evaluate(const Expression& e, std::span<const Value> constants, std::span<const std::int32_t> state, Value& out,
              EvaluationError& error) {
  Evaluator ev{constants, state, error};
  return ev.run(e, out);
}

namespace {
bool fold_node(Expression& e, std::span<const Value> constants, EvaluationError& error);
}  // namespace

bool fold(Expression& e, std::span<const Value> constants, EvaluationError& error) {
  for (auto& o : e.operands) {
    if (!fold(o, constants, error)) return false;
  }
  return fold_node(e, constants, error);
}

namespace {

// Folds the node itself, its operands being folded already.
bool fold_node(Expression& e, std::span<const Value> constants, EvaluationError& error) {
  if (e.kind == ExprKind::kConstant) {
    Value v;
    Evaluator ev{constants, {}, error};
    if (!ev.run(e, v)) return false;
    const Position at = e.position;
    e = Expression::literal(v, at);
    return true;
  }
  if (e.kind == ExprKind::kLiteral || e.kind == ExprKind::kVariable || e.kind == ExprKind::kLabel) return true;
  // Boolean simplifications that keep the expression's meaning for every state.
  if (e.kind == ExprKind::kAnd || e.kind == ExprKind::kOr) {
    const bool is_and = e.kind == ExprKind::kAnd;
    std::vector<Expression> kept;
    for (auto& o : e.operands) {
      if (o.is_literal()) {
        if ((o.value.integer != 0) != is_and) {  // false in a conjunction, true in a disjunction
          e = Expression::literal(Value::of_bool(!is_and), e.position);
          return true;
        }
        continue;  // true in a conjunction, false in a disjunction: drop
      }
      kept.push_back(std::move(o));
    }
    if (kept.empty()) {
      e = Expression::literal(Value::of_bool(is_and), e.position);
      return true;
    }
    if (kept.size() == 1) {
      e = std::move(kept.front());
      return true;
    }
    e.operands = std::move(kept);
    return true;
  }
  if (e.kind == ExprKind::kIte && e.operands[0].is_literal()) {
    // The chosen branch keeps its own type: every consumer promotes an int operand where it needs a double.
    Expression chosen = std::move(e.operands[e.operands[0].value.integer != 0 ? 1 : 2]);
    e = std::move(chosen);
    return true;
  }
  for (const auto& o : e.operands) {
    if (!o.is_literal()) return true;
  }
  Value v;
  Evaluator ev{constants, {}, error};
  if (!ev.run(e, v)) return false;
  const Position at = e.position;
  const ValueType type = e.type;
  e = Expression::literal(cast_to(v, type), at);
  return true;
}

}  // namespace

Value constant_value(const std::string& file, const std::string& name, ValueType type, const Expression* definition,
                     std::span<const Value> constants, const ConstantValues& given) {
  Value v;
  if (definition != nullptr) {
    EvaluationError error;
    if (!evaluate(*definition, constants, {}, v, error)) {
      throw LanguageError(file, error.position.line, error.position.column,
                          error.problem + " (in the definition of constant " + name + ")");
    }
    return cast_to(v, type);
  }
  const auto it = given.find(name);
  if (it == given.end()) {
    throw std::invalid_argument("constant " + name + " (" + std::string(type_name(type)) + ") of " + file +
                                " has no value: give it with --const " + name + "=VALUE");
  }
  v = it->second;
  if (!(v.type == type || (type == ValueType::kDouble && v.type == ValueType::kInt))) {
    throw std::invalid_argument("constant " + name + " of " + file + " is declared " + std::string(type_name(type)) +
                                ", but is given " + v.to_string() + " (" + std::string(type_name(v.type)) + ")");
  }
  return cast_to(v, type);
}

Expression node_without_operands(const Expression& e) {
  Expression node;
  node.kind = e.kind;
  node.op = e.op;
  node.function = e.function;
  node.type = e.type;
  node.value = e.value;
  node.name = e.name;
  node.variable = e.variable;
  node.position = e.position;
  node.depth = e.depth;
  return node;
}

bool folded_copy(const Expression& e, std::span<const Value> constants, Expression& out, EvaluationError& error) {
  switch (e.kind) {
    case ExprKind::kLiteral:
    case ExprKind::kVariable:
    case ExprKind::kLabel:
    case ExprKind::kIdentifier:
      out = e;
      return true;
    case ExprKind::kConstant: {
      Value v;
      Evaluator ev{constants, {}, error};
      if (!ev.run(e, v)) return false;
      out = Expression::literal(v, e.position);
      return true;
    }
    case ExprKind::kAnd:
    case ExprKind::kOr: {
      const bool is_and = e.kind == ExprKind::kAnd;
      Expression result;
      result.kind = e.kind;
      result.type = e.type;
      result.position = e.position;
      result.depth = e.depth;
      for (const auto& o : e.operands) {
        Expression f;
        if (!folded_copy(o, constants, f, error)) return false;
        if (f.is_literal()) {
          if ((f.value.integer != 0) != is_and) {  // false in a conjunction, true in a disjunction: decides it
            out = Expression::literal(Value::of_bool(!is_and), e.position);
            return true;
          }
          continue;
        }
        result.operands.push_back(std::move(f));
      }
      if (result.operands.empty()) {
        out = Expression::literal(Value::of_bool(is_and), e.position);
      } else if (result.operands.size() == 1) {
        out = std::move(result.operands.front());
      } else {
        out = std::move(result);
      }
      return true;
    }
    case ExprKind::kIte: {
      Expression condition;
      if (!folded_copy(e.operands[0], constants, condition, error)) return false;
      if (condition.is_literal())
        return folded_copy(e.operands[condition.value.integer != 0 ? 1 : 2], constants, out, error);
      break;
    }
    default:
      break;
  }
  // The rest: fold the operands, then the node (as fold() does).
  Expression result = node_without_operands(e);
  result.operands.reserve(e.operands.size());
  for (const auto& o : e.operands) {
    Expression f;
    if (!folded_copy(o, constants, f, error)) return false;
    result.operands.push_back(std::move(f));
  }
  if (!fold_node(result, constants, error)) return false;  // its operands are folded already
  out = std::move(result);
  return true;
}

}  // namespace carepath::mdp::prism::detail
