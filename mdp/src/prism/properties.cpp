// PRISM properties files over PRISM-language models (PrismParser.jj's PropertiesFile, ExpressionProb,
// ExpressionReward, TimeBound): parsed with the model language's expression parser, names resolved against
// the model (constants, variables, formulas) and the file's own constants, state formulas turned into sets
// of a built model's states for the engine's check().
#include <carepath/mdp/prism_properties.hpp>

#include "../line_reader.hpp"
#include "checker.hpp"
#include "expression.hpp"
#include "model_definition.hpp"
#include "property_file.hpp"

#include <algorithm>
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

// The file's formulas, expanded wherever a name reads one (each formula may read those before it).
void expand_file_formulas(Expression& e, const PropertyFile& f, int depth = 0) {
  if (e.kind == ExprKind::kIdentifier) {
    for (const auto& formula : f.formulas) {
      if (formula.name != e.name) continue;
      if (depth > 64) fail(f.name, e.position, "formula " + e.name + " is defined in terms of itself");
      const Position at = e.position;
      e = formula.expression;
      e.position = at;
      expand_file_formulas(e, f, depth + 1);
      return;
    }
    return;
  }
  for (auto& o : e.operands) expand_file_formulas(o, f, depth);
}

bool is_label_name(const PropertyFile& f, const std::string& name) {
  if (name == "init" || name == "deadlock") return true;
  for (const auto& l : f.model->labels) {
    if (l.name == name) return true;
  }
  for (const auto& l : f.labels) {
    if (l.name == name) return true;
  }
  return false;
}

// "name" naming a property (and no label) stands for that property, as in PRISM (before or after it).
void expand_property_references(Expression& e, const PropertyFile& f, int depth = 0) {
  if (e.kind == ExprKind::kLabel && !is_label_name(f, e.name)) {
    for (const auto& p : f.properties) {
      if (p.name != e.name || !p.refused.empty()) continue;
      if (depth > 64) fail(f.name, e.position, "property \"" + e.name + "\" refers to itself");
      e = p.parsed;
      expand_property_references(e, f, depth + 1);
      return;
    }
    return;
  }
  for (auto& o : e.operands) expand_property_references(o, f, depth);
}

// The type of a property operator (its operands typed already), refusing operands of the wrong type.
ValueType operator_type(const PropertyFile& f, Expression& e) {
  const OperatorNode& n = f.operators.at(static_cast<std::size_t>(e.variable));
  const bool continuous = f.model->type == ModelType::kCtmc;
  auto operand = [&](OperandSlot slot) -> const Expression& { return e.operands[static_cast<std::size_t>(slot)]; };
  auto boolean = [&](OperandSlot slot, const char* what) {
    if (slot == kNoOperand) return;
    if (operand(slot).type != ValueType::kBool)
      fail(f.name, operand(slot).position,
           std::string(what) + " must be a boolean state formula, but " + to_string(operand(slot)) + " is " +
               std::string(type_name(operand(slot).type)));
  };
  auto constant_number = [&](OperandSlot slot, const char* what, bool integer) {
    if (slot == kNoOperand) return;
    const Expression& x = operand(slot);
    if (x.type == ValueType::kBool || (integer && x.type != ValueType::kInt))
      fail(f.name, x.position,
           std::string(what) + " must be " + (integer ? "an integer" : "a number") + ", but " + to_string(x) + " is " +
               std::string(type_name(x.type)));
    if (reads_variables(x)) fail(f.name, x.position, std::string(what) + " must be constant: " + to_string(x));
  };
  const ValueType result = n.relation == Relation::kQuery ? ValueType::kDouble : ValueType::kBool;
  switch (n.kind) {
    case OperatorKind::kProbability:
      boolean(n.left, "the left operand of the path formula");
      boolean(n.right, "the operand of the path formula");
      constant_number(n.lower, "a time bound", !continuous);
      constant_number(n.upper, "a time bound", !continuous);
      constant_number(n.bound, "a probability bound", false);
      return result;
    case OperatorKind::kReward:
      constant_number(n.reward_index, "a reward structure's index", true);
      boolean(n.right, "the target of the reward operator");
      constant_number(n.lower, "a time bound", !continuous);
      constant_number(n.upper, "a time bound", !continuous);
      constant_number(n.bound, "a reward bound", false);
      return result;
    case OperatorKind::kSteadyState:
      boolean(n.right, "the operand of S");
      constant_number(n.bound, "a probability bound", false);
      return result;
    case OperatorKind::kExistsPath:
    case OperatorKind::kAllPaths:
      boolean(n.left, "the left operand of the path formula");
      boolean(n.right, "the operand of the path formula");
      constant_number(n.lower, "a time bound", !continuous);
      constant_number(n.upper, "a time bound", !continuous);
      return ValueType::kBool;
    case OperatorKind::kFilter: {
      boolean(n.states, "the states of a filter");
      const Expression& x = operand(n.filtered);
      const std::string op(filter_name(n.filter));
      switch (n.filter) {
        case FilterOp::kCount:
          boolean(n.filtered, "the operand of filter(count, ...)");
          return ValueType::kInt;
        case FilterOp::kForall:
        case FilterOp::kExists:
          boolean(n.filtered, ("the operand of filter(" + op + ", ...)").c_str());
          return ValueType::kBool;
        case FilterOp::kMin:
        case FilterOp::kMax:
        case FilterOp::kSum:
        case FilterOp::kAvg:
        case FilterOp::kArgmin:
        case FilterOp::kArgmax:
          if (x.type == ValueType::kBool)
            fail(f.name, x.position,
                 "the operand of filter(" + op + ", ...) must be a number, but " + to_string(x) + " is bool");
          return n.filter == FilterOp::kAvg                                         ? ValueType::kDouble
                 : (n.filter == FilterOp::kArgmin || n.filter == FilterOp::kArgmax) ? ValueType::kBool
                                                                                    : x.type;
        default:
          return x.type;
      }
    }
  }
  return result;
}

