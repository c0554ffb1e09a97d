// The property parser (PrismParser.jj's PropertiesFile, ExpressionProb, ExpressionReward, ExpressionSS,
// ExpressionFilter, ExpressionTemporal, TimeBound): a properties file's constants, formulas, labels and
// properties over the model language's expression parser, property operators joining it at its bottom level.
#include "property_file.hpp"

#include "parser.hpp"

#include <algorithm>

namespace carepath::mdp::prism::detail {

std::string_view filter_name(FilterOp op) noexcept {
  switch (op) {
    case FilterOp::kMin:
      return "min";
    case FilterOp::kMax:
      return "max";
    case FilterOp::kArgmin:
      return "argmin";
    case FilterOp::kArgmax:
      return "argmax";
    case FilterOp::kCount:
      return "count";
    case FilterOp::kSum:
      return "sum";
    case FilterOp::kAvg:
      return "avg";
    case FilterOp::kFirst:
      return "first";
    case FilterOp::kRange:
      return "range";
    case FilterOp::kForall:
      return "forall";
    case FilterOp::kExists:
      return "exists";
    case FilterOp::kState:
      return "state";
    case FilterOp::kPrint:
      return "print";
    case FilterOp::kPrintAll:
      return "printall";
  }
  return "?";
}

namespace {

bool is_temporal(const Parser& parser) {
  return parser.next_is(Keyword::kX) || parser.next_is(Keyword::kF) || parser.next_is(Keyword::kG);
}
bool is_binary_temporal(const Parser& parser) {
  return parser.next_is(Keyword::kU) || parser.next_is(Keyword::kW) || parser.next_is(Keyword::kR);
}

class PropertyParser {
 public:
  PropertyParser(std::string_view text, const std::string& name, PropertyFile& file)
      : source_(text), parser_(text, name), file_(file) {
    parser_.set_basic_hook(&PropertyParser::hook, this);
  }

  void parse_file(bool single) {
    while (!parser_.next_is(Token::kEnd)) {
      if (parser_.next_is(Keyword::kConst) || parser_.next_is(Keyword::kRate) || parser_.next_is(Keyword::kProb)) {
        parse_constant();
        item_ended();
        continue;
      }
      if (parser_.next_is(Keyword::kLabel)) {
        parse_label();
        item_ended();
        continue;
      }
      if (parser_.next_is(Keyword::kFormula)) {
        parse_formula();
        item_ended();
        continue;
      }
      if (parser_.accept(Token::kSemicolon)) continue;
      try {
        parse_property();
      } catch (const Unsupported& e) {
        // The rest of the file still counts: this property is kept, refused, up to its ';'.
        parser_.reset_nesting();
        ParsedProperty p;
        p.after_line = file_.last_line;
        p.position = pending_position_;
        p.name = pending_name_;
        p.refused = e.problem();
        p.refused_at = Position{e.line(), e.column()};
        p.comment = pending_comment_;
        const char* begin = pending_begin_;
        skip_property(begin);
        const Lexeme& last = parser_.previous();
        p.text = trimmed(begin, std::max(begin, last.text.data() + last.text.size()));
        file_.properties.push_back(std::move(p));
      }
      // PRISM's grammar: ( Property ( ";" )? )* — the separator may be left out.
      if (parser_.next_is(Token::kSemicolon)) parser_.take();
      item_ended();
      while (parser_.accept(Token::kSemicolon)) {
      }
      if (single && !parser_.next_is(Token::kEnd))
        parser_.fail_here("one property expected (several are separated by ';' in a properties file)");
    }
  }

