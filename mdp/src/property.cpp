// A small recursive-descent parser for the supported PRISM property forms, and their evaluation.
#include <carepath/mdp/property.hpp>

#include "line_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace carepath::mdp {
namespace {

// The shortest decimal that reads back to x ("-0.5", "1e-07").
std::string shortest_decimal(double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

// The text with control bytes spelled out (\n, \x00), so that a message quoting it is one line and is
// not cut short at a NUL.
std::string printable(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (ch == '\n') {
      out.append("\\n");
    } else if (byte < 0x20 || byte == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out.append("\\x");
      out.push_back(kHex[byte >> 4]);
      out.push_back(kHex[byte & 15]);
    } else {
      out.push_back(ch);
    }
  }
  return out;
}

class Parser {
 public:
  Parser(const std::string& text, const PropertyConstants& constants) : text_(text), constants_(constants) {}

  StateFormula formula_alone() {
    StateFormula f = disjunction();
    skip();
    if (pos_ != text_.size()) fail("unexpected text after the formula");
    return f;
  }

  Property property() {
    Property p;
    p.text = text_;
    skip();
    if (accept("P")) {
      p.kind = Property::Kind::kProbability;
    } else if (accept("R")) {
      p.kind = Property::Kind::kReward;
      skip();
      if (accept("{")) {
        p.reward_name = quoted();
        expect("}");
      }
    } else {
      fail("expected 'P' or 'R'");
    }
    if (accept("max"))
      p.objective = Objective::kMaximize;
    else if (accept("min"))
      p.objective = Objective::kMinimize;
    expect("=");
    expect("?");
    expect("[");
    skip();
    if (peek_word("F") || (text_.compare(pos_, 2, "F<") == 0)) {
      accept("F");
      p.step_bound = bound();
      p.target = disjunction();
    } else {
      StateFormula left = disjunction();
      if (!peek_word("U") && text_.compare(pos_, 2, "U<") != 0)
        fail("expected 'U' (only F and U path formulas are supported)");
      accept("U");
      if (p.kind == Property::Kind::kReward) fail("reward properties take F, not U");
      p.step_bound = bound();
      p.left = std::move(left);
      p.target = disjunction();
    }
    if (p.kind == Property::Kind::kReward && p.step_bound) fail("step-bounded reward properties are not supported");
    expect("]");
    skip();
    if (pos_ < text_.size() && text_[pos_] == ';') ++pos_;
    skip();
    if (pos_ != text_.size()) fail("unexpected text after the property");
    return p;
  }

