// PRISM expression semantics: types (TypeCheck visitor), values (ExpressionBinaryOp/ExpressionFunc.evaluate in
// floating-point mode: addExact-style 32-bit integers, Math.round, Math.min/max on doubles), folding, printing.
#include "expression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace carepath::mdp::prism::detail {
namespace {

constexpr std::int64_t kIntMin = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kIntMax = std::numeric_limits<std::int32_t>::max();

bool numeric(ValueType t) {
  return t == ValueType::kInt || t == ValueType::kDouble;
}

int precedence(const Expression& e) {
  // Higher binds tighter (PRISM's order, lowest first).
  switch (e.kind) {
    case ExprKind::kIte:
      return 1;
    case ExprKind::kOr:
      return 4;
    case ExprKind::kAnd:
      return 5;
    case ExprKind::kUnary:
      return e.op == Operator::kNot ? 6 : 12;
    case ExprKind::kBinary:
      switch (e.op) {
        case Operator::kImplies:
          return 2;
        case Operator::kIff:
          return 3;
        case Operator::kEq:
        case Operator::kNe:
          return 7;
        case Operator::kLt:
        case Operator::kLe:
        case Operator::kGt:
        case Operator::kGe:
          return 8;
        case Operator::kAdd:
        case Operator::kSub:
          return 9;
        case Operator::kMul:
        case Operator::kDiv:
          return 10;
        case Operator::kPow:
          return 11;
        default:
          return 13;
      }
    default:
      return 13;
  }
}

const char* symbol(Operator op) {
  switch (op) {
    case Operator::kNot:
      return "!";
    case Operator::kNegate:
      return "-";
    case Operator::kImplies:
      return "=>";
    case Operator::kIff:
      return "<=>";
    case Operator::kEq:
      return "=";
    case Operator::kNe:
      return "!=";
    case Operator::kLt:
      return "<";
    case Operator::kLe:
      return "<=";
    case Operator::kGt:
      return ">";
    case Operator::kGe:
      return ">=";
    case Operator::kAdd:
      return "+";
    case Operator::kSub:
      return "-";
    case Operator::kMul:
      return "*";
    case Operator::kDiv:
      return "/";
    case Operator::kPow:
      return "^";
  }
  return "?";
}

void print(const Expression& e, const std::vector<std::string>* names, std::string& out);

void print_operand(const Expression& operand, int parent, bool tight, const std::vector<std::string>* names,
                   std::string& out) {
  const int p = precedence(operand);
  const bool parens = tight ? p <= parent : p < parent;
  if (parens) out += '(';
  print(operand, names, out);
  if (parens) out += ')';
}

void print(const Expression& e, const std::vector<std::string>* names, std::string& out) {
  switch (e.kind) {
    case ExprKind::kLiteral:
      out += e.value.to_string();
      return;
    case ExprKind::kIdentifier:
      out += e.name;
      return;
    case ExprKind::kConstant:
    case ExprKind::kVariable:
      if (!e.name.empty())
        out += e.name;
      else if (names != nullptr && e.variable >= 0 && static_cast<std::size_t>(e.variable) < names->size())
        out += (*names)[static_cast<std::size_t>(e.variable)];
      else {
        out += '#';
        out += std::to_string(e.variable);
      }
      return;
    case ExprKind::kLabel:
      out += '"';
      out += e.name;
      out += '"';
      return;
    case ExprKind::kUnary:
      out += symbol(e.op);
      print_operand(e.operands[0], precedence(e), false, names, out);
      return;
    case ExprKind::kBinary: {
      const int p = precedence(e);
      const bool right_assoc = e.op == Operator::kImplies || e.op == Operator::kPow;
      print_operand(e.operands[0], p, right_assoc, names, out);
      out += symbol(e.op);
      print_operand(e.operands[1], p, !right_assoc, names, out);
      return;
    }
    case ExprKind::kAnd:
    case ExprKind::kOr:
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        if (i > 0) out += e.kind == ExprKind::kAnd ? "&" : "|";
        print_operand(e.operands[i], precedence(e), true, names, out);
      }
      return;
    case ExprKind::kIte:
      print_operand(e.operands[0], 1, true, names, out);
      out += "?";
      print_operand(e.operands[1], 1, true, names, out);
      out += ":";
      print_operand(e.operands[2], 1, false, names, out);
      return;
    case ExprKind::kFunction:
      out += e.name + "(";
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        if (i > 0) out += ",";
        print(e.operands[i], names, out);
      }
      out += ")";
      return;
  }
}

[[noreturn]] void type_error(const std::string& file, const Expression& e, const std::string& problem) {
  throw LanguageError(file, e.position.line, e.position.column, problem);
}

std::string quoted(const Expression& e) {
  std::string s(1, '"');
  s += to_string(e);
  s += '"';
  return s;
}

}  // namespace