 private:
  // After a refusal: the rest of the property, up to its ';' or, since PRISM lets the separator out, up to a
  // line starting, outside brackets, with what starts a property or a declaration.
  void skip_property(const char* begin) {
    int depth = 0;
    while (!parser_.next_is(Token::kEnd)) {
      const Lexeme& l = parser_.peek();
      if (depth == 0 && l.token == Token::kSemicolon) return;
      const bool new_line = l.text.data() > begin && l.line > parser_.previous().line;
      if (depth == 0 && new_line && starts_item(l)) return;
      if (l.token == Token::kLParen || l.token == Token::kLBracket || l.token == Token::kLBrace) ++depth;
      if (l.token == Token::kRParen || l.token == Token::kRBracket || l.token == Token::kRBrace)
        depth = std::max(0, depth - 1);
      parser_.take();
    }
  }
  static bool starts_item(const Lexeme& l) {
    if (l.token == Token::kQuote) return true;
    if (l.token != Token::kKeyword) return false;
    switch (l.keyword) {
      case Keyword::kP:
      case Keyword::kPmin:
      case Keyword::kPmax:
      case Keyword::kR:
      case Keyword::kRmin:
      case Keyword::kRmax:
      case Keyword::kS:
      case Keyword::kE:
      case Keyword::kA:
      case Keyword::kFilter:
      case Keyword::kConst:
      case Keyword::kLabel:
      case Keyword::kFormula:
        return true;
      default:
        return false;
    }
  }

  // The item just parsed ended with the lexeme taken last.
  void item_ended() {
    const Lexeme& l = parser_.previous();
    file_.last_line = l.line;
    file_.last_offset = static_cast<std::size_t>(l.text.data() + l.text.size() - source_.data());
  }

  static bool hook(Parser&, Expression& out, void* context) {
    return static_cast<PropertyParser*>(context)->parse_operator(out);
  }

  // Where the next lexeme starts in the source (its end for the end of the text).
  const char* here() const {
    const Lexeme& l = parser_.peek();
    return l.token == Token::kEnd ? source_.data() + source_.size() : l.text.data();
  }

  void parse_constant() {
    const Position at = Parser::position_of(parser_.peek());
    ValueType type = ValueType::kInt;
    if (parser_.accept(Keyword::kConst)) {
      if (parser_.accept(Keyword::kInt))
        type = ValueType::kInt;
      else if (parser_.accept(Keyword::kDouble))
        type = ValueType::kDouble;
      else if (parser_.accept(Keyword::kBool))
        type = ValueType::kBool;
    } else {
      parser_.take();  // rate / prob
      type = ValueType::kDouble;
    }
    const std::string name = parser_.expect_identifier("for the constant");
    std::optional<Expression> value;
    if (parser_.accept(Token::kEq)) value = parser_.parse_expression(false);
    parser_.expect(Token::kSemicolon, "after the constant's definition");
    if (file_.model->find_constant(name) >= 0 || file_.model->find_variable(name) >= 0 ||
        file_.model->find_formula(name) != nullptr) {
      parser_.fail_at(at, "'" + name + "' is already a name of the model");
    }
    for (const auto& c : file_.constant_types) {
      if (c.name == name) parser_.fail_at(at, "constant " + name + " is defined twice");
    }
    file_.constant_types.push_back(ExtraConstant{name, type});
    file_.constant_values.push_back(std::move(value));
    file_.constant_positions.push_back(at);
    if (!file_.constant_values.back()) file_.undefined.push_back(UndefinedConstant{name, type});
  }

  void parse_label() {
    parser_.take();
    NamedExpression l;
    l.position = Parser::position_of(parser_.peek());
    parser_.expect(Token::kQuote, "before the label's name (label \"name\" = ...;)");
    if (parser_.next_is(Token::kIdentifier) || parser_.next_is(Token::kKeyword))
      l.name = std::string(parser_.take().text);
    else
      parser_.fail_here("expected the label's name");
    parser_.expect(Token::kQuote, "closing the label's name");
    parser_.expect(Token::kEq, "after the label's name");
    l.expression = parser_.parse_expression(true);
    parser_.expect(Token::kSemicolon, "after the label");
    if (l.name == "init" || l.name == "deadlock")
      parser_.fail_at(l.position, "\"" + l.name + "\" is a built-in label and cannot be defined");
    for (const auto& other : file_.labels) {
      if (other.name == l.name) parser_.fail_at(l.position, "label \"" + l.name + "\" is defined twice");
    }
    file_.labels.push_back(std::move(l));
  }

  void parse_formula() {
    parser_.take();
    NamedExpression f;
    f.position = Parser::position_of(parser_.peek());
    f.name = parser_.expect_identifier("for the formula");
    parser_.expect(Token::kEq, "after the formula's name");
    f.expression = parser_.parse_expression(true);
    parser_.expect(Token::kSemicolon, "after the formula");
    if (file_.model->find_constant(f.name) >= 0 || file_.model->find_variable(f.name) >= 0 ||
        file_.model->find_formula(f.name) != nullptr) {
      parser_.fail_at(f.position, "'" + f.name + "' is already a name of the model");
    }
    for (const auto& other : file_.formulas) {
      if (other.name == f.name) parser_.fail_at(f.position, "formula " + f.name + " is defined twice");
    }
    file_.formulas.push_back(std::move(f));
  }