 private:
  // a | b | c is one kOr node of three operands (and & likewise), so that a long chain nests no deeper
  // than one level: parsing, evaluation and destruction recurse only through parentheses and !.
  StateFormula disjunction() {
    StateFormula f = conjunction();
    if (!accept("|")) return f;
    StateFormula chain = n_ary(StateFormula::Kind::kOr, std::move(f));
    do {
      chain.operands.push_back(conjunction());
    } while (accept("|"));
    return chain;
  }
  StateFormula conjunction() {
    StateFormula f = unary();
    if (!accept("&")) return f;
    StateFormula chain = n_ary(StateFormula::Kind::kAnd, std::move(f));
    do {
      chain.operands.push_back(unary());
    } while (accept("&"));
    return chain;
  }
  StateFormula unary() {
    skip();
    if (accept("!")) {
      const Nesting level(*this);
      StateFormula f;
      f.kind = StateFormula::Kind::kNot;
      f.operands.push_back(unary());
      return f;
    }
    if (accept("(")) {
      const Nesting level(*this);
      StateFormula f = disjunction();
      expect(")");
      return f;
    }
    StateFormula f;
    if (pos_ < text_.size() && text_[pos_] == '"') {
      f.kind = StateFormula::Kind::kLabel;
      f.label = quoted();
      return f;
    }
    // An operand: true, false, an integer or a name; a comparison when an operator follows.
    const std::size_t at = pos_;
    const Operand left = operand();
    skip();
    const std::optional<StateFormula::Comparison> comparison = comparison_operator();
    if (!comparison) {
      if (left.kind == Operand::Kind::kBoolean) {
        f.kind = left.value != 0 ? StateFormula::Kind::kTrue : StateFormula::Kind::kFalse;
      } else if (left.kind == Operand::Kind::kName) {
        f.kind = StateFormula::Kind::kVariable;
        f.label = left.name;
      } else {
        pos_ = at;
        fail("expected a formula, found a number without a comparison");
      }
      return f;
    }
    f.kind = StateFormula::Kind::kCompare;
    f.comparison = *comparison;
    f.sides.push_back(left);
    skip();
    f.sides.push_back(operand());
    return f;
  }
  Operand operand() {
    skip();
    Operand o;
    std::size_t end = pos_;
    if (end < text_.size() && (text_[end] == '-' || std::isdigit(static_cast<unsigned char>(text_[end])))) {
      if (text_[end] == '-') ++end;
      const std::size_t digits = end;
      while (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) ++end;
      if (end == digits) fail("expected a number after '-'");
      if (!detail::parse_int(std::string_view(text_).substr(pos_, end - pos_), o.value))
        fail("the number does not fit in 64 bits");
      pos_ = end;
      return o;
    }
    if (end < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) {
      while (end < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) ++end;
      const std::string name = text_.substr(pos_, end - pos_);
      pos_ = end;
      if (name == "true" || name == "false") {
        o.kind = Operand::Kind::kBoolean;
        o.value = name == "true" ? 1 : 0;
      } else if (const auto c = constants_.find(name); c != constants_.end()) {
        o.value = c->second;
      } else {
        o.kind = Operand::Kind::kName;
        o.name = name;
      }
      return o;
    }
    fail("expected a label such as \"goal\", a variable, a comparison such as s=3, true or false");
  }
  std::optional<StateFormula::Comparison> comparison_operator() {
    using C = StateFormula::Comparison;
    if (accept("!=")) return C::kNotEqual;
    if (accept("<=")) return C::kLessEqual;
    if (accept(">=")) return C::kGreaterEqual;
    if (accept("=")) return C::kEqual;
    if (accept("<")) return C::kLess;
    if (accept(">")) return C::kGreater;
    return std::nullopt;
  }
  static StateFormula n_ary(StateFormula::Kind kind, StateFormula first) {
    StateFormula f;
    f.kind = kind;
    f.operands.push_back(std::move(first));
    return f;
  }
  // One level of parentheses or !, bounded by kMaxPropertyNesting so that deep input is an error, not a
  // stack overflow (here or in evaluate and the destructor, which recurse as deep).
  class Nesting {
   public:
    explicit Nesting(Parser& parser) : parser_(parser) {
      if (++parser_.depth_ > kMaxPropertyNesting)
        parser_.fail("formula nested more than " + std::to_string(kMaxPropertyNesting) +
                     " levels deep (parentheses and !)");
    }
    ~Nesting() { --parser_.depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };
  std::optional<std::uint64_t> bound() {
    skip();
    if (!accept("<=")) return std::nullopt;
    skip();
    std::size_t end = pos_;
    while (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) ++end;
    if (end == pos_) fail("expected a step count after '<='");
    std::uint64_t k = 0;
    if (!detail::parse_uint(std::string_view(text_).substr(pos_, end - pos_), k))
      fail("the step count after '<=' is too large (at most 2^64 - 1)");
    pos_ = end;
    return k;
  }
  std::string quoted() {
    skip();
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a quoted label such as \"goal\"");
    const auto end = text_.find('"', pos_ + 1);
    if (end == std::string::npos) fail("unterminated quoted label");
    std::string s = text_.substr(pos_ + 1, end - pos_ - 1);
    pos_ = end + 1;
    return s;
  }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool peek_word(const char* word) {
    skip();
    const std::string w(word);
    if (text_.compare(pos_, w.size(), w) != 0) return false;
    const std::size_t after = pos_ + w.size();
    return after >= text_.size() || !(std::isalnum(static_cast<unsigned char>(text_[after])) || text_[after] == '_');
  }
  bool accept(const char* token) {
    skip();
    const std::string t(token);
    if (text_.compare(pos_, t.size(), t) == 0) {
      pos_ += t.size();
      return true;
    }
    return false;
  }
  void expect(const char* token) {
    if (!accept(token)) fail(std::string("expected '") + token + "'");
  }
  [[noreturn]] void fail(const std::string& what) const {
    // A long property is quoted by its first kQuoted bytes, so that the message stays one short line.
    constexpr std::size_t kQuoted = 120;
    const std::string quoted = text_.size() <= kQuoted ? printable(text_) : printable(text_.substr(0, kQuoted)) + "...";
    throw std::invalid_argument("property '" + quoted + "', at column " + std::to_string(pos_ + 1) + ": " + what);
  }
  const std::string& text_;
  const PropertyConstants& constants_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Property parse_property(const std::string& text, const PropertyConstants& constants) {
  return Parser(text, constants).property();
}

StateFormula parse_state_formula(const std::string& text, const PropertyConstants& constants) {
  return Parser(text, constants).formula_alone();
}

std::pair<std::string, std::int64_t> parse_constant(std::string_view definition) {
  const auto eq = definition.find('=');
  std::int64_t value = 0;
  if (eq == std::string_view::npos || !detail::is_identifier(definition.substr(0, eq)) ||
      !detail::parse_int(definition.substr(eq + 1), value)) {
    throw std::invalid_argument("'" + std::string(definition) + "': expected NAME=INTEGER, e.g. final=8");
  }
  return {std::string(definition.substr(0, eq)), value};
}

void add_constants(std::string_view list, PropertyConstants& constants) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const auto constant = parse_constant(list.substr(start, comma - start));
    start = comma + 1;
    if (!constants.insert(constant).second) throw std::invalid_argument("'" + constant.first + "' is given twice");
  }
}

