// Recursive descent over PRISM's grammar (PrismParser.jj): the model file's items, commands and updates,
// reward structures, system ... endsystem, and expressions with PRISM's precedence, lowest first:
// ? : (right), => (right), <=>, |, &, !, = !=, < <= > >=, + -, * /, ^ (right), unary -.
#include "parser.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <optional>

namespace carepath::mdp::prism::detail {
namespace {

bool is_model_type_word(std::string_view w) {
  return w == "smg" || w == "csg" || w == "tsg" || w == "lts" || w == "ctmdp" || w == "idtmc" || w == "imdp" ||
         w == "ipomdp" || w == "stpg";
}

}  // namespace

Parser::Parser(std::string_view source, std::string file)
    : source_(source), file_(std::move(file)), lexemes_(tokenize(source, file_)) {}

bool Parser::accept(Token token) {
  if (!next_is(token)) return false;
  take();
  return true;
}

bool Parser::accept(Keyword keyword) {
  if (!next_is(keyword)) return false;
  take();
  return true;
}

std::string describe(const Lexeme& l) {
  switch (l.token) {
    case Token::kEnd:
      return "the end of the file";
    case Token::kInteger:
    case Token::kReal:
      return "'" + std::string(l.text) + "'";
    case Token::kIdentifier:
      return "'" + std::string(l.text) + "'";
    case Token::kPrimed:
      return "'" + std::string(l.text) + "''";
    case Token::kKeyword:
      return "the keyword '" + std::string(l.text) + "'";
    default:
      return spelling(l.token);
  }
}

const Lexeme& Parser::expect(Token token, std::string_view context) {
  if (!next_is(token))
    fail_here("expected " + spelling(token) + " " + std::string(context) + ", found " + describe(peek()));
  return take();
}

void Parser::expect(Keyword keyword, std::string_view context) {
  if (!next_is(keyword)) {
    fail_here("expected " + spelling(Token::kKeyword, keyword) + " " + std::string(context) + ", found " +
              describe(peek()));
  }
  take();
}

std::string Parser::expect_identifier(std::string_view context) {
  if (!next_is(Token::kIdentifier)) {
    if (next_is(Token::kKeyword)) {
      fail_here("expected a name " + std::string(context) + ", found the keyword '" + std::string(peek().text) +
                "' (a reserved word of PRISM's language)");
    }
    fail_here("expected a name " + std::string(context) + ", found " + describe(peek()));
  }
  return std::string(take().text);
}

void Parser::fail_here(const std::string& problem) const {
  throw LanguageError(file_, peek().line, peek().column, problem);
}

void Parser::refuse_here(const std::string& problem) const {
  throw Unsupported(file_, peek().line, peek().column, problem);
}

void Parser::fail_at(Position at, const std::string& problem) const {
  throw LanguageError(file_, at.line, at.column, problem);
}

void Parser::enter(Position at) {
  if (++depth_ > kMaxDepth) {
    fail_at(at, "expression nested more than " + std::to_string(kMaxDepth) + " levels deep");
  }
  // A safety net for builds whose frames are larger than a release build's (sanitizers): the recursion
  // stays within kStackBudget bytes below where the parser was made, whatever a level costs.
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  if (stack_base_ > here && stack_base_ - here > kStackBudget) {
    fail_at(at, "expression nested " + std::to_string(depth_) + " levels deep, more than the parser's stack allows");
  }
}

// ---------------------------------------------------------------------------------------------------------
// The model file

void Parser::parse_constant(ModelFile& file, ValueType type, Position at) {
  ConstantDecl c;
  c.type = type;
  c.position = position_of(peek());
  c.name = expect_identifier("for the constant");
  if (accept(Token::kEq)) c.value = parse_expression(false);
  expect(Token::kSemicolon, "after the constant's definition");
  (void)at;
  file.constants.push_back(std::move(c));
}

VariableDecl Parser::parse_declaration() {
  VariableDecl d;
  d.position = position_of(peek());
  d.name = expect_identifier("for the variable");
  expect(Token::kColon, "after the variable's name");
  if (accept(Token::kLBracket)) {
    d.kind = VariableDecl::Kind::kRange;
    d.low = parse_expression(false);
    expect(Token::kDots, "in the variable's range [low..high]");
    d.high = parse_expression(false);
    expect(Token::kRBracket, "closing the variable's range");
  } else if (accept(Keyword::kBool)) {
    d.kind = VariableDecl::Kind::kBool;
  } else if (accept(Keyword::kInt)) {
    d.kind = VariableDecl::Kind::kUnboundedInt;
  } else if (accept(Keyword::kClock)) {
    d.kind = VariableDecl::Kind::kClock;
  } else {
    fail_here("expected a type for variable " + d.name + ": [low..high], bool or int; found " + describe(peek()));
  }
  if (accept(Keyword::kInit)) d.init = parse_expression(false);
  expect(Token::kSemicolon, "after the variable's declaration");
  return d;
}

Update Parser::parse_update(std::optional<Expression> probability, Position at) {
  Update u;
  u.probability = std::move(probability);
  u.position = at;
  if (accept(Keyword::kTrue)) return u;
  for (;;) {
    const Position element_at = position_of(peek());
    expect(Token::kLParen, "starting an update (x'=...)");
    if (!next_is(Token::kPrimed)) {
      if (next_is(Token::kIdentifier))
        fail_here("expected a primed variable, as in (" + std::string(peek().text) + "'=...)");
      fail_here("expected a primed variable (x') in the update, found " + describe(peek()));
    }
    Assignment a;
    a.variable = std::string(take().text);
    a.position = element_at;
    expect(Token::kEq, "after the primed variable");
    a.value = parse_expression(false);
    expect(Token::kRParen, "closing the update (x'=...)");
    u.assignments.push_back(std::move(a));
    if (!accept(Token::kAnd)) break;
  }
  return u;
}

Command Parser::parse_command() {
  Command c;
  const Lexeme& open = expect(Token::kLBracket, "starting a command");
  c.position = position_of(open);
  const char* text_begin = open.text.data();
  if (next_is(Token::kIdentifier))
    c.action = std::string(take().text);
  else if (next_is(Token::kKeyword))
    fail_here("the keyword '" + std::string(peek().text) + "' cannot be an action name");
  expect(Token::kRBracket, "closing the command's action");
  c.guard = parse_expression(false);
  expect(Token::kArrow, "after the command's guard");
  // A single update (x'=...)&... or "true" has probability 1; otherwise p1 : u1 + p2 : u2 + ...
  auto starts_update = [&] {
    return (next_is(Token::kLParen) && peek(1).token == Token::kPrimed) || next_is(Keyword::kTrue);
  };
  if (starts_update()) {
    const Position at = position_of(peek());
    c.updates.push_back(parse_update(std::nullopt, at));
  } else {
    for (;;) {
      const Position at = position_of(peek());
      Expression p = parse_expression(false);
      expect(Token::kColon, "after the update's probability");
      c.updates.push_back(parse_update(std::move(p), at));
      if (!accept(Token::kPlus)) break;
    }
  }
  const Lexeme& close = expect(Token::kSemicolon, "ending the command");
  c.text = std::string_view(text_begin, static_cast<std::size_t>(close.text.data() + 1 - text_begin));
  return c;
}

Module Parser::parse_module(Position at) {
  Module m;
  m.position = at;
  m.name = expect_identifier("for the module");
  if (accept(Token::kEq)) {
    m.base_position = position_of(peek());
    m.base = expect_identifier("of the module to rename");
    expect(Token::kLBracket, "starting the renaming list");
    for (;;) {
      const Position rename_at = position_of(peek());
      auto name = [&](std::string_view what) {
        if (next_is(Keyword::kMin) || next_is(Keyword::kMax)) return std::string(take().text);
        return expect_identifier(what);
      };
      std::string from = name("to rename");
      expect(Token::kEq, "in the renaming (old=new)");
      std::string to = name("for the new name");
      m.renames.emplace_back(std::move(from), std::move(to));
      m.rename_positions.push_back(rename_at);
      if (!accept(Token::kComma)) break;
    }
    expect(Token::kRBracket, "closing the renaming list");
    expect(Keyword::kEndModule, "after the renaming");
    return m;
  }
  while (next_is(Token::kIdentifier)) m.variables.push_back(parse_declaration());
  if (accept(Keyword::kInvariant)) {
    m.has_invariant = true;
    (void)parse_expression(false);
    expect(Keyword::kEndInvariant, "after the invariant");
  }
  while (next_is(Token::kLBracket)) m.commands.push_back(parse_command());
  if (!next_is(Keyword::kEndModule)) {
    if (next_is(Token::kIdentifier) && peek(1).token == Token::kColon) {
      fail_here("variable declarations must come before the module's commands");
    }
    fail_here("expected a command ([action] guard -> updates;) or 'endmodule' in module " + m.name + ", found " +
              describe(peek()));
  }
  take();
  return m;
}

RewardStructDecl Parser::parse_rewards(Position at) {
  RewardStructDecl r;
  r.position = at;
  if (next_is(Token::kQuote)) {
    take();
    if (next_is(Token::kIdentifier) || next_is(Token::kKeyword))
      r.name = std::string(take().text);
    else
      fail_here("expected the reward structure's name");
    expect(Token::kQuote, "closing the reward structure's name");
  }
  while (!next_is(Keyword::kEndRewards)) {
    if (next_is(Token::kEnd)) fail_here("missing 'endrewards'");
    RewardItem item;
    item.position = position_of(peek());
    if (accept(Token::kLBracket)) {
      item.transition = true;
      if (next_is(Token::kIdentifier)) item.action = std::string(take().text);
      expect(Token::kRBracket, "closing the reward's action");
    }
    item.guard = parse_expression(false);
    expect(Token::kColon, "between the reward's guard and value");
    item.value = parse_expression(false);
    expect(Token::kSemicolon, "after the reward item");
    r.items.push_back(std::move(item));
  }
  take();
  return r;
}

SystemExpr Parser::parse_system_full_parallel() {
  const Position at = position_of(peek());
  SystemExpr first = parse_system_interleaved();
  if (!(next_is(Token::kOr) && peek(1).token == Token::kOr)) return first;
  SystemExpr e;
  e.kind = SystemExpr::Kind::kFullParallel;
  e.position = at;
  e.operands.push_back(std::move(first));
  while (next_is(Token::kOr) && peek(1).token == Token::kOr) {
    take();
    take();
    e.operands.push_back(parse_system_interleaved());
  }
  return e;
}

SystemExpr Parser::parse_system_interleaved() {
  const Position at = position_of(peek());
  SystemExpr first = parse_system_parallel();
  auto three = [&] { return next_is(Token::kOr) && peek(1).token == Token::kOr && peek(2).token == Token::kOr; };
  if (!three()) return first;
  SystemExpr e;
  e.kind = SystemExpr::Kind::kInterleaved;
  e.position = at;
  e.operands.push_back(std::move(first));
  while (three()) {
    take();
    take();
    take();
    e.operands.push_back(parse_system_parallel());
  }
  return e;
}

SystemExpr Parser::parse_system_parallel() {
  const Position at = position_of(peek());
  SystemExpr left = parse_system_hide_rename();
  while (next_is(Token::kOr) && peek(1).token == Token::kLBracket) {  // left-associative: (a |[x]| b) |[y]| c
    take();
    take();
    SystemExpr e;
    e.kind = SystemExpr::Kind::kParallel;
    e.position = at;
    e.actions.push_back(expect_identifier("in |[...]|"));
    while (accept(Token::kComma)) e.actions.push_back(expect_identifier("in |[...]|"));
    expect(Token::kRBracket, "closing |[...");
    expect(Token::kOr, "closing |[...]|");
    e.operands.push_back(std::move(left));
    e.operands.push_back(parse_system_hide_rename());
    left = std::move(e);
  }
  return left;
}

SystemExpr Parser::parse_system_hide_rename() {
  const Position at = position_of(peek());
  SystemExpr e = parse_system_atomic();
  for (;;) {
    if (next_is(Token::kDivide)) {
      take();
      expect(Token::kLBrace, "after '/' (hiding: /{a,b})");
      SystemExpr hide;
      hide.kind = SystemExpr::Kind::kHide;
      hide.position = at;
      hide.actions.push_back(expect_identifier("to hide"));
      while (accept(Token::kComma)) hide.actions.push_back(expect_identifier("to hide"));
      expect(Token::kRBrace, "closing the hidden actions");
      hide.operands.push_back(std::move(e));
      e = std::move(hide);
    } else if (next_is(Token::kLBrace)) {
      take();
      SystemExpr rename;
      rename.kind = SystemExpr::Kind::kRename;
      rename.position = at;
      for (;;) {
        std::string from = expect_identifier("to rename");
        expect(Token::kRename, "in the renaming a<-b");
        std::string to = expect_identifier("for the new action name");
        rename.renames.emplace_back(std::move(from), std::move(to));
        if (!accept(Token::kComma)) break;
      }
      expect(Token::kRBrace, "closing the renaming");
      rename.operands.push_back(std::move(e));
      e = std::move(rename);
    } else {
      return e;
    }
  }
}

SystemExpr Parser::parse_system_atomic() {
  SystemExpr e;
  e.position = position_of(peek());
  if (accept(Token::kLParen)) {
    enter(e.position);
    e = parse_system_full_parallel();
    leave();
    expect(Token::kRParen, "closing '(' in the system");
    return e;
  }
  if (accept(Token::kQuote)) {
    e.kind = SystemExpr::Kind::kReference;
    e.name = expect_identifier("of the system referred to");
    expect(Token::kQuote, "closing the system's name");
    return e;
  }
  e.kind = SystemExpr::Kind::kModule;
  e.name = expect_identifier("of a module in the system");
  return e;
}

namespace {

// The model type a keyword declares (PRISM's synonyms included), or none.
std::optional<ModelKeyword> model_keyword(Keyword keyword) {
  switch (keyword) {
    case Keyword::kDtmc:
    case Keyword::kProbabilistic:
      return ModelKeyword::kDtmc;
    case Keyword::kMdp:
    case Keyword::kNondeterministic:
      return ModelKeyword::kMdp;
    case Keyword::kCtmc:
    case Keyword::kStochastic:
      return ModelKeyword::kCtmc;
    case Keyword::kPta:
      return ModelKeyword::kPta;
    case Keyword::kPomdp:
      return ModelKeyword::kPomdp;
    case Keyword::kPopta:
      return ModelKeyword::kPopta;
    default:
      return std::nullopt;
  }
}

}  // namespace

// "const [int|double|bool] name [= value];", the keyword taken.
void Parser::parse_typed_constant(ModelFile& file, Position at) {
  ValueType constant_type = ValueType::kInt;
  if (accept(Keyword::kInt))
    constant_type = ValueType::kInt;
  else if (accept(Keyword::kDouble))
    constant_type = ValueType::kDouble;
  else if (accept(Keyword::kBool))
    constant_type = ValueType::kBool;
  parse_constant(file, constant_type, at);
}

// "formula name = expression;", the keyword taken.
void Parser::parse_formula(ModelFile& file) {
  NamedExpression f;
  f.position = position_of(peek());
  f.name = expect_identifier("for the formula");
  expect(Token::kEq, "after the formula's name");
  f.expression = parse_expression(false);
  expect(Token::kSemicolon, "after the formula");
  file.formulas.push_back(std::move(f));
}

// "label "name" = expression;", the keyword taken.
void Parser::parse_label(ModelFile& file) {
  NamedExpression lab;
  lab.position = position_of(peek());
  if (!accept(Token::kQuote)) {
    if (next_is(Token::kIdentifier))
      fail_here("label names must be in double quotes: label \"" + std::string(peek().text) + "\" = ...;");
    fail_here("expected a label name in double quotes");
  }
  if (next_is(Token::kIdentifier) || next_is(Token::kKeyword))
    lab.name = std::string(take().text);
  else
    fail_here("expected the label's name");
  expect(Token::kQuote, "closing the label's name");
  expect(Token::kEq, "after the label's name");
  lab.expression = parse_expression(false);
  expect(Token::kSemicolon, "after the label");
  file.labels.push_back(std::move(lab));
}

// "system ... endsystem", the keyword taken.
void Parser::parse_system(ModelFile& file, Position at) {
  if (file.system) fail_at(at, "there are two system ... endsystem blocks (named systems are not supported)");
  if (next_is(Token::kQuote)) refuse_here("named systems (system \"name\" ... endsystem) are not supported");
  file.system = parse_system_full_parallel();
  file.system_position = at;
  expect(Keyword::kEndSystem, "after the system's expression");
}

// One item of the model file that starts with a keyword; false when the keyword starts none.
bool Parser::parse_keyword_item(ModelFile& file, const Lexeme& l, Position at) {
  if (const auto type = model_keyword(l.keyword)) {
    take();
    if (file.keyword) fail_at(at, "there are two model type declarations");
    file.keyword = *type;
    file.keyword_position = at;
    return true;
  }
  switch (l.keyword) {
    case Keyword::kConst:
      take();
      parse_typed_constant(file, at);
      return true;
    case Keyword::kRate:
    case Keyword::kProb:
      take();
      parse_constant(file, ValueType::kDouble, at);
      return true;
    case Keyword::kFormula:
      take();
      parse_formula(file);
      return true;
    case Keyword::kLabel:
      take();
      parse_label(file);
      return true;
    case Keyword::kGlobal:
      take();
      file.globals.push_back(parse_declaration());
      return true;
    case Keyword::kModule:
      take();
      file.modules.push_back(parse_module(at));
      return true;
    case Keyword::kRewards:
      take();
      file.rewards.push_back(parse_rewards(at));
      return true;
    case Keyword::kInit:
      take();
      if (file.init) fail_at(at, "there are two init ... endinit blocks");
      file.init = parse_expression(false);
      file.init_position = at;
      expect(Keyword::kEndInit, "after the initial states' expression");
      return true;
    case Keyword::kObservables:
    case Keyword::kObservable:
      file.has_observables = true;
      file.observables_position = at;
      // Skip to the end of the construct: the model type check refuses the model with a clear message.
      take();
      while (!next_is(Token::kEnd) && !next_is(Keyword::kEndObservables) && !next_is(Token::kSemicolon)) take();
      take();
      return true;
    case Keyword::kSystem:
      take();
      parse_system(file, at);
      return true;
    default:
      return false;
  }
}

ModelFile Parser::parse_model_file() {
  ModelFile file;
  file.name = file_;
  while (!next_is(Token::kEnd)) {
    const Lexeme& l = peek();
    const Position at = position_of(l);
    if (l.token == Token::kKeyword && parse_keyword_item(file, l, at)) continue;
    if (l.token == Token::kIdentifier && is_model_type_word(l.text)) {
      throw Unsupported(
          file_, at.line, at.column,
          "model type '" + std::string(l.text) + "' is not supported (carepath reads dtmc, mdp and ctmc models)");
    }
    fail_here("expected a model type, const, formula, label, global, module, rewards, init or system; found " +
              describe(l));
  }
  return file;
}

}  // namespace carepath::mdp::prism::detail
