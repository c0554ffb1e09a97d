// The property parser (PrismParser.jj's PropertiesFile, ExpressionProb, ExpressionReward, TimeBound): a
// properties file's constants, labels and properties, over the model language's expression parser.
#include "property_file.hpp"

#include "parser.hpp"

namespace carepath::mdp::prism::detail {
namespace {

// Refuses operators inside state formulas (nested P, R, S, E, A, filters) with a clear message.
bool refuse_nested(Parser& parser, Expression&, void*) {
  const Lexeme& l = parser.peek();
  if (l.token == Token::kKeyword) {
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
        parser.fail_here("nested operators (" + std::string(l.text) + " inside a state formula) are not supported yet");
      default:
        break;
    }
  }
  return false;
}

class PropertyParser {
 public:
  PropertyParser(std::string_view text, const std::string& name, PropertyFile& file)
      : parser_(text, name), file_(file) {
    parser_.set_basic_hook(&refuse_nested, nullptr);
  }

  void parse_file(bool single) {
    while (!parser_.next_is(Token::kEnd)) {
      if (parser_.next_is(Keyword::kConst) || parser_.next_is(Keyword::kRate) || parser_.next_is(Keyword::kProb)) {
        parse_constant();
        continue;
      }
      if (parser_.next_is(Keyword::kLabel)) {
        parse_label();
        continue;
      }
      if (parser_.accept(Token::kSemicolon)) continue;
      parse_property();
      if (!parser_.accept(Token::kSemicolon) && !parser_.next_is(Token::kEnd)) {
        parser_.fail_here("expected ';' after the property, found " +
                          spelling(parser_.peek().token, parser_.peek().keyword));
      }
      while (parser_.accept(Token::kSemicolon)) {
      }
      if (single && !parser_.next_is(Token::kEnd))
        parser_.fail_here("one property expected (several are separated by ';' in a properties file)");
    }
  }

 private:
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

  std::optional<Objective> parse_objective_and_query(bool allow_min_max) {
    std::optional<Objective> objective;
    if (allow_min_max) {
      if (parser_.accept(Keyword::kMin))
        objective = Objective::kMinimize;
      else if (parser_.accept(Keyword::kMax))
        objective = Objective::kMaximize;
    }
    if (parser_.next_is(Token::kLt) || parser_.next_is(Token::kLe) || parser_.next_is(Token::kGt) ||
        parser_.next_is(Token::kGe)) {
      parser_.fail_here("bounded operators (P>=p, R<r, ...) are not supported yet; ask for the value with =?");
    }
    parser_.expect(Token::kEq, "(carepath answers =? queries)");
    parser_.expect(Token::kQuestion, "after '=' (=?)");
    return objective;
  }

  void parse_bound(ParsedProperty& p) {
    const bool at_most = parser_.accept(Token::kLe);
    const bool below = !at_most && parser_.accept(Token::kLt);
    if (at_most || below) {
      p.strict_bound = below;
      // PRISM's TimeBound: "F<=k (b)" bounds by k alone, not by the call k(b).
      if (parser_.next_is(Token::kIdentifier) && parser_.peek(1).token == Token::kLParen) {
        Expression e;
        e.kind = ExprKind::kIdentifier;
        e.position = Parser::position_of(parser_.peek());
        e.name = std::string(parser_.take().text);
        p.bound = std::move(e);
      } else {
        p.bound = parser_.parse_expression(false);
      }
      return;
    }
    if (parser_.next_is(Token::kGe) || parser_.next_is(Token::kGt) || parser_.next_is(Token::kLBracket) ||
        parser_.next_is(Token::kEq)) {
      parser_.fail_here("lower and interval bounds (F>=k, F[a,b], F=k) are not supported yet");
    }
  }