PropertiesFile read_properties(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ModelError(path + ": is a folder, not a file");
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open the file for reading");
  PropertiesFile file;
  std::string line;
  std::size_t number = 0;
  auto fail = [&](const std::string& what) { throw ModelError(path + ":" + std::to_string(number) + ": " + what); };
  auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return std::string();
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
  };
  while (std::getline(in, line)) {
    ++number;
    line = trim(line);
    if (line.empty() || line.rfind("//", 0) == 0) continue;
    while (!line.empty() && line.back() == ';') line = trim(line.substr(0, line.size() - 1));
    if (line.rfind("label", 0) == 0 && line.size() > 5 && (line[5] == ' ' || line[5] == '"')) {
      // label "name" = formula
      const auto open = line.find('"');
      const auto close = open == std::string::npos ? open : line.find('"', open + 1);
      const auto eq = close == std::string::npos ? close : line.find('=', close);
      if (eq == std::string::npos || trim(line.substr(5, open - 5)).size() != 0 ||
          trim(line.substr(close + 1, eq - close - 1)).size() != 0) {
        fail("expected label \"name\" = formula");
      }
      file.labels.emplace_back(line.substr(open + 1, close - open - 1), trim(line.substr(eq + 1)));
    } else if (line.rfind("const", 0) == 0 && line.size() > 5 && line[5] == ' ') {
      // const int name [= value]
      std::istringstream words(line.substr(6));
      std::string type, rest;
      words >> type;
      std::getline(words, rest);
      if (type != "int")
        fail("only integer constants are supported ('const int name = value'), found 'const " + type + "'");
      const auto eq = rest.find('=');
      const std::string name = trim(rest.substr(0, eq));
      if (!detail::is_identifier(name)) fail("expected a constant's name after 'const int', found '" + name + "'");
      if (file.constants.count(name) != 0 || std::find(file.undefined_constants.begin(), file.undefined_constants.end(),
                                                       name) != file.undefined_constants.end()) {
        fail("constant '" + name + "' is declared twice");
      }
      if (eq == std::string::npos) {
        file.undefined_constants.push_back(name);
      } else {
        const std::string text = trim(rest.substr(eq + 1));
        std::int64_t value = 0;
        if (!detail::parse_int(text, value)) {
          fail("the value of constant '" + name + "' must be an integer, found '" + text + "'");
        }
        file.constants.emplace(name, value);
      }
    } else {
      file.properties.push_back(line);
      file.property_lines.push_back(number);
    }
  }
  return file;
}