std::string to_string(const Expression& e, const std::vector<std::string>* variable_names) {
  std::string out;
  print(e, variable_names, out);
  return out;
}

void visit(const Expression& e, const std::function<void(const Expression&)>& f) {
  f(e);
  for (const auto& o : e.operands) visit(o, f);
}

void visit_mutable(Expression& e, const std::function<void(Expression&)>& f) {
  f(e);
  for (auto& o : e.operands) visit_mutable(o, f);
}

namespace {
void single_variable_into(const Expression& e, std::int32_t& found) {
  if (found == -2) return;
  if (e.kind == ExprKind::kVariable) {
    if (found == -1)
      found = e.variable;
    else if (found != e.variable)
      found = -2;
    return;
  }
  for (const auto& o : e.operands) single_variable_into(o, found);
}
}  // namespace

std::int32_t single_variable(const Expression& e) {
  std::int32_t found = -1;
  single_variable_into(e, found);
  return found;
}

std::vector<std::int32_t> variables_read(const Expression& e) {
  std::vector<std::int32_t> out;
  visit(e, [&](const Expression& x) {
    if (x.kind == ExprKind::kVariable && std::find(out.begin(), out.end(), x.variable) == out.end())
      out.push_back(x.variable);
  });
  return out;
}

namespace {

// The common guard parts, tabulated without the interpreter: `x OP c` or `c OP x` for an integer literal c,
// `b` and `!b` for the variable itself. Gives false when e has another shape.
bool tabulate_simple(const Expression& e, std::int32_t variable, std::int64_t low, std::int64_t high,
                     std::vector<Slot>& out) {
  auto is_var = [&](const Expression& x) { return x.kind == ExprKind::kVariable && x.variable == variable; };
  auto fill = [&](auto&& holds) {
    out.clear();
    out.reserve(static_cast<std::size_t>(high - low + 1));
    for (std::int64_t v = low; v <= high; ++v) out.push_back(Slot{holds(v) ? 1 : 0});
    return true;
  };
  if (e.type != ValueType::kBool) return false;
  if (is_var(e)) return fill([](std::int64_t v) { return v != 0; });
  if (e.kind == ExprKind::kUnary && e.op == Operator::kNot && is_var(e.operands[0]))
    return fill([](std::int64_t v) { return v == 0; });
  if (e.kind != ExprKind::kBinary || e.operands.size() != 2) return false;
  const Expression& a = e.operands[0];
  const Expression& b = e.operands[1];
  const bool var_left = is_var(a) && b.is_literal() && b.value.type == ValueType::kInt;
  const bool var_right = is_var(b) && a.is_literal() && a.value.type == ValueType::kInt;
  if (!var_left && !var_right) return false;
  const std::int64_t c = var_left ? b.value.integer : a.value.integer;
  Operator op = e.op;
  if (var_right) {  // c OP x is x OP' c
    switch (op) {
      case Operator::kLt:
        op = Operator::kGt;
        break;
      case Operator::kLe:
        op = Operator::kGe;
        break;
      case Operator::kGt:
        op = Operator::kLt;
        break;
      case Operator::kGe:
        op = Operator::kLe;
        break;
      default:
        break;
    }
  }
  switch (op) {
    case Operator::kEq:
      return fill([c](std::int64_t v) { return v == c; });
    case Operator::kNe:
      return fill([c](std::int64_t v) { return v != c; });
    case Operator::kLt:
      return fill([c](std::int64_t v) { return v < c; });
    case Operator::kLe:
      return fill([c](std::int64_t v) { return v <= c; });
    case Operator::kGt:
      return fill([c](std::int64_t v) { return v > c; });
    case Operator::kGe:
      return fill([c](std::int64_t v) { return v >= c; });
    default:
      return false;
  }
}

}  // namespace

bool tabulate(const Expression& e, std::int32_t variable, std::int64_t low, std::int64_t high, std::size_t variables,
              std::vector<Slot>& out) {
  if (tabulate_simple(e, variable, low, high, out)) return true;
  std::vector<std::int32_t> state(variables, 0);
  out.clear();
  for (std::int64_t v = low; v <= high; ++v) {
    state[static_cast<std::size_t>(variable)] = static_cast<std::int32_t>(v);
    Value value;
    EvaluationError error;
    if (!evaluate(e, {}, state, value, error)) return false;
    Slot s{0};
    if (e.type == ValueType::kDouble)
      s.d = value.to_double();
    else
      s.i = value.integer;
    out.push_back(s);
  }
  return true;
}

bool reads_variables(const Expression& e) {
  if (e.kind == ExprKind::kVariable || e.kind == ExprKind::kLabel) return true;
  for (const auto& o : e.operands) {
    if (reads_variables(o)) return true;
  }
  return false;
}

