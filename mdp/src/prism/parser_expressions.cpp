// The expression grammar of PRISM (PrismParser.jj), by precedence climbing, lowest first:
// ? : (right), => (right), <=>, |, &, !, = !=, < <= > >=, + -, * /, ^ (right), unary -; functions and literals.
#include "parser.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <limits>

namespace carepath::mdp::prism::detail {

Expression Parser::parse_single_expression() {
  Expression e = parse_expression(false);
  if (!next_is(Token::kEnd)) fail_here("unexpected " + describe(peek()) + " after the expression");
  return e;
}

Expression Parser::parse_expression(bool labels_allowed) {
  const bool saved = labels_allowed_;
  labels_allowed_ = labels_allowed;
  Expression e = parse_ite();
  labels_allowed_ = saved;
  return e;
}

Expression Parser::parse_ite() {
  const Position at = position_of(peek());
  enter(at);
  Expression condition = parse_binary(kImpliesLevel);
  if (accept(Token::kQuestion)) {
    Expression then = parse_binary(kImpliesLevel);
    expect(Token::kColon, "in '? :'");
    Expression otherwise = parse_ite();
    Expression e;
    e.kind = ExprKind::kIte;
    e.position = at;
    e.operands.reserve(3);
    e.operands.push_back(std::move(condition));
    e.operands.push_back(std::move(then));
    e.operands.push_back(std::move(otherwise));
    set_depth(e);
    leave();
    return e;
  }
  leave();
  return condition;
}

namespace {

// PRISM's binary operators by level, lowest first (PrismParser.jj: ExpressionImplies ... ExpressionPower);
// ! sits between & and =, unary minus above ^.
struct BinaryOperator {
  int level = -1;
  ExprKind kind = ExprKind::kBinary;
  Operator op = Operator::kAdd;
  bool right_associative = false;
};

BinaryOperator binary_operator(Token t) {
  switch (t) {
    case Token::kImplies:
      return {0, ExprKind::kBinary, Operator::kImplies, true};
    case Token::kIff:
      return {1, ExprKind::kBinary, Operator::kIff, false};
    case Token::kOr:
      return {2, ExprKind::kOr, Operator::kAdd, false};
    case Token::kAnd:
      return {3, ExprKind::kAnd, Operator::kAdd, false};
    case Token::kEq:
      return {5, ExprKind::kBinary, Operator::kEq, false};
    case Token::kNe:
      return {5, ExprKind::kBinary, Operator::kNe, false};
    case Token::kLt:
      return {6, ExprKind::kBinary, Operator::kLt, false};
    case Token::kLe:
      return {6, ExprKind::kBinary, Operator::kLe, false};
    case Token::kGt:
      return {6, ExprKind::kBinary, Operator::kGt, false};
    case Token::kGe:
      return {6, ExprKind::kBinary, Operator::kGe, false};
    case Token::kPlus:
      return {7, ExprKind::kBinary, Operator::kAdd, false};
    case Token::kMinus:
      return {7, ExprKind::kBinary, Operator::kSub, false};
    case Token::kTimes:
      return {8, ExprKind::kBinary, Operator::kMul, false};
    case Token::kDivide:
      return {8, ExprKind::kBinary, Operator::kDiv, false};
    case Token::kPower:
      return {9, ExprKind::kBinary, Operator::kPow, true};
    default:
      return {};
  }
}

constexpr int kNotLevel = 4;      // the operand of ! starts at = (so !a=b is !(a=b), as in PRISM)
constexpr int kNegateLevel = 10;  // the operand of unary minus is a basic expression (so -a^b is (-a)^b)

}  // namespace

void Parser::set_depth(Expression& e) {
  std::uint32_t d = 0;
  for (const auto& o : e.operands) d = std::max(d, o.depth);
  e.depth = d + 1;
  if (e.depth > kMaxDepth)
    fail_at(e.position, "expression nested more than " + std::to_string(kMaxDepth) + " levels deep");
}

// Precedence climbing over the binary operators of level `min_level` and above: an operand, then operators
// as long as they bind at least as tightly; & and | chains become one n-ary node.
Expression Parser::parse_binary(int min_level) {
  const Position at = position_of(peek());
  Expression left = parse_prefix(min_level);
  for (;;) {
    const BinaryOperator op = binary_operator(peek().token);
    if (op.level < min_level) return left;
    take();
    Expression right = parse_binary(op.right_associative ? op.level : op.level + 1);
    if (op.kind == ExprKind::kAnd || op.kind == ExprKind::kOr) {
      if (left.kind != op.kind) {
        Expression e;
        e.kind = op.kind;
        e.position = at;
        e.operands.reserve(4);
        e.operands.push_back(std::move(left));
        left = std::move(e);
      }
      left.operands.push_back(std::move(right));
      set_depth(left);
      continue;
    }
    Expression e;
    e.kind = ExprKind::kBinary;
    e.op = op.op;
    e.position = at;
    e.operands.reserve(2);
    e.operands.push_back(std::move(left));
    e.operands.push_back(std::move(right));
    set_depth(e);
    left = std::move(e);
  }
}

// An operand at `level`: ! (below =) and unary minus (above ^) are prefixes; otherwise a basic expression.
Expression Parser::parse_prefix(int level) {
  if (at_not() && level <= kNotLevel) {
    const Position at = position_of(take());
    enter(at);
    Expression e;
    e.kind = ExprKind::kUnary;
    e.op = Operator::kNot;
    e.position = at;
    e.operands.push_back(parse_binary(kNotLevel));
    set_depth(e);
    leave();
    return e;
  }
  if (next_is(Token::kMinus)) {
    const Position at = position_of(take());
    enter(at);
    Expression e;
    e.kind = ExprKind::kUnary;
    e.op = Operator::kNegate;
    e.position = at;
    e.operands.push_back(parse_prefix(kNegateLevel));
    set_depth(e);
    leave();
    return e;
  }
  if (at_not()) fail_here("'!' cannot follow a comparison or arithmetic operator without parentheses");
  return parse_basic();
}

Expression Parser::parse_function(std::string name, Position at) {
  Expression e;
  e.kind = ExprKind::kFunction;
  e.name = std::move(name);
  e.position = at;
  if (e.name == "min")
    e.function = Function::kMin;
  else if (e.name == "max")
    e.function = Function::kMax;
  else if (e.name == "floor")
    e.function = Function::kFloor;
  else if (e.name == "ceil")
    e.function = Function::kCeil;
  else if (e.name == "round")
    e.function = Function::kRound;
  else if (e.name == "pow")
    e.function = Function::kPow;
  else if (e.name == "mod")
    e.function = Function::kMod;
  else if (e.name == "log")
    e.function = Function::kLog;
  else
    fail_at(at, "unknown function '" + e.name + "' (PRISM has min, max, floor, ceil, round, pow, mod, log)");
  e.operands.push_back(parse_expression(labels_allowed_));
  while (accept(Token::kComma)) e.operands.push_back(parse_expression(labels_allowed_));
  expect(Token::kRParen, "closing the function's arguments");
  const std::size_t n = e.operands.size();
  const bool unary = e.function == Function::kFloor || e.function == Function::kCeil || e.function == Function::kRound;
  const bool binary_only = e.function == Function::kPow || e.function == Function::kMod || e.function == Function::kLog;
  if ((unary && n != 1) || (binary_only && n != 2) ||
      ((e.function == Function::kMin || e.function == Function::kMax) && n < 2)) {
    fail_at(at, "function " + e.name + " takes " +
                    (unary         ? "one argument"
                     : binary_only ? "two arguments"
                                   : "two or more arguments") +
                    ", not " + std::to_string(n));
  }
  set_depth(e);
  return e;
}

Expression Parser::parse_basic() {
  const Lexeme& l = peek();
  const Position at = position_of(l);
  switch (l.token) {
    case Token::kInteger: {
      take();
      std::int64_t v = 0;
      const auto [ptr, ec] = std::from_chars(l.text.data(), l.text.data() + l.text.size(), v);
      if (ec != std::errc{} || ptr != l.text.data() + l.text.size() || v > std::numeric_limits<std::int32_t>::max()) {
        fail_at(at, "integer " + std::string(l.text) + " is too large (PRISM's integers are 32-bit)");
      }
      return Expression::literal(Value::of_int(v), at);
    }
    case Token::kReal: {
      take();
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(l.text.data(), l.text.data() + l.text.size(), v);
      if (ptr != l.text.data() + l.text.size()) fail_at(at, "invalid number '" + std::string(l.text) + "'");
      if (ec == std::errc::result_out_of_range) {
        // Java's parseDouble gives infinity or zero there; so does strtod.
        v = std::strtod(std::string(l.text).c_str(), nullptr);
      }
      return Expression::literal(Value::of_double(v), at);
    }
    case Token::kIdentifier: {
      take();
      std::string name(l.text);
      if (hook_ != nullptr && name == "multi" && next_is(Token::kLParen))
        throw Unsupported(file_, at.line, at.column,
                          "multi-objective queries (multi(...)) are outside what carepath checks");
      if (accept(Token::kLParen)) return parse_function(std::move(name), at);
      Expression e;
      e.kind = ExprKind::kIdentifier;
      e.name = std::move(name);
      e.position = at;
      return e;
    }
    case Token::kPrimed:
      fail_at(at, "a primed variable (" + std::string(l.text) + "') may appear only on the left of an update, as in (" +
                      std::string(l.text) + "'=...)");
    case Token::kLParen: {
      take();
      enter(at);
      Expression e = parse_expression(labels_allowed_);
      leave();
      if (hook_ != nullptr && (next_is(Keyword::kU) || next_is(Keyword::kW) || next_is(Keyword::kR)))
        refuse_here("LTL path formulas (" + std::string(peek().text) +
                    " inside parentheses) are outside what carepath checks: P takes one temporal operator over "
                    "state formulas");
      expect(Token::kRParen, "closing '('");
      return e;
    }
    case Token::kQuote: {
      if (!labels_allowed_)
        fail_at(at, "a label (\"name\") may be used only in properties and label definitions of properties files");
      take();
      Expression e;
      e.kind = ExprKind::kLabel;
      e.position = at;
      if (next_is(Token::kIdentifier) || next_is(Token::kKeyword))
        e.name = std::string(take().text);
      else
        fail_here("expected a label name after '\"'");
      expect(Token::kQuote, "closing the label name");
      return e;
    }
    case Token::kKeyword:
      switch (l.keyword) {
        case Keyword::kTrue:
          take();
          return Expression::literal(Value::of_bool(true), at);
        case Keyword::kFalse:
          take();
          return Expression::literal(Value::of_bool(false), at);
        case Keyword::kMin:
        case Keyword::kMax: {
          take();
          std::string name(l.text);
          expect(Token::kLParen, "after min/max");
          return parse_function(std::move(name), at);
        }
        case Keyword::kFunc: {
          take();
          expect(Token::kLParen, "after func");
          std::string name;
          if (next_is(Keyword::kMin) || next_is(Keyword::kMax) || next_is(Token::kIdentifier))
            name = std::string(take().text);
          else
            fail_here("expected a function name in func(...)");
          expect(Token::kComma, "after the function name in func(...)");
          return parse_function(std::move(name), at);
        }
        default:
          break;
      }
      break;
    default:
      break;
  }
  if (hook_ != nullptr) {
    Expression e;
    if (hook_(*this, e, hook_context_)) return e;
  }
  fail_here("expected an expression, found " + describe(l));
}

}  // namespace carepath::mdp::prism::detail