std::vector<std::string> read_properties_file(const std::string& path) {
  return read_properties(path).properties;
}

void define_labels(Model& model, const PropertiesFile& file, const PropertyConstants& constants) {
  for (const auto& [name, formula] : file.labels) {
    if (name == "init" || name == "deadlock")
      throw ModelError("label \"" + name + "\" is built in and cannot be defined");
    try {
      model.set_label(name, evaluate(model, parse_state_formula(formula, constants)));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("label \"" + name + "\": " + e.what());
    } catch (const ModelError& e) {
      throw ModelError("label \"" + name + "\": " + e.what());
    }
  }
}

namespace {

// The variable a name stands for, or a ModelError saying what is missing.
std::size_t variable_of(const Model& model, const std::string& name) {
  const StateValuations* v = model.state_valuations();
  const std::size_t index = v == nullptr ? StateValuations::kNoVariable : v->variable_index(name);
  if (index == StateValuations::kNoVariable && model.label(name) != nullptr) {
    throw ModelError("'" + name + "' is a label of the model: write it quoted, \"" + name + "\"");
  }
  if (v == nullptr) {
    throw ModelError("'" + name +
                     "' is not a constant, and the model has no state valuations to read it as a variable " +
                     "(give its .sta file)");
  }
  if (index == StateValuations::kNoVariable) {
    std::string known;
    for (const auto& variable : v->variables) known += (known.empty() ? "" : ", ") + variable;
    throw ModelError("unknown variable or constant '" + name + "' (the model's variables: " + known + ")");
  }
  return index;
}

BitSet compare(const Model& model, const StateFormula& f) {
  using C = StateFormula::Comparison;
  struct Side {
    std::size_t variable = StateValuations::kNoVariable;  // or a fixed value
    std::int64_t value = 0;
    bool boolean = false;
  };
  auto side_of = [&](const Operand& o) {
    Side side;
    if (o.kind == Operand::Kind::kName) {
      side.variable = variable_of(model, o.name);
      side.boolean = model.state_valuations()->is_boolean[side.variable] != 0;
    } else {
      side.value = o.value;
      side.boolean = o.kind == Operand::Kind::kBoolean;
    }
    return side;
  };
  auto spelled = [](const Operand& o) {
    return o.kind == Operand::Kind::kName      ? o.name
           : o.kind == Operand::Kind::kBoolean ? (o.value ? "true" : "false")
                                               : std::to_string(o.value);
  };
  const Side left = side_of(f.sides[0]);
  const Side right = side_of(f.sides[1]);
  if (left.boolean != right.boolean) {
    throw ModelError("cannot compare " + spelled(f.sides[0]) + " (" + (left.boolean ? "boolean" : "integer") +
                     ") with " + spelled(f.sides[1]) + " (" + (right.boolean ? "boolean" : "integer") + ")");
  }
  if (left.boolean && f.comparison != C::kEqual && f.comparison != C::kNotEqual) {
    throw ModelError("booleans compare with = and != only (" + spelled(f.sides[0]) + ", " + spelled(f.sides[1]) + ")");
  }
  const StateValuations* v = model.state_valuations();
  BitSet holds(model.state_count());
  for (std::size_t s = 0; s < model.state_count(); ++s) {
    const std::int64_t a = left.variable == StateValuations::kNoVariable ? left.value : v->value(s, left.variable);
    const std::int64_t b = right.variable == StateValuations::kNoVariable ? right.value : v->value(s, right.variable);
    bool yes = false;
    switch (f.comparison) {
      case C::kEqual:
        yes = a == b;
        break;
      case C::kNotEqual:
        yes = a != b;
        break;
      case C::kLess:
        yes = a < b;
        break;
      case C::kLessEqual:
        yes = a <= b;
        break;
      case C::kGreater:
        yes = a > b;
        break;
      case C::kGreaterEqual:
        yes = a >= b;
        break;
    }
    if (yes) holds.set(s);
  }
  return holds;
}

}  // namespace