  void parse_property() {
    ParsedProperty p;
    const Lexeme& first = parser_.peek();
    p.position = Parser::position_of(first);
    const char* begin = first.text.data();
    if (parser_.next_is(Token::kQuote) && parser_.peek(2).token == Token::kQuote &&
        parser_.peek(3).token == Token::kColon) {
      parser_.take();
      p.name = std::string(parser_.take().text);
      parser_.take();
      parser_.take();
      begin = parser_.peek().text.data();
      for (const auto& other : file_.properties) {
        if (!other.name.empty() && other.name == p.name)
          parser_.fail_at(p.position, "property \"" + p.name + "\" is named twice");
      }
    }
    const Lexeme& op = parser_.peek();
    if (op.token != Token::kKeyword) {
      parser_.fail_here("expected a P or R operator (carepath checks P=?, Pmin=?, Pmax=?, R=?, Rmin=?, Rmax=?)");
    }
    switch (op.keyword) {
      case Keyword::kP:
        parser_.take();
        p.kind = Property::Kind::kProbability;
        p.objective = parse_objective_and_query(true);
        break;
      case Keyword::kPmin:
      case Keyword::kPmax:
        parser_.take();
        p.kind = Property::Kind::kProbability;
        parse_objective_and_query(false);
        p.objective = op.keyword == Keyword::kPmin ? Objective::kMinimize : Objective::kMaximize;
        break;
      case Keyword::kR:
        parser_.take();
        p.kind = Property::Kind::kReward;
        if (parser_.accept(Token::kLBrace)) {
          if (parser_.accept(Token::kQuote)) {
            if (parser_.next_is(Token::kIdentifier) || parser_.next_is(Token::kKeyword))
              p.reward_name = std::string(parser_.take().text);
            else
              parser_.fail_here("expected a reward structure's name");
            parser_.expect(Token::kQuote, "closing the reward structure's name");
          } else {
            p.reward_index = parser_.parse_expression(false);
          }
          parser_.expect(Token::kRBrace, "closing R{...}");
        }
        p.objective = parse_objective_and_query(true);
        break;
      case Keyword::kRmin:
      case Keyword::kRmax:
        parser_.take();
        p.kind = Property::Kind::kReward;
        parse_objective_and_query(false);
        p.objective = op.keyword == Keyword::kRmin ? Objective::kMinimize : Objective::kMaximize;
        break;
      case Keyword::kS:
      case Keyword::kE:
      case Keyword::kA:
      case Keyword::kFilter:
        parser_.fail_here("the " + std::string(op.text) + " operator is not supported yet (carepath checks P and R)");
      default:
        parser_.fail_here("expected a P or R operator (carepath checks P=?, Pmin=?, Pmax=?, R=?, Rmin=?, Rmax=?)");
    }
    parser_.expect(Token::kLBracket, "opening the operator's path formula");
    if (p.kind == Property::Kind::kReward) {
      if (parser_.next_is(Keyword::kC) || parser_.next_is(Keyword::kI) || parser_.next_is(Keyword::kS)) {
        parser_.fail_here("reward operator " + std::string(parser_.peek().text) +
                          " is not supported yet (carepath checks R[F φ])");
      }
      if (!parser_.accept(Keyword::kF)) parser_.fail_here("expected F in the reward operator (R[F φ])");
      if (parser_.next_is(Token::kLe) || parser_.next_is(Token::kLt))
        parser_.fail_here("bounded reachability rewards (F<=k) are not supported");
      p.target = parser_.parse_expression(true);
    } else if (parser_.accept(Keyword::kF)) {
      parse_bound(p);
      p.target = parser_.parse_expression(true);
    } else if (parser_.next_is(Keyword::kG) || parser_.next_is(Keyword::kX)) {
      parser_.fail_here("path operator " + std::string(parser_.peek().text) +
                        " is not supported yet (carepath checks F and U)");
    } else {
      Expression left = parser_.parse_expression(true);
      if (parser_.next_is(Keyword::kW) || parser_.next_is(Keyword::kR)) {
        parser_.fail_here("path operator " + std::string(parser_.peek().text) +
                          " is not supported yet (carepath checks F and U)");
      }
      if (!parser_.accept(Keyword::kU)) parser_.fail_here("expected a path formula (F φ or φ U ψ)");
      parse_bound(p);
      p.left = std::move(left);
      p.target = parser_.parse_expression(true);
    }
    if (parser_.next_is(Token::kLBrace)) parser_.fail_here("filters ({...} inside the operator) are not supported yet");
    const Lexeme& close = parser_.expect(Token::kRBracket, "closing the operator's path formula");
    p.text = std::string(begin, static_cast<std::size_t>(close.text.data() + 1 - begin));
    file_.properties.push_back(std::move(p));
  }

  Parser parser_;
  PropertyFile& file_;
};

}  // namespace

void parse_properties(std::string_view text, const std::string& name, PropertyFile& file, bool single) {
  PropertyParser parser(text, name, file);
  parser.parse_file(single);
}

}  // namespace carepath::mdp::prism::detail
