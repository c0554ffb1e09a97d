// PRISM expression semantics: types (TypeCheck visitor), printing, visiting and the variables an expression
// reads (values and folding: expression_evaluation.cpp).
#include "expression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace carepath::mdp::prism::detail {
namespace {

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
    case ExprKind::kOperator:
      out += e.name;  // the operator as written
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
  if (e.kind == ExprKind::kVariable || e.kind == ExprKind::kLabel || e.kind == ExprKind::kOperator) return true;
  for (const auto& o : e.operands) {
    if (reads_variables(o)) return true;
  }
  return false;
}

namespace {

// The type of each kind of node, its operands' types known (type_check's cases).
void type_unary(Expression& e, const std::string& file) {
  if (e.op == Operator::kNot) {
    if (e.operands[0].type != ValueType::kBool)
      type_error(
          file, e,
          "'!' needs a boolean, but " + quoted(e.operands[0]) + " is " + std::string(type_name(e.operands[0].type)));
    e.type = ValueType::kBool;
  } else {
    if (!numeric(e.operands[0].type))
      type_error(file, e, "'-' needs a number, but " + quoted(e.operands[0]) + " is a boolean");
    e.type = e.operands[0].type;
  }
}

void type_and_or(Expression& e, const std::string& file) {
  for (std::size_t i = 0; i < e.operands.size(); ++i) {
    if (e.operands[i].type != ValueType::kBool) {
      type_error(file, e.operands[i],
                 std::string(e.kind == ExprKind::kAnd ? "'&'" : "'|'") + " needs booleans, but " +
                     quoted(e.operands[i]) + " is " + std::string(type_name(e.operands[i].type)));
    }
  }
  e.type = ValueType::kBool;
}

void type_binary(Expression& e, const std::string& file) {
  const ValueType a = e.operands[0].type, b = e.operands[1].type;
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
}

void type_ite(Expression& e, const std::string& file) {
  if (e.operands[0].type != ValueType::kBool)
    type_error(file, e.operands[0], "the condition of '? :' must be a boolean");
  const ValueType a = e.operands[1].type, b = e.operands[2].type;
  if ((a == ValueType::kBool) != (b == ValueType::kBool))
    type_error(file, e,
               "the two branches of '? :' have different types (" + std::string(type_name(a)) + ", " +
                   std::string(type_name(b)) + ")");
  e.type = a == ValueType::kBool
               ? ValueType::kBool
               : (a == ValueType::kInt && b == ValueType::kInt ? ValueType::kInt : ValueType::kDouble);
}

void type_function(Expression& e, const std::string& file) {
  bool all_int = true;
  for (std::size_t i = 0; i < e.operands.size(); ++i) {
    if (!numeric(e.operands[i].type))
      type_error(file, e.operands[i], "the arguments of " + e.name + " must be numbers, not booleans");
    all_int = all_int && e.operands[i].type == ValueType::kInt;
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
}

}  // namespace

void type_check(Expression& e, const TypeContext& context, const std::string& file) {
  for (auto& o : e.operands) type_check(o, context, file);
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
      type_unary(e, file);
      return;
    case ExprKind::kAnd:
    case ExprKind::kOr:
      type_and_or(e, file);
      return;
    case ExprKind::kBinary:
      type_binary(e, file);
      return;
    case ExprKind::kIte:
      type_ite(e, file);
      return;
    case ExprKind::kFunction:
      type_function(e, file);
      return;
    case ExprKind::kOperator:
      if (!context.operator_type)
        type_error(file, e, "a property operator (" + e.name + ") is only allowed in properties");
      e.type = context.operator_type(e);
      return;
  }
}

}  // namespace carepath::mdp::prism::detail
