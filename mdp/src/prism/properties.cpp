// PRISM properties files over PRISM-language models (PrismParser.jj's PropertiesFile, ExpressionProb,
// ExpressionReward, TimeBound): parsed with the model language's expression parser, names resolved against
// the model (constants, variables, formulas) and the file's own constants, state formulas turned into sets
// of a built model's states for the engine's check().
#include <carepath/mdp/prism_properties.hpp>

#include "expression.hpp"
#include "model_definition.hpp"
#include "property_file.hpp"
#include "state_function.hpp"

#include <fstream>
#include <functional>
#include <sstream>

namespace carepath::mdp::prism {
namespace detail {
namespace {

[[noreturn]] void fail(const std::string& file, Position at, const std::string& problem) {
  throw LanguageError(file, at.line, at.column, problem);
}

// Resolves and type-checks the expressions added since `from_property` / `from_label`.
// The file's constants resolved and checked: each of its declared type (a double may take an integer) and
// constant.
void resolve_constants(PropertyFile& f) {
  auto resolve_one = [&](Expression& e) { resolve(e, *f.model, f.constant_types, f.name); };
  for (std::size_t i = 0; i < f.constant_values.size(); ++i) {
    if (!f.constant_values[i]) continue;
    resolve_one(*f.constant_values[i]);
    const ValueType declared = f.constant_types[i].type;
    const ValueType got = f.constant_values[i]->type;
    if (!(got == declared || (declared == ValueType::kDouble && got == ValueType::kInt))) {
      fail(f.name, f.constant_positions[i],
           "constant " + f.constant_types[i].name + " is declared " + std::string(type_name(declared)) +
               " but its value is " + std::string(type_name(got)));
    }
    if (reads_variables(*f.constant_values[i]))
      fail(f.name, f.constant_positions[i], "the value of constant " + f.constant_types[i].name + " must be constant");
  }
}

// The evaluation order of the file's constants (each after those it reads), refusing cycles.
void order_constants(PropertyFile& f) {
  const std::size_t model_constants = f.model->constants.size();
  std::vector<int> state(f.constant_values.size(), 0);
  std::function<void(std::size_t)> order = [&](std::size_t i) {
    if (state[i] == 2) return;
    if (state[i] == 1)
      fail(f.name, f.constant_positions[i],
           "the definition of constant " + f.constant_types[i].name + " depends on itself");
    state[i] = 1;
    if (f.constant_values[i]) {
      visit(*f.constant_values[i], [&](const Expression& e) {
        if (e.kind == ExprKind::kConstant && static_cast<std::size_t>(e.variable) >= model_constants)
          order(static_cast<std::size_t>(e.variable) - model_constants);
      });
    }
    state[i] = 2;
    f.constant_order.push_back(static_cast<std::uint32_t>(i));
  };
  for (std::size_t i = 0; i < f.constant_values.size(); ++i) order(i);
}

void resolve_file(PropertyFile& f, std::size_t from_property, std::size_t from_label, bool constants) {
  auto resolve_one = [&](Expression& e) { resolve(e, *f.model, f.constant_types, f.name); };
  if (constants) {
    resolve_constants(f);
    order_constants(f);
  }
  for (std::size_t i = from_label; i < f.labels.size(); ++i) {
    resolve_one(f.labels[i].expression);
    if (f.labels[i].expression.type != ValueType::kBool)
      fail(f.name, f.labels[i].position, "label \"" + f.labels[i].name + "\" must be a boolean expression");
  }
  for (std::size_t i = from_property; i < f.properties.size(); ++i) {
    ParsedProperty& p = f.properties[i];
    auto boolean = [&](Expression& e, const char* what) {
      resolve_one(e);
      if (e.type != ValueType::kBool) fail(f.name, e.position, std::string(what) + " must be a boolean state formula");
    };
    boolean(p.target, "the target");
    if (p.left) boolean(*p.left, "the left side of U");
    auto integer = [&](Expression& e, const char* what) {
      resolve_one(e);
      if (e.type != ValueType::kInt) fail(f.name, e.position, std::string(what) + " must be an integer");
      if (reads_variables(e)) fail(f.name, e.position, std::string(what) + " must be constant");
    };
    if (p.bound) integer(*p.bound, "a step bound");
    if (p.reward_index) integer(*p.reward_index, "a reward structure's index");
  }
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path.string() + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  if (s.find('\0') != std::string::npos) throw ModelError(path.string() + ": not a text file (it holds a NUL byte)");
  return s;
}

// Every constant value the file's expressions read: the model's, then the file's own (evaluated, or given).
std::vector<Value> all_constants(const PropertyFile& f, const BuiltModel& built, const ConstantValues& given) {
  std::vector<Value> values;
  for (const auto& c : f.model->constants) {
    const auto it = built.constants.find(c.name);
    if (it == built.constants.end())
      throw ModelError(f.name + ": the built model has no value of constant " + c.name +
                       " (built from another model?)");
    values.push_back(it->second);
  }
  const std::size_t base = values.size();
  values.resize(base + f.constant_types.size());
  for (const std::uint32_t i : f.constant_order) {
    const auto& decl = f.constant_types[i];
    const Expression* definition = f.constant_values[i] ? &*f.constant_values[i] : nullptr;
    values[base + i] = constant_value(f.name, decl.name, decl.type, definition, values, given);
  }
  return values;
}

// The states satisfying a boolean expression: labels as sets, boolean structure over labels as set algebra,
// every label-free part evaluated state by state.
class StateSets {
 public:
  StateSets(const PropertyFile& f, const BuiltModel& built, std::vector<Value> constants,
            std::function<const BitSet*(const std::string&)> label)
      : f_(f), built_(built), constants_(std::move(constants)), label_(std::move(label)) {}