void resolve_file(PropertyFile& f, std::size_t from_property, std::size_t from_label, bool constants) {
  const std::function<ValueType(Expression&)> types = [&f](Expression& e) { return operator_type(f, e); };
  auto resolve_one = [&](Expression& e) {
    expand_file_formulas(e, f);
    resolve(e, *f.model, f.constant_types, f.name, types);
  };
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
    if (!p.refused.empty()) continue;
    expand_property_references(p.expression, f);
    resolve_one(p.expression);
  }
}

// Every constant value the file's expressions read: the model's, then the file's own (evaluated, or given).
// With `missing`, a constant left without a value (or defined from one) is marked there instead of refused:
// an error only for the properties that read it, as in PRISM.
std::vector<Value> all_constants(const PropertyFile& f, const BuiltModel& built, const ConstantValues& given,
                                 std::vector<bool>* missing = nullptr) {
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
  if (missing != nullptr) missing->assign(values.size(), false);
  for (const std::uint32_t i : f.constant_order) {
    const auto& decl = f.constant_types[i];
    const Expression* definition = f.constant_values[i] ? &*f.constant_values[i] : nullptr;
    if (missing != nullptr) {
      bool unset = definition == nullptr && given.find(decl.name) == given.end();
      if (definition != nullptr) {
        visit(*definition, [&](const Expression& e) {
          if (e.kind == ExprKind::kConstant && (*missing)[static_cast<std::size_t>(e.variable)]) unset = true;
        });
      }
      if (unset) {
        (*missing)[base + i] = true;
        values[base + i] = cast_to(Value::of_int(0), decl.type);
        continue;
      }
    }
    values[base + i] = constant_value(f.name, decl.name, decl.type, definition, values, given);
  }
  return values;
}

// Refuses a property that reads (itself or through the file's labels) a constant without a value.
void require_constants(const PropertyFile& f, const Expression& property, const std::vector<bool>& missing) {
  std::vector<const Expression*> pending{&property};
  std::vector<std::string> labels_seen;
  while (!pending.empty()) {
    const Expression* e = pending.back();
    pending.pop_back();
    visit(*e, [&](const Expression& x) {
      if (x.kind == ExprKind::kConstant && missing[static_cast<std::size_t>(x.variable)]) {
        const auto& decl = f.constant_types[static_cast<std::size_t>(x.variable) - f.model->constants.size()];
        throw std::invalid_argument("constant " + decl.name + " (" + std::string(type_name(decl.type)) + ") of " +
                                    f.name + " has no value: give it with --const " + decl.name + "=VALUE");
      }
      if (x.kind == ExprKind::kLabel &&
          std::find(labels_seen.begin(), labels_seen.end(), x.name) == labels_seen.end()) {
        labels_seen.push_back(x.name);
        for (const auto& l : f.labels) {
          if (l.name == x.name) pending.push_back(&l.expression);
        }
      }
    });
  }
}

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
  return parse(carepath::mdp::detail::read_text_file(path), model, path.string());
}

void PropertySource::add(std::string_view text, std::string name) {
  detail::PropertyFile& f = *file_;
  const std::size_t before = f.properties.size();
  const std::string saved = f.name;
  f.name = std::move(name);
  try {
    f.last_offset = 0;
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
    detail::Checker checker(f, built, values, nullptr, nullptr);
    BitSet set = checker.states(l.expression);
    built.model.set_label(l.name, std::move(set));
  }
}