bool uses_variables(const StateFormula& f) noexcept {
  if (f.kind == StateFormula::Kind::kVariable || f.kind == StateFormula::Kind::kCompare) return true;
  for (const StateFormula& operand : f.operands) {
    if (uses_variables(operand)) return true;
  }
  return false;
}

bool uses_variables(const Property& p) noexcept {
  return uses_variables(p.target) || (p.left && uses_variables(*p.left));
}

BitSet evaluate(const Model& model, const StateFormula& f) {
  const std::size_t n = model.state_count();
  switch (f.kind) {
    case StateFormula::Kind::kVariable: {
      const std::size_t index = variable_of(model, f.label);
      const StateValuations* v = model.state_valuations();
      if (v->is_boolean[index] == 0)
        throw ModelError("variable '" + f.label + "' is an integer: compare it, e.g. " + f.label + "=1");
      BitSet holds(n);
      for (std::size_t s = 0; s < n; ++s) {
        if (v->value(s, index) != 0) holds.set(s);
      }
      return holds;
    }
    case StateFormula::Kind::kCompare:
      return compare(model, f);
    case StateFormula::Kind::kStates:
      if (f.states == nullptr || f.states->size() != n) {
        throw ModelError("a state set of " + std::to_string(f.states == nullptr ? 0 : f.states->size()) +
                         " states used on a model of " + std::to_string(n) + " states");
      }
      return *f.states;
    case StateFormula::Kind::kTrue:
      return BitSet(n, true);
    case StateFormula::Kind::kFalse:
      return BitSet(n, false);
    case StateFormula::Kind::kLabel: {
      const BitSet* set = model.label(f.label);
      if (set == nullptr && f.label == "init") {
        BitSet init(n);
        init.set(model.initial_state());
        return init;
      }
      if (set == nullptr) {
        std::string known;
        for (const auto& name : model.label_names()) known += (known.empty() ? "" : ", ") + ("\"" + name + "\"");
        throw ModelError("unknown label \"" + f.label + "\" (the model has " + (known.empty() ? "none" : known) + ")");
      }
      return *set;
    }
    case StateFormula::Kind::kNot: {
      BitSet s = evaluate(model, f.operands[0]);
      s.flip();
      return s;
    }
    case StateFormula::Kind::kAnd: {
      BitSet s = evaluate(model, f.operands.at(0));
      for (std::size_t i = 1; i < f.operands.size(); ++i) s &= evaluate(model, f.operands[i]);
      return s;
    }
    case StateFormula::Kind::kOr: {
      BitSet s = evaluate(model, f.operands.at(0));
      for (std::size_t i = 1; i < f.operands.size(); ++i) s |= evaluate(model, f.operands[i]);
      return s;
    }
  }
  return BitSet(n);
}

Result check(const Model& model, const Property& p, const SolverOptions& options, Solver& solver) {
  Result r;
  check(model, p, options, solver, r);
  return r;
}