  BitSet of(const Expression& e) const {
    const std::size_t n = built_.model.state_count();
    if (!contains_label(e)) return evaluated(e);
    switch (e.kind) {
      case ExprKind::kLabel: {
        const BitSet* set = label_(e.name);
        if (set == nullptr) {
          std::string known;
          for (const auto& name : built_.model.label_names())
            known += (known.empty() ? "" : ", ") + ("\"" + name + "\"");
          for (const auto& l : f_.labels) known += (known.empty() ? "" : ", ") + ("\"" + l.name + "\"");
          fail(f_.name, e.position,
               "unknown label \"" + e.name + "\" (there are " + (known.empty() ? std::string("none") : known) + ")");
        }
        return *set;
      }
      case ExprKind::kUnary: {
        BitSet s = of(e.operands[0]);
        s.flip();
        return s;
      }
      case ExprKind::kAnd:
      case ExprKind::kOr: {
        BitSet s = of(e.operands[0]);
        for (std::size_t i = 1; i < e.operands.size(); ++i) {
          if (e.kind == ExprKind::kAnd)
            s &= of(e.operands[i]);
          else
            s |= of(e.operands[i]);
        }
        return s;
      }
      case ExprKind::kBinary:
        if (e.op == Operator::kImplies || e.op == Operator::kIff ||
            ((e.op == Operator::kEq || e.op == Operator::kNe) && e.operands[0].type == ValueType::kBool)) {
          BitSet a = of(e.operands[0]);
          const BitSet b = of(e.operands[1]);
          if (e.op == Operator::kImplies) {
            a.flip();
            a |= b;
            return a;
          }
          BitSet result(n);
          for (std::size_t s = 0; s < n; ++s) {
            if ((a.test(s) == b.test(s)) == (e.op != Operator::kNe)) result.set(s);
          }
          return result;
        }
        break;
      case ExprKind::kIte:
        if (e.type == ValueType::kBool) {
          BitSet c = of(e.operands[0]);
          BitSet a = of(e.operands[1]);
          BitSet b = of(e.operands[2]);
          a &= c;
          c.flip();
          b &= c;
          a |= b;
          return a;
        }
        break;
      default:
        break;
    }
    fail(f_.name, e.position, "a label can only be combined with !, &, |, =>, <=> and ? : here");
  }

 private:
  static bool contains_label(const Expression& e) {
    if (e.kind == ExprKind::kLabel) return true;
    for (const auto& o : e.operands) {
      if (contains_label(o)) return true;
    }
    return false;
  }

  BitSet evaluated(const Expression& e) const {
    const std::size_t n = built_.model.state_count();
    Expression folded = e;
    EvaluationError error;
    if (!fold(folded, constants_, error)) fail(f_.name, error.position, error.problem);
    BitSet out(n);
    if (folded.is_literal()) {
      if (folded.value.integer != 0) out = BitSet(n, true);
      return out;
    }
    std::vector<VariableRange> ranges;
    for (const auto& v : built_.variables) ranges.push_back(VariableRange{v.low, v.high});
    const StateFunction function(std::move(folded), ranges);
    std::vector<std::int32_t> values(built_.states.variables());
    for (std::size_t s = 0; s < n; ++s) {
      built_.states.values(s, values.data());
      bool holds = false;
      if (!function.boolean(values.data(), holds)) {
        Value ignored;
        EvaluationError why;
        evaluate(function.expression(), {}, values, ignored, why);
        fail(f_.name, why.position, why.problem + " in state " + std::to_string(s));
      }
      if (holds) out.set(s);
    }
    return out;
  }