Property PropertySource::instantiate(std::size_t i, const BuiltModel& built, const ConstantValues& constants) const {
  using detail::OperatorKind;
  using detail::PathKind;
  const detail::PropertyFile& f = *file_;
  const detail::ParsedProperty& p = f.properties.at(i);
  auto refuse = [&]() -> Property {
    throw LanguageError(f.name, p.position.line, p.position.column,
                        "this property is not one P or R operator of F or U; check it with PropertySource::check");
  };
  if (!p.refused.empty()) throw Unsupported(f.name, p.refused_at.line, p.refused_at.column, p.refused);
  const detail::Expression& e = p.expression;
  if (e.kind != detail::ExprKind::kOperator) return refuse();
  const detail::OperatorNode& n = f.operators.at(static_cast<std::size_t>(e.variable));
  const bool probability = n.kind == OperatorKind::kProbability &&
                           (n.path == PathKind::kEventually || n.path == PathKind::kUntil) &&
                           n.lower == detail::kNoOperand;
  const bool reward = n.kind == OperatorKind::kReward && n.path == PathKind::kReachReward;
  if ((!probability && !reward) || n.relation != detail::Relation::kQuery) return refuse();
  const auto values = detail::all_constants(f, built, constants);
  detail::Checker checker(f, built, values, nullptr, nullptr);
  auto operand = [&](detail::OperandSlot s) -> const detail::Expression& {
    return e.operands[static_cast<std::size_t>(s)];
  };
  auto state_formula = [&](const detail::Expression& x) {
    StateFormula formula;
    formula.kind = StateFormula::Kind::kStates;
    formula.states = std::make_shared<const BitSet>(checker.states(x));
    return formula;
  };
  auto integer = [&](const detail::Expression& x) {
    Value v;
    detail::EvaluationError error;
    if (!detail::evaluate(x, values, {}, v, error))
      throw LanguageError(f.name, error.position.line, error.position.column, error.problem);
    return v.integer;
  };
  Property out;
  out.kind = reward ? Property::Kind::kReward : Property::Kind::kProbability;
  out.objective = n.objective;
  out.reward_name = n.reward_name;
  out.text = p.text;
  if (n.reward_index != detail::kNoOperand) {
    const std::int64_t k = integer(operand(n.reward_index));
    if (k < 1)
      throw LanguageError(f.name, p.position.line, p.position.column,
                          "reward structure index " + std::to_string(k) + " (they count from 1)");
    out.reward_index = static_cast<std::size_t>(k - 1);
  }
  if (n.upper != detail::kNoOperand) {
    if (built.type == ModelType::kCtmc) return refuse();
    std::int64_t k = integer(operand(n.upper));
    if (n.upper_strict) --k;
    if (k < 0)
      throw LanguageError(f.name, operand(n.upper).position.line, operand(n.upper).position.column,
                          "the step bound is negative");
    out.step_bound = static_cast<std::uint64_t>(k);
  }
  out.target = state_formula(operand(n.right));
  if (n.left != detail::kNoOperand) out.left = state_formula(operand(n.left));
  return out;
}

namespace {

// Property i's checker: refused properties refused, constants without values refused where read.
std::pair<const detail::Expression*, detail::Checker> checker_for(const detail::PropertyFile& f, std::size_t i,
                                                                  const BuiltModel& built,
                                                                  const ConstantValues& constants,
                                                                  const SolverOptions& options, Solver& solver,
                                                                  ModelAnalysis* analysis = nullptr) {
  const detail::ParsedProperty& p = f.properties.at(i);
  if (!p.refused.empty()) throw Unsupported(f.name, p.refused_at.line, p.refused_at.column, p.refused);
  std::vector<bool> missing;
  auto values = detail::all_constants(f, built, constants, &missing);
  detail::require_constants(f, p.expression, missing);
  if (analysis != nullptr && &analysis->model() != &built.model)
    throw std::invalid_argument("PropertySource::check: the analysis is of another model");
  return {&p.expression, detail::Checker(f, built, std::move(values), &options, &solver, analysis)};
}

}  // namespace

PropertyResult PropertySource::check(std::size_t i, const BuiltModel& built, const ConstantValues& constants,
                                     const SolverOptions& options, Solver& solver, ModelAnalysis* analysis) const {
  auto [expression, checker] = checker_for(*file_, i, built, constants, options, solver, analysis);
  return checker.check_property(*expression);
}

PropertyResult PropertySource::check_exact(std::size_t i, const BuiltModel& built, const ConstantValues& constants,
                                           const SolverOptions& options, Solver& solver) const {
  auto [expression, checker] = checker_for(*file_, i, built, constants, options, solver);
  return checker.check_property_exact(*expression);
}

std::pair<std::uint32_t, std::uint32_t> PropertySource::lines(std::size_t i) const {
  const detail::ParsedProperty& p = file_->properties.at(i);
  return {p.position.line, p.after_line};
}

std::string PropertySource::comment(std::size_t i) const {
  return file_->properties.at(i).comment;
}

const std::string& PropertySource::refusal(std::size_t i) const {
  return file_->properties.at(i).refused;
}

ConstantValues PropertySource::constant_values(const BuiltModel& built, const ConstantValues& given) const {
  const detail::PropertyFile& f = *file_;
  std::vector<bool> missing;
  const auto values = detail::all_constants(f, built, given, &missing);
  ConstantValues out;
  const std::size_t base = f.model->constants.size();
  for (std::size_t i = 0; i < f.constant_types.size(); ++i) {
    if (!missing[base + i]) out.emplace(f.constant_types[i].name, values[base + i]);
  }
  return out;
}

ModelType PropertySource::model_type() const noexcept {
  return file_->model->type;
}

}  // namespace carepath::mdp::prism