namespace {

// Both check()s: `analysis` (of `model`) kept across calls, or nullptr.
void check_property(const Model& model, ModelAnalysis* analysis, const Property& p, const SolverOptions& options,
                    Solver& solver, Result& result) {
  Objective objective = Objective::kMaximize;
  const ModelType type = model.type();
  if (p.objective) {
    objective = *p.objective;
  } else if (type == ModelType::kMdp || type == ModelType::kLts) {
    throw ModelError(std::string(p.kind == Property::Kind::kReward ? "R=?" : "P=?") +
                     " needs a DTMC or CTMC; this model is " + (type == ModelType::kLts ? "an LTS" : "an MDP") +
                     ": use " + (p.kind == Property::Kind::kReward ? "Rmax or Rmin" : "Pmax or Pmin"));
  }
  if (type == ModelType::kCtmc && p.step_bound) {
    // F<=t on a CTMC bounds time, not steps: that needs uniformisation of the rates (Model::rates()).
    throw ModelError(
        "time-bounded properties of CTMCs (F<=t, U<=t) are not supported yet; unbounded ones use the embedded DTMC");
  }
  const BitSet target = evaluate(model, p.target);
  if (p.kind == Property::Kind::kReward) {
    const RewardStructure* reward = nullptr;
    if (p.reward_index) {
      if (*p.reward_index >= model.rewards().size()) {
        throw ModelError("no reward structure " + std::to_string(*p.reward_index + 1) + " (the model has " +
                         std::to_string(model.rewards().size()) + ")");
      }
      reward = &model.rewards()[*p.reward_index];
    } else {
      reward = model.reward(p.reward_name);
    }
    if (reward == nullptr) {
      throw ModelError(p.reward_name.empty() ? std::string("the model has no reward structure")
                                             : "no reward structure \"" + p.reward_name + "\"");
    }
    // Expected total reward is defined here (as in PRISM and Storm) for rewards >= 0. With a negative one
    // a loop can pile up -infinity while the target is still reached with probability 1, and the engine's
    // precomputation and bounds would give a finite number for it: refuse rather than answer wrongly.
    const auto& values = reward->choice_reward;
    const auto negative = std::ranges::find_if(values, [](double r) { return r < 0.0; });
    if (negative != values.end()) {
      const auto choice = static_cast<std::uint32_t>(negative - values.begin());
      const auto gs = model.group_start();
      const auto state = static_cast<std::uint32_t>(std::upper_bound(gs.begin(), gs.end(), choice) - gs.begin() - 1);
      throw ModelError("reward structure " +
                       (reward->name.empty() ? std::string("(unnamed)") : "\"" + reward->name + "\"") +
                       " has a negative reward, " + shortest_decimal(*negative) + " on choice " +
                       std::to_string(choice - gs[state]) + " of state " + std::to_string(state) +
                       ": expected total rewards need rewards >= 0");
    }
    if (analysis != nullptr)
      solver.total_reward(*analysis, *reward, target, objective, options, result);
    else
      solver.total_reward(model, *reward, target, objective, options, result);
    return;
  }
  BitSet avoid;
  if (p.left) {
    avoid = evaluate(model, *p.left);
    avoid.flip();  // φ U ψ: leave φ (and not ψ) = fail
  }
  const BitSet* avoid_ptr = p.left ? &avoid : nullptr;
  if (p.step_bound) {
    solver.bounded_reachability(model, avoid_ptr, target, *p.step_bound, objective, options, result);
    return;
  }
  if (analysis != nullptr)
    solver.reachability(*analysis, avoid_ptr, target, objective, options, result);
  else
    solver.reachability(model, avoid_ptr, target, objective, options, result);
}

}  // namespace

void check(const Model& model, const Property& p, const SolverOptions& options, Solver& solver, Result& result) {
  check_property(model, nullptr, p, options, solver, result);
}

void check(ModelAnalysis& analysis, const Property& p, const SolverOptions& options, Solver& solver, Result& result) {
  check_property(analysis.model(), &analysis, p, options, solver, result);
}

Result check(ModelAnalysis& analysis, const Property& p, const SolverOptions& options, Solver& solver) {
  Result r;
  check(analysis, p, options, solver, r);
  return r;
}

}  // namespace carepath::mdp