  const PropertyFile& f_;
  const BuiltModel& built_;
  std::vector<Value> constants_;
  std::function<const BitSet*(const std::string&)> label_;
};

}  // namespace
}  // namespace detail

PropertySource PropertySource::parse(std::string_view text, const ModelSource& model, std::string name) {
  PropertySource source;
  source.file_ = std::make_shared<detail::PropertyFile>();
  source.file_->model = model.shared_definition();
  source.file_->name = std::move(name);
  detail::parse_properties(text, source.file_->name, *source.file_, false);
  detail::resolve_file(*source.file_, 0, 0, true);
  return source;
}

PropertySource PropertySource::read(const std::filesystem::path& path, const ModelSource& model) {
  return parse(detail::read_text(path), model, path.string());
}

void PropertySource::add(std::string_view text, std::string name) {
  detail::PropertyFile& f = *file_;
  const std::size_t before = f.properties.size();
  const std::string saved = f.name;
  f.name = std::move(name);
  try {
    detail::parse_properties(text, f.name, f, true);
    if (f.properties.size() == before) throw LanguageError(f.name, 1, 1, "no property given");
    detail::resolve_file(f, before, f.labels.size(), false);
  } catch (...) {
    f.properties.resize(before);
    f.name = saved;
    throw;
  }
  f.name = saved;
}

std::size_t PropertySource::size() const noexcept {
  return file_->properties.size();
}
const std::string& PropertySource::text(std::size_t i) const {
  return file_->properties.at(i).text;
}
const std::string& PropertySource::property_name(std::size_t i) const {
  return file_->properties.at(i).name;
}
const std::vector<UndefinedConstant>& PropertySource::undefined_constants() const noexcept {
  return file_->undefined;
}

std::ptrdiff_t PropertySource::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < file_->properties.size(); ++i) {
    if (file_->properties[i].name == name) return static_cast<std::ptrdiff_t>(i);
  }
  std::size_t number = 0;
  for (const char c : name) {
    if (c < '0' || c > '9') return -1;
    number = number * 10 + static_cast<std::size_t>(c - '0');
    if (number > file_->properties.size()) return -1;
  }
  if (name.empty() || number == 0 || number > file_->properties.size()) return -1;
  return static_cast<std::ptrdiff_t>(number - 1);
}

void PropertySource::define_labels(BuiltModel& built, const ConstantValues& constants) const {
  const detail::PropertyFile& f = *file_;
  const auto values = detail::all_constants(f, built, constants);
  for (const auto& l : f.labels) {
    const detail::StateSets sets(f, built, values, [&](const std::string& name) { return built.model.label(name); });
    built.model.set_label(l.name, sets.of(l.expression));
  }
}

Property PropertySource::instantiate(std::size_t i, const BuiltModel& built, const ConstantValues& constants) const {
  const detail::PropertyFile& f = *file_;
  const detail::ParsedProperty& p = f.properties.at(i);
  const auto values = detail::all_constants(f, built, constants);
  // Labels: the model's (and those define_labels added), else the file's, computed on demand.
  std::vector<std::pair<std::string, std::shared_ptr<BitSet>>> file_labels;
  std::function<const BitSet*(const std::string&)> lookup = [&](const std::string& name) -> const BitSet* {
    if (const BitSet* set = built.model.label(name)) return set;
    for (const auto& [n, set] : file_labels) {
      if (n == name) return set.get();
    }
    for (const auto& l : f.labels) {
      if (l.name != name) continue;
      const detail::StateSets sets(f, built, values, lookup);
      file_labels.emplace_back(name, std::make_shared<BitSet>(sets.of(l.expression)));
      return file_labels.back().second.get();
    }
    return nullptr;
  };
  const detail::StateSets sets(f, built, values, lookup);
  auto state_formula = [&](const detail::Expression& e) {
    StateFormula formula;
    formula.kind = StateFormula::Kind::kStates;
    formula.states = std::make_shared<const BitSet>(sets.of(e));
    return formula;
  };
  auto integer = [&](const detail::Expression& e) {
    Value v;
    detail::EvaluationError error;
    if (!detail::evaluate(e, values, {}, v, error))
      throw LanguageError(f.name, error.position.line, error.position.column, error.problem);
    return v.integer;
  };
  Property out;
  out.kind = p.kind;
  out.objective = p.objective;
  out.reward_name = p.reward_name;
  out.text = p.text;
  if (p.reward_index) {
    const std::int64_t k = integer(*p.reward_index);
    if (k < 1)
      throw LanguageError(f.name, p.position.line, p.position.column,
                          "reward structure index " + std::to_string(k) + " (they count from 1)");
    out.reward_index = static_cast<std::size_t>(k - 1);
  }
  if (p.bound) {
    std::int64_t k = integer(*p.bound);
    if (p.strict_bound) --k;
    if (k < 0)
      throw LanguageError(f.name, p.bound->position.line, p.bound->position.column, "the step bound is negative");
    out.step_bound = static_cast<std::uint64_t>(k);
  }
  out.target = state_formula(p.target);
  if (p.left) out.left = state_formula(*p.left);
  return out;
}

}  // namespace carepath::mdp::prism