  void parse_property() {
    ParsedProperty p;
    p.after_line = file_.last_line;
    const Lexeme& first = parser_.peek();
    p.position = Parser::position_of(first);
    const char* begin = here();
    const auto comment_begin = std::min(file_.last_offset, source_.size());
    p.comment =
        std::string(source_.substr(comment_begin, static_cast<std::size_t>(begin - source_.data()) - comment_begin));
    pending_comment_ = p.comment;
    if (parser_.next_is(Token::kQuote) && parser_.peek(2).token == Token::kQuote &&
        parser_.peek(3).token == Token::kColon) {
      parser_.take();
      p.name = std::string(parser_.take().text);
      parser_.take();
      parser_.take();
      begin = here();
      for (const auto& other : file_.properties) {
        if (!other.name.empty() && other.name == p.name)
          parser_.fail_at(p.position, "property \"" + p.name + "\" is named twice");
      }
    }
    pending_position_ = p.position;
    pending_name_ = p.name;
    pending_begin_ = begin;
    p.expression = parser_.parse_expression(true);
    p.parsed = p.expression;
    const Lexeme& last = parser_.previous();
    p.text = trimmed(begin, last.text.data() + last.text.size());
    file_.properties.push_back(std::move(p));
  }

  static std::string trimmed(const char* begin, const char* end) {
    while (end > begin && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\n' || end[-1] == '\r')) --end;
    return std::string(begin, static_cast<std::size_t>(end - begin));
  }

  // A property operator at the bottom level of an expression: P, R, S, filter(...). Temporal operators
  // outside an operator's brackets (LTL) and the operators carepath does not check are refused by name.
  bool parse_operator(Expression& out) {
    const Lexeme& l = parser_.peek();
    if (l.token != Token::kKeyword) return false;
    const Position at = Parser::position_of(l);
    const char* begin = here();
    OperatorNode node;
    node.position = at;
    Expression e;
    e.kind = ExprKind::kOperator;
    e.position = at;
    switch (l.keyword) {
      case Keyword::kP:
      case Keyword::kPmin:
      case Keyword::kPmax:
        parse_probability(node, e);
        break;
      case Keyword::kR:
      case Keyword::kRmin:
      case Keyword::kRmax:
        parse_reward(node, e);
        break;
      case Keyword::kS:
        parse_steady_state(node, e);
        break;
      case Keyword::kFilter:
        parse_filter(node, e);
        break;
      case Keyword::kX:
      case Keyword::kF:
      case Keyword::kG:
      case Keyword::kU:
      case Keyword::kW:
        parser_.refuse_here("LTL path formulas (the temporal operator " + std::string(l.text) +
                            " nested inside a formula) are outside what carepath checks: P, R and S take one "
                            "temporal operator over state formulas");
      case Keyword::kE:
      case Keyword::kA:
        node.kind = l.keyword == Keyword::kE ? OperatorKind::kExistsPath : OperatorKind::kAllPaths;
        parser_.take();
        parser_.expect(Token::kLBracket, "opening the path formula of E [...] or A [...]");
        parse_path(node, e);
        parser_.expect(Token::kRBracket, "closing the path formula");
        break;
      case Keyword::kPminmax:
      case Keyword::kPminmin:
      case Keyword::kPmaxmin:
      case Keyword::kPmaxmax:
        parser_.refuse_here("the game operator " + std::string(l.text) + " (SMGs) is outside what carepath checks");
      default:
        return false;
    }
    e.name = trimmed(begin, here());
    std::uint32_t depth = 0;
    for (const auto& o : e.operands) depth = std::max(depth, o.depth);
    e.depth = depth + 1;
    e.variable = static_cast<std::int32_t>(file_.operators.size());
    file_.operators.push_back(std::move(node));
    out = std::move(e);
    return true;
  }

  static OperandSlot add(Expression& e, Expression operand) {
    e.operands.push_back(std::move(operand));
    return static_cast<OperandSlot>(e.operands.size() - 1);
  }

  // =?, min=?, max=?, or a bound (< <= > >= p). `min_max` when the keyword did not fix min or max.
  void parse_relation(OperatorNode& node, Expression& e, bool min_max) {
    if (min_max) {
      if (parser_.accept(Keyword::kMin))
        node.objective = Objective::kMinimize;
      else if (parser_.accept(Keyword::kMax))
        node.objective = Objective::kMaximize;
      if (node.objective && (parser_.next_is(Keyword::kMin) || parser_.next_is(Keyword::kMax)))
        parser_.refuse_here("the game operators (minmin, minmax, ...) of SMGs are outside what carepath checks");
    }
    const Token t = parser_.peek().token;
    if (!node.objective && (t == Token::kLt || t == Token::kLe || t == Token::kGt || t == Token::kGe)) {
      parser_.take();
      node.relation = t == Token::kLt   ? Relation::kLess
                      : t == Token::kLe ? Relation::kLessEqual
                      : t == Token::kGt ? Relation::kGreater
                                        : Relation::kGreaterEqual;
      node.bound = add(e, parser_.parse_expression(false));
      return;
    }
    parser_.expect(Token::kEq, "(=?, min=?, max=? or a bound such as >=0.5)");
    parser_.expect(Token::kQuestion, "after '=' (=?)");
  }

  void parse_probability(OperatorNode& node, Expression& e) {
    node.kind = OperatorKind::kProbability;
    const Keyword k = parser_.take().keyword;
    if (k == Keyword::kP && parser_.next_is(Token::kLParen))
      parser_.refuse_here("P(...) modifiers (partially observable or game models) are outside what carepath checks");
    if (k == Keyword::kP) {
      parse_relation(node, e, true);
    } else {
      node.objective = k == Keyword::kPmin ? Objective::kMinimize : Objective::kMaximize;
      parse_relation(node, e, false);
    }
    parser_.expect(Token::kLBracket, "opening the operator's path formula");
    parse_path(node, e);
    close_operator(node, e);
  }

  void parse_reward(OperatorNode& node, Expression& e) {
    node.kind = OperatorKind::kReward;
    const Keyword k = parser_.take().keyword;
    if (k == Keyword::kR) {
      if (parser_.accept(Token::kLBrace)) {
        if (parser_.accept(Token::kQuote)) {
          if (parser_.next_is(Token::kIdentifier) || parser_.next_is(Token::kKeyword))
            node.reward_name = std::string(parser_.take().text);
          else
            parser_.fail_here("expected a reward structure's name");
          parser_.expect(Token::kQuote, "closing the reward structure's name");
        } else {
          node.reward_index = add(e, parser_.parse_expression(false));
        }
        parser_.expect(Token::kRBrace, "closing R{...}");
      }
      if (parser_.next_is(Token::kLParen))
        parser_.refuse_here("R(...) modifiers (partially observable or game models) are outside what carepath checks");
      parse_relation(node, e, true);
    } else {
      node.objective = k == Keyword::kRmin ? Objective::kMinimize : Objective::kMaximize;
      parse_relation(node, e, false);
    }
    parser_.expect(Token::kLBracket, "opening the reward operator's formula");
    if (parser_.accept(Keyword::kF)) {
      node.path = PathKind::kReachReward;
      if (parser_.next_is(Token::kLe) || parser_.next_is(Token::kLt) || parser_.next_is(Token::kGe) ||
          parser_.next_is(Token::kGt) || parser_.next_is(Token::kLBracket))
        parser_.refuse_here("time-bounded reachability rewards (F<=t) are outside what carepath checks");
      node.right = add(e, state_formula());
    } else if (parser_.accept(Keyword::kC)) {
      if (parser_.accept(Token::kLe)) {
        node.path = PathKind::kCumulative;
        node.upper = add(e, bound_expression());
      } else if (parser_.next_is(Token::kLt) || parser_.next_is(Token::kGe) || parser_.next_is(Token::kGt) ||
                 parser_.next_is(Token::kLBracket)) {
        parser_.fail_here("cumulative rewards take an upper bound only (C<=t)");
      } else {
        node.path = PathKind::kTotal;
      }
    } else if (parser_.accept(Keyword::kI)) {
      node.path = PathKind::kInstantaneous;
      parser_.expect(Token::kEq, "in the instantaneous reward I=t");
      node.upper = add(e, bound_expression());
      node.lower = node.upper;
    } else if (parser_.accept(Keyword::kS)) {
      node.path = PathKind::kLongRun;
    } else {
      parser_.refuse_here("rewards of LTL path formulas (co-safe LTL, here starting with " + describe(parser_.peek()) +
                          ") are outside what carepath checks: R takes F, C, C<=t, I=t or S");
    }
    close_operator(node, e);
  }

  void parse_steady_state(OperatorNode& node, Expression& e) {
    node.kind = OperatorKind::kSteadyState;
    parser_.take();
    if (parser_.next_is(Token::kLParen)) parser_.refuse_here("S(...) modifiers are outside what carepath checks");
    parse_relation(node, e, true);
    parser_.expect(Token::kLBracket, "opening the steady-state operator's state formula");
    node.path = PathKind::kNone;
    node.right = add(e, state_formula());
    close_operator(node, e);
  }

  // An operator's closing ']', after an optional filter {states}{min}{max} (old syntax, as a filter around it).
  void close_operator(OperatorNode& node, Expression& e) {
    if (parser_.accept(Token::kLBrace)) {
      Expression states = parser_.parse_expression(true);
      parser_.expect(Token::kRBrace, "closing the filter {...}");
      bool min = false, max = false;
      while (parser_.accept(Token::kLBrace)) {
        if (parser_.accept(Keyword::kMin))
          min = true;
        else if (parser_.accept(Keyword::kMax))
          max = true;
        else
          parser_.fail_here("expected min or max in the filter's {min} / {max}");
        parser_.expect(Token::kRBrace, "closing {min} / {max}");
      }
      parser_.expect(Token::kRBracket, "closing the operator");
      // The operator itself, then a filter over it: its operands become the filter's.
      OperatorNode inner = node;
      Expression inner_e = e;
      inner_e.name = "(operator)";
      inner_e.variable = static_cast<std::int32_t>(file_.operators.size());
      file_.operators.push_back(std::move(inner));
      std::uint32_t depth = 0;
      for (const auto& o : inner_e.operands) depth = std::max(depth, o.depth);
      inner_e.depth = depth + 1;
      OperatorNode filter;
      filter.kind = OperatorKind::kFilter;
      filter.position = node.position;
      const bool boolean = node.relation != Relation::kQuery;
      filter.filter = boolean      ? FilterOp::kForall
                      : min && max ? FilterOp::kRange
                      : min        ? FilterOp::kMin
                      : max        ? FilterOp::kMax
                                   : FilterOp::kState;
      e.operands.clear();
      filter.filtered = add(e, std::move(inner_e));
      filter.states = add(e, std::move(states));
      node = std::move(filter);
      return;
    }
    parser_.expect(Token::kRBracket, "closing the operator");
  }

  // filter(op, property[, states])
  void parse_filter(OperatorNode& node, Expression& e) {
    node.kind = OperatorKind::kFilter;
    parser_.take();
    parser_.expect(Token::kLParen, "after filter");
    const Lexeme& op = parser_.peek();
    const std::string_view name = op.text;
    static constexpr std::pair<std::string_view, FilterOp> kOps[] = {
        {"min", FilterOp::kMin},       {"max", FilterOp::kMax},          {"argmin", FilterOp::kArgmin},
        {"argmax", FilterOp::kArgmax}, {"count", FilterOp::kCount},      {"sum", FilterOp::kSum},
        {"+", FilterOp::kSum},         {"avg", FilterOp::kAvg},          {"first", FilterOp::kFirst},
        {"range", FilterOp::kRange},   {"forall", FilterOp::kForall},    {"&", FilterOp::kForall},
        {"exists", FilterOp::kExists}, {"|", FilterOp::kExists},         {"state", FilterOp::kState},
        {"print", FilterOp::kPrint},   {"printall", FilterOp::kPrintAll}};
    bool found = false;
    for (const auto& [text, value] : kOps) {
      if (text == name) {
        node.filter = value;
        found = true;
      }
    }
    if (!found)
      parser_.fail_here("unknown filter operator " + describe(op) +
                        " (min, max, argmin, argmax, count, sum, avg, first, range, forall, exists, state, print, "
                        "printall)");
    parser_.take();
    parser_.expect(Token::kComma, "after the filter's operator");
    node.filtered = add(e, parser_.parse_expression(true));
    if (parser_.accept(Token::kComma)) node.states = add(e, parser_.parse_expression(true));
    parser_.expect(Token::kRParen, "closing filter(...)");
  }

  // A state formula inside an operator: temporal operators here would make an LTL formula.
  Expression state_formula(bool left_of_binary = false) {
    if (is_temporal(parser_))
      parser_.refuse_here("LTL path formulas (the temporal operator " + std::string(parser_.peek().text) +
                          " inside another) are outside what carepath checks: P takes one temporal operator over "
                          "state formulas");
    Expression e = parser_.parse_expression(true);
    if (!left_of_binary && is_binary_temporal(parser_))
      parser_.refuse_here("LTL path formulas (" + std::string(parser_.peek().text) +
                          " over a temporal formula) are outside what carepath checks");
    return e;
  }

  // PRISM's TimeBound expressions: "F<=k (b)" bounds by the identifier k alone, not by the call k(b).
  Expression bound_expression() {
    if (parser_.next_is(Token::kIdentifier) && parser_.peek(1).token == Token::kLParen) {
      Expression e;
      e.kind = ExprKind::kIdentifier;
      e.position = Parser::position_of(parser_.peek());
      e.name = std::string(parser_.take().text);
      return e;
    }
    return parser_.parse_expression(false);
  }

  void parse_time_bound(OperatorNode& node, Expression& e) {
    if (parser_.accept(Token::kLe) ||
        (parser_.next_is(Token::kLt) && (node.upper_strict = true, parser_.take(), true))) {
      node.upper = add(e, bound_expression());
    } else if (parser_.accept(Token::kGe) ||
               (parser_.next_is(Token::kGt) && (node.lower_strict = true, parser_.take(), true))) {
      node.lower = add(e, bound_expression());
    } else if (parser_.accept(Token::kLBracket)) {
      node.lower = add(e, parser_.parse_expression(false));
      parser_.expect(Token::kComma, "in the interval bound [t1,t2]");
      node.upper = add(e, parser_.parse_expression(false));
      parser_.expect(Token::kRBracket, "closing the interval bound [t1,t2]");
    } else if (parser_.accept(Token::kEq)) {
      node.lower = add(e, parser_.parse_expression(false));
      node.upper = node.lower;
    }
  }

  void parse_path(OperatorNode& node, Expression& e) {
    if (is_temporal(parser_)) {
      const Keyword k = parser_.take().keyword;
      node.path = k == Keyword::kX ? PathKind::kNext : k == Keyword::kF ? PathKind::kEventually : PathKind::kGlobally;
      parse_time_bound(node, e);
      node.right = add(e, state_formula());
      return;
    }
    Expression left = state_formula(true);
    if (parser_.next_is(Token::kRBracket) || parser_.next_is(Token::kLBrace)) {
      // A state formula as the path formula (LTL without a temporal operator): holds of a path where it holds
      // at its start.
      node.path = PathKind::kNone;
      node.right = add(e, std::move(left));
      return;
    }
    if (!is_binary_temporal(parser_))
      parser_.refuse_here(
          "P[...] over a state formula without a temporal operator (an LTL formula) is outside what "
          "carepath checks; found " +
          describe(parser_.peek()) + " after it");
    const Keyword k = parser_.take().keyword;
    node.path = k == Keyword::kU ? PathKind::kUntil : k == Keyword::kW ? PathKind::kWeakUntil : PathKind::kRelease;
    node.left = add(e, std::move(left));
    parse_time_bound(node, e);
    node.right = add(e, state_formula());
  }

  std::string_view source_;
  // The property being parsed, for the record of a refused one.
  Position pending_position_;
  std::string pending_name_;
  const char* pending_begin_ = nullptr;
  std::string pending_comment_;
  Parser parser_;
  PropertyFile& file_;
};

}  // namespace

void parse_properties(std::string_view text, const std::string& name, PropertyFile& file, bool single) {
  PropertyParser parser(text, name, file);
  parser.parse_file(single);
}

}  // namespace carepath::mdp::prism::detail