void type_check(Expression& e, const TypeContext& context, const std::string& file) {
  for (auto& o : e.operands) type_check(o, context, file);
  auto operand_type = [&](std::size_t i) { return e.operands[i].type; };
  switch (e.kind) {
    case ExprKind::kLiteral:
      e.type = e.value.type;
      return;
    case ExprKind::kIdentifier:
      type_error(file, e, "unknown name '" + e.name + "'");
    case ExprKind::kVariable:
      e.type = context.variable_type(e.variable);
      return;
    case ExprKind::kConstant:
      e.type = context.constant_type(e.variable);
      return;
    case ExprKind::kLabel:
      e.type = ValueType::kBool;
      return;
    case ExprKind::kUnary:
      if (e.op == Operator::kNot) {
        if (operand_type(0) != ValueType::kBool)
          type_error(
              file, e,
              "'!' needs a boolean, but " + quoted(e.operands[0]) + " is " + std::string(type_name(operand_type(0))));
        e.type = ValueType::kBool;
      } else {
        if (!numeric(operand_type(0)))
          type_error(file, e, "'-' needs a number, but " + quoted(e.operands[0]) + " is a boolean");
        e.type = operand_type(0);
      }
      return;
    case ExprKind::kAnd:
    case ExprKind::kOr:
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        if (operand_type(i) != ValueType::kBool) {
          type_error(file, e.operands[i],
                     std::string(e.kind == ExprKind::kAnd ? "'&'" : "'|'") + " needs booleans, but " +
                         quoted(e.operands[i]) + " is " + std::string(type_name(operand_type(i))));
        }
      }
      e.type = ValueType::kBool;
      return;
    case ExprKind::kBinary: {
      const ValueType a = operand_type(0), b = operand_type(1);
      const std::string op = std::string("'") + symbol(e.op) + "'";
      switch (e.op) {
        case Operator::kImplies:
        case Operator::kIff:
          if (a != ValueType::kBool || b != ValueType::kBool) type_error(file, e, op + " needs booleans on both sides");
          e.type = ValueType::kBool;
          return;
        case Operator::kEq:
        case Operator::kNe:
          if ((a == ValueType::kBool) != (b == ValueType::kBool)) {
            type_error(file, e,
                       "cannot compare " + quoted(e.operands[0]) + " (" + std::string(type_name(a)) + ") with " +
                           quoted(e.operands[1]) + " (" + std::string(type_name(b)) + ")");
          }
          e.type = ValueType::kBool;
          return;
        case Operator::kLt:
        case Operator::kLe:
        case Operator::kGt:
        case Operator::kGe:
          if (!numeric(a) || !numeric(b)) type_error(file, e, op + " compares numbers, not booleans");
          e.type = ValueType::kBool;
          return;
        case Operator::kAdd:
        case Operator::kSub:
        case Operator::kMul:
        case Operator::kPow:
          if (!numeric(a) || !numeric(b)) type_error(file, e, op + " needs numbers, not booleans");
          e.type = (a == ValueType::kInt && b == ValueType::kInt) ? ValueType::kInt : ValueType::kDouble;
          return;
        case Operator::kDiv:
          if (!numeric(a) || !numeric(b)) type_error(file, e, op + " needs numbers, not booleans");
          e.type = ValueType::kDouble;
          return;
        default:
          break;
      }
      return;
    }
    case ExprKind::kIte: {
      if (operand_type(0) != ValueType::kBool)
        type_error(file, e.operands[0], "the condition of '? :' must be a boolean");
      const ValueType a = operand_type(1), b = operand_type(2);
      if ((a == ValueType::kBool) != (b == ValueType::kBool))
        type_error(file, e,
                   "the two branches of '? :' have different types (" + std::string(type_name(a)) + ", " +
                       std::string(type_name(b)) + ")");
      e.type = a == ValueType::kBool
                   ? ValueType::kBool
                   : (a == ValueType::kInt && b == ValueType::kInt ? ValueType::kInt : ValueType::kDouble);
      return;
    }
    case ExprKind::kFunction: {
      bool all_int = true;
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        if (!numeric(operand_type(i)))
          type_error(file, e.operands[i], "the arguments of " + e.name + " must be numbers, not booleans");
        all_int = all_int && operand_type(i) == ValueType::kInt;
      }
      switch (e.function) {
        case Function::kMin:
        case Function::kMax:
        case Function::kPow:
          e.type = all_int ? ValueType::kInt : ValueType::kDouble;
          return;
        case Function::kFloor:
        case Function::kCeil:
        case Function::kRound:
          e.type = ValueType::kInt;
          return;
        case Function::kMod:
          if (!all_int) type_error(file, e, "mod takes integers");
          e.type = ValueType::kInt;
          return;
        case Function::kLog:
          e.type = ValueType::kDouble;
          return;
      }
      return;
    }
  }
}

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
  Expression result;
  result.kind = e.kind;
  result.op = e.op;
  result.function = e.function;
  result.type = e.type;
  result.value = e.value;
  result.name = e.name;
  result.variable = e.variable;
  result.position = e.position;
  result.depth = e.depth;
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
