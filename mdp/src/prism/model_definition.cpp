// PRISM's static checks on a model file, in PRISM's order (ModulesFile.tidyUp): formulas expanded before
// module renaming, names checked, constants ordered by their dependencies, identifiers resolved, types
// checked, actions numbered by first use, and ModulesFileSemanticCheck's rules on updates and init.
#include "model_definition.hpp"

#include "expression.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace carepath::mdp::prism::detail {
namespace {

[[noreturn]] void fail(const std::string& file, Position at, const std::string& problem) {
  throw LanguageError(file, at.line, at.column, problem);
}

[[noreturn]] void refuse(const std::string& file, Position at, const std::string& problem) {
  throw Unsupported(file, at.line, at.column, problem);
}

// ---- Formulas ------------------------------------------------------------------------------------------

struct FormulaTable {
  std::map<std::string, std::size_t, std::less<>> index;
  std::vector<NamedExpression>* formulas = nullptr;
};

// Replaces formula names by (copies of) their expanded definitions.
void expand_formulas(Expression& e, const FormulaTable& table) {
  if (e.kind == ExprKind::kIdentifier) {
    const auto it = table.index.find(e.name);
    if (it != table.index.end()) {
      e = (*table.formulas)[it->second].expression;
      return;
    }
  }
  for (auto& o : e.operands) expand_formulas(o, table);
}

void collect_identifiers(const Expression& e, std::vector<std::pair<std::string, Position>>& out) {
  if (e.kind == ExprKind::kIdentifier) out.emplace_back(e.name, e.position);
  for (const auto& o : e.operands) collect_identifiers(o, out);
}

void expand_all_formulas(ModelFile& f) {
  FormulaTable table;
  table.formulas = &f.formulas;
  for (std::size_t i = 0; i < f.formulas.size(); ++i) {
    if (!table.index.emplace(f.formulas[i].name, i).second) {
      fail(f.name, f.formulas[i].position, "formula " + f.formulas[i].name + " is defined twice");
    }
  }
  // Expand the formulas in each other, in dependency order, refusing cycles.
  std::vector<int> state(f.formulas.size(), 0);  // 0 new, 1 in progress, 2 done
  std::function<void(std::size_t)> expand_one = [&](std::size_t i) {
    if (state[i] == 2) return;
    if (state[i] == 1)
      fail(f.name, f.formulas[i].position,
           "formula " + f.formulas[i].name + " refers to itself (through other formulas)");
    state[i] = 1;
    std::vector<std::pair<std::string, Position>> used;
    collect_identifiers(f.formulas[i].expression, used);
    for (const auto& [name, at] : used) {
      const auto it = table.index.find(name);
      if (it != table.index.end()) expand_one(it->second);
    }
    expand_formulas(f.formulas[i].expression, table);
    state[i] = 2;
  };
  for (std::size_t i = 0; i < f.formulas.size(); ++i) expand_one(i);
  if (f.formulas.empty()) return;
  auto in = [&](Expression& e) { expand_formulas(e, table); };
  auto in_opt = [&](std::optional<Expression>& e) {
    if (e) in(*e);
  };
  for (auto& c : f.constants) in_opt(c.value);
  auto in_decl = [&](VariableDecl& d) {
    in_opt(d.low);
    in_opt(d.high);
    in_opt(d.init);
  };
  for (auto& g : f.globals) in_decl(g);
  for (auto& m : f.modules) {
    for (auto& d : m.variables) in_decl(d);
    for (auto& c : m.commands) {
      in(c.guard);
      for (auto& u : c.updates) {
        in_opt(u.probability);
        for (auto& a : u.assignments) in(a.value);
      }
    }
  }
  for (auto& l : f.labels) in(l.expression);
  for (auto& r : f.rewards) {
    for (auto& item : r.items) {
      in(item.guard);
      in(item.value);
    }
  }
  in_opt(f.init);
}

// ---- Renamed modules -----------------------------------------------------------------------------------

void rename_identifiers(Expression& e, const std::map<std::string, std::string, std::less<>>& map) {
  if (e.kind == ExprKind::kIdentifier) {
    const auto it = map.find(e.name);
    if (it != map.end()) e.name = it->second;
  }
  for (auto& o : e.operands) rename_identifiers(o, map);
}

using RenameMap = std::map<std::string, std::string, std::less<>>;

// The module `renamed` renames: defined, and not itself renamed.
const Module& rename_base(const ModelFile& f, std::size_t i) {
  const Module& renamed = f.modules[i];
  const Module* base = nullptr;
  for (std::size_t j = 0; j < f.modules.size(); ++j) {
    if (f.modules[j].name == renamed.base && j != i) base = &f.modules[j];
  }
  if (base == nullptr)
    fail(f.name, renamed.base_position, "no module " + renamed.base + " to rename (in module " + renamed.name + ")");
  if (base->is_renamed())
    fail(f.name, renamed.base_position,
         "module " + renamed.base + " is itself a renamed module defined later; rename the original module");
  return *base;
}

// The renaming of `renamed` as a map: no formula renamed, no name twice, every local variable of base.
RenameMap rename_map(const ModelFile& f, const Module& renamed, const Module& base,
                     const std::set<std::string, std::less<>>& formula_names) {
  RenameMap map;
  for (std::size_t k = 0; k < renamed.renames.size(); ++k) {
    const auto& [from, to] = renamed.renames[k];
    if (formula_names.count(from) != 0) {
      fail(f.name, renamed.rename_positions[k],
           "formula " + from + " cannot be renamed: formulas are expanded before module renaming");
    }
    if (!map.emplace(from, to).second)
      fail(f.name, renamed.rename_positions[k], "'" + from + "' is renamed twice in module " + renamed.name);
  }
  for (const auto& d : base.variables) {
    if (map.count(d.name) == 0) {
      fail(f.name, renamed.position,
           "module " + renamed.name + " must rename variable " + d.name + " of module " + base.name +
               " (every local variable needs a new name)");
    }
  }
  return map;
}

// A copy of base with the map applied to its variables, actions and expressions.
Module renamed_copy(const Module& base, const Module& renamed, const RenameMap& map) {
  Module copy = base;
  copy.name = renamed.name;
  copy.position = renamed.position;
  auto rn = [&](std::optional<Expression>& e) {
    if (e) rename_identifiers(*e, map);
  };
  for (auto& d : copy.variables) {
    d.name = map.at(d.name);
    rn(d.low);
    rn(d.high);
    rn(d.init);
  }
  for (auto& c : copy.commands) {
    if (!c.action.empty()) {
      const auto it = map.find(c.action);
      if (it != map.end()) c.action = it->second;
    }
    rename_identifiers(c.guard, map);
    for (auto& u : c.updates) {
      rn(u.probability);
      for (auto& a : u.assignments) {
        const auto it = map.find(a.variable);
        if (it != map.end()) a.variable = it->second;
        rename_identifiers(a.value, map);
      }
    }
  }
  return copy;
}

void expand_renamed_modules(ModelFile& f) {
  std::set<std::string, std::less<>> formula_names;
  for (const auto& fm : f.formulas) formula_names.insert(fm.name);
  for (std::size_t i = 0; i < f.modules.size(); ++i) {
    if (!f.modules[i].is_renamed()) continue;
    const Module& base = rename_base(f, i);
    const RenameMap map = rename_map(f, f.modules[i], base, formula_names);
    f.modules[i] = renamed_copy(base, f.modules[i], map);
  }
}

// ---- Resolution ----------------------------------------------------------------------------------------

struct Names {
  const ModelDefinition* model = nullptr;
  const std::vector<ExtraConstant>* extra = nullptr;
  bool variables_allowed = true;
  std::string what;  // "the definition of constant N", for messages
};

void resolve_names(Expression& e, const Names& names, const std::string& file) {
  if (e.kind == ExprKind::kIdentifier) {
    const std::int32_t c = names.model->find_constant(e.name);
    if (c >= 0) {
      e.kind = ExprKind::kConstant;
      e.variable = c;
    } else if (const std::int32_t v = names.model->find_variable(e.name); v >= 0) {
      if (!names.variables_allowed)
        fail(file, e.position, names.what + " reads variable " + e.name + "; it must be constant");
      e.kind = ExprKind::kVariable;
      e.variable = v;
    } else {
      std::int32_t x = -1;
      if (names.extra != nullptr) {
        for (std::size_t i = 0; i < names.extra->size(); ++i) {
          if ((*names.extra)[i].name == e.name) x = static_cast<std::int32_t>(names.model->constants.size() + i);
        }
      }
      if (x < 0) fail(file, e.position, "unknown name '" + e.name + "' (not a constant, variable or formula)");
      e.kind = ExprKind::kConstant;
      e.variable = x;
    }
    return;
  }
  for (auto& o : e.operands) resolve_names(o, names, file);
}

TypeContext types_of(const ModelDefinition& d, const std::vector<ExtraConstant>* extra) {
  TypeContext t;
  t.variable_type = [&d](std::int32_t v) {
    return d.variables[static_cast<std::size_t>(v)].kind == VariableDecl::Kind::kBool ? ValueType::kBool
                                                                                      : ValueType::kInt;
  };
  t.constant_type = [&d, extra](std::int32_t c) {
    const auto i = static_cast<std::size_t>(c);
    if (i < d.constants.size()) return d.constants[i].type;
    return (*extra)[i - d.constants.size()].type;
  };
  return t;
}

// `what` names the expression in the message; it is only built when the type is wrong.
template <typename What>
void expect_type(const std::string& file, const Expression& e, ValueType wanted, const What& what) {
  const bool ok =
      wanted == ValueType::kDouble ? (e.type == ValueType::kDouble || e.type == ValueType::kInt) : e.type == wanted;
  if (!ok) {
    fail(file, e.position,
         std::string(what()) + " must be " +
             (wanted == ValueType::kBool  ? "a boolean"
              : wanted == ValueType::kInt ? "an integer"
                                          : "a number") +
             ", but \"" + to_string(e) + "\" is " +
             (e.type == ValueType::kBool  ? "a boolean"
              : e.type == ValueType::kInt ? "an integer"
                                          : "a double"));
  }
}

std::string kind_of_model_keyword(ModelKeyword k) {
  switch (k) {
    case ModelKeyword::kPta:
      return "pta";
    case ModelKeyword::kPomdp:
      return "pomdp";
    case ModelKeyword::kPopta:
      return "popta";
    default:
      return "";
  }
}

void check_system(const ModelFile& f, const SystemExpr& s, std::map<std::string, int, std::less<>>& seen,
                  const std::set<std::string, std::less<>>& actions) {
  switch (s.kind) {
    case SystemExpr::Kind::kModule: {
      const bool exists =
          std::any_of(f.modules.begin(), f.modules.end(), [&](const Module& m) { return m.name == s.name; });
      if (!exists) fail(f.name, s.position, "no module " + s.name + " (in the system construct)");
      if (++seen[s.name] > 1)
        fail(f.name, s.position, "module " + s.name + " appears more than once in the system construct");
      return;
    }
    case SystemExpr::Kind::kReference:
      refuse(f.name, s.position, "references to named systems (\"" + s.name + "\") are not supported");
    default:
      break;
  }
  std::set<std::string, std::less<>> listed;
  for (const auto& a : s.actions) {
    if (actions.count(a) == 0)
      fail(f.name, s.position, "action " + a + " in the system construct is not an action of the model");
    if (!listed.insert(a).second) fail(f.name, s.position, "action " + a + " is listed twice in the system construct");
  }
  for (const auto& [from, to] : s.renames) {
    if (actions.count(from) == 0)
      fail(f.name, s.position, "action " + from + " in the system construct is not an action of the model");
    (void)to;
  }
  for (const auto& o : s.operands) check_system(f, o, seen, actions);
}

void system_actions(const SystemExpr& s, std::vector<std::string>& actions) {
  for (const auto& [from, to] : s.renames) {
    (void)from;
    if (std::find(actions.begin(), actions.end(), to) == actions.end()) actions.push_back(to);
  }
  for (const auto& o : s.operands) system_actions(o, actions);
}

}  // namespace

void ModelDefinition::index_constants() {
  constant_index.clear();
  for (std::size_t i = 0; i < constants.size(); ++i)
    constant_index.emplace(constants[i].name, static_cast<std::int32_t>(i));
}

void ModelDefinition::index_variables() {
  variable_index.clear();
  for (std::size_t i = 0; i < variables.size(); ++i)
    variable_index.emplace(variables[i].name, static_cast<std::int32_t>(i));
}

void ModelDefinition::index_actions() {
  action_index.clear();
  for (std::size_t i = 0; i < actions.size(); ++i) action_index.emplace(actions[i], static_cast<std::uint32_t>(i + 1));
}

std::int32_t ModelDefinition::find_constant(std::string_view n) const noexcept {
  if (!constant_index.empty()) {
    const auto it = constant_index.find(n);
    return it == constant_index.end() ? -1 : it->second;
  }
  for (std::size_t i = 0; i < constants.size(); ++i) {
    if (constants[i].name == n) return static_cast<std::int32_t>(i);
  }
  return -1;
}

std::int32_t ModelDefinition::find_variable(std::string_view n) const noexcept {
  if (!variable_index.empty()) {
    const auto it = variable_index.find(n);
    return it == variable_index.end() ? -1 : it->second;
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i].name == n) return static_cast<std::int32_t>(i);
  }
  return -1;
}

const NamedExpression* ModelDefinition::find_formula(std::string_view n) const noexcept {
  for (const auto& f : formulas) {
    if (f.name == n) return &f;
  }
  return nullptr;
}

std::uint32_t ModelDefinition::find_action(std::string_view n) const noexcept {
  if (!action_index.empty()) {
    const auto it = action_index.find(n);
    return it == action_index.end() ? 0 : it->second;
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] == n) return static_cast<std::uint32_t>(i + 1);
  }
  return 0;
}

std::vector<std::string> ModelDefinition::variable_names() const {
  std::vector<std::string> out;
  out.reserve(variables.size());
  for (const auto& v : variables) out.push_back(v.name);
  return out;
}

void resolve(Expression& e, const ModelDefinition& model, const std::vector<ExtraConstant>& extra_constants,
             const std::string& file, const std::function<ValueType(Expression&)>& operator_type) {
  if (!model.formulas.empty()) {
    FormulaTable table;
    std::vector<NamedExpression> formulas = model.formulas;
    table.formulas = &formulas;
    for (std::size_t i = 0; i < formulas.size(); ++i) table.index.emplace(formulas[i].name, i);
    expand_formulas(e, table);
  }
  Names names{&model, &extra_constants, true, ""};
  resolve_names(e, names, file);
  TypeContext types = types_of(model, &extra_constants);
  types.operator_type = operator_type;
  type_check(e, types, file);
}

namespace {

// The model types and constructs carepath does not build.
void refuse_unsupported(const ModelFile& f, const std::string& file) {
  if (f.keyword && !kind_of_model_keyword(*f.keyword).empty()) {
    refuse(file, f.keyword_position,
           "model type '" + kind_of_model_keyword(*f.keyword) +
               "' is not supported (carepath builds dtmc, mdp and ctmc models; PRISM itself cannot build PTAs "
               "explicitly)");
  }
  if (f.has_observables)
    refuse(file, f.observables_position, "observables (partially observable models) are not supported");
  for (const auto& g : f.globals) {
    if (g.kind == VariableDecl::Kind::kClock) refuse(file, g.position, "clock variables (PTAs) are not supported");
  }
  for (const auto& m : f.modules) {
    for (const auto& v : m.variables) {
      if (v.kind == VariableDecl::Kind::kClock) refuse(file, v.position, "clock variables (PTAs) are not supported");
    }
    if (m.has_invariant) refuse(file, m.position, "module invariants (PTAs) are not supported");
  }
  if (f.modules.empty()) fail(file, Position{1, 1}, "the model has no module");
}

// Names: one meaning each.
void claim_names(const ModelFile& f, const std::string& file) {
  std::map<std::string, std::string, std::less<>> used;  // name -> what it is
  auto claim = [&](const std::string& name, const std::string& what, Position at) {
    const auto [it, inserted] = used.emplace(name, what);
    if (!inserted) fail(file, at, "'" + name + "' is declared twice (as " + it->second + " and as " + what + ")");
  };
  for (const auto& fm : f.formulas) claim(fm.name, "a formula", fm.position);
  for (const auto& c : f.constants) claim(c.name, "a constant", c.position);
  for (const auto& g : f.globals) claim(g.name, "a variable", g.position);
  {
    std::set<std::string, std::less<>> module_names;
    for (const auto& m : f.modules) {
      if (!module_names.insert(m.name).second) fail(file, m.position, "module " + m.name + " is defined twice");
      for (const auto& v : m.variables) claim(v.name, "a variable", v.position);
    }
  }
  {
    std::set<std::string, std::less<>> label_names;
    for (const auto& l : f.labels) {
      if (l.name == "init" || l.name == "deadlock")
        fail(file, l.position, "\"" + l.name + "\" is a built-in label and cannot be defined");
      if (!label_names.insert(l.name).second) fail(file, l.position, "label \"" + l.name + "\" is defined twice");
    }
    std::set<std::string, std::less<>> reward_names;
    for (const auto& r : f.rewards) {
      if (!r.name.empty() && !reward_names.insert(r.name).second)
        fail(file, r.position, "reward structure \"" + r.name + "\" is defined twice");
    }
  }
}

// Constants: declared in file order, resolved against each other only, evaluated in dependency order.
void define_constants(ModelFile& f, ModelDefinition& d, const std::string& file) {
  for (auto& c : f.constants) {
    d.constants.push_back(ModelDefinition::Constant{c.name, c.type, std::nullopt, c.position});
    if (!c.value) d.undefined.push_back(UndefinedConstant{c.name, c.type});
  }
  d.index_constants();
  {
    Names names{&d, nullptr, false, ""};
    for (std::size_t i = 0; i < f.constants.size(); ++i) {
      if (!f.constants[i].value) continue;
      names.what = "the definition of constant " + f.constants[i].name;
      resolve_names(*f.constants[i].value, names, file);
      d.constants[i].value = std::move(f.constants[i].value);
    }
    std::vector<int> state(d.constants.size(), 0);
    std::function<void(std::size_t)> order = [&](std::size_t i) {
      if (state[i] == 2) return;
      if (state[i] == 1)
        fail(file, d.constants[i].position, "the definition of constant " + d.constants[i].name + " depends on itself");
      state[i] = 1;
      if (d.constants[i].value) {
        visit(*d.constants[i].value, [&](const Expression& e) {
          if (e.kind == ExprKind::kConstant) order(static_cast<std::size_t>(e.variable));
        });
      }
      state[i] = 2;
      d.evaluation_order.push_back(static_cast<std::uint32_t>(i));
    };
    for (std::size_t i = 0; i < d.constants.size(); ++i) order(i);
  }
}

void check_constant_types(ModelDefinition& d, const TypeContext& types, const std::string& file) {
  for (auto& c : d.constants) {
    if (!c.value) continue;
    type_check(*c.value, types, file);
    expect_type(file, *c.value, c.type,
                [&] { return "constant " + c.name + " (declared " + std::string(type_name(c.type)) + ")"; });
  }
}

// Variables: globals, then each module's.
void define_variables(const ModelFile& f, ModelDefinition& d, const TypeContext& types, const std::string& file) {
  auto add_variable = [&](const VariableDecl& v, std::int32_t module) {
    d.variables.push_back(ModelDefinition::Variable{v.name, v.kind, v.low, v.high, v.init, module, v.position});
  };
  for (const auto& g : f.globals) add_variable(g, -1);
  for (std::size_t m = 0; m < f.modules.size(); ++m) {
    for (const auto& v : f.modules[m].variables) add_variable(v, static_cast<std::int32_t>(m));
  }
  d.index_variables();
  {
    Names names{&d, nullptr, false, ""};
    for (auto& v : d.variables) {
      const std::string what = "the declaration of variable " + v.name;
      names.what = what;
      if (v.low) {
        resolve_names(*v.low, names, file);
        type_check(*v.low, types, file);
        expect_type(file, *v.low, ValueType::kInt, [&] { return "the lower bound of " + v.name; });
      }
      if (v.high) {
        resolve_names(*v.high, names, file);
        type_check(*v.high, types, file);
        expect_type(file, *v.high, ValueType::kInt, [&] { return "the upper bound of " + v.name; });
      }
      if (v.init) {
        names.what = "the initial value of " + v.name;
        resolve_names(*v.init, names, file);
        type_check(*v.init, types, file);
        expect_type(file, *v.init, v.kind == VariableDecl::Kind::kBool ? ValueType::kBool : ValueType::kInt,
                    [&] { return "the initial value of " + v.name; });
        if (f.init)
          fail(file, v.init->position, "initial values of variables cannot be combined with an init ... endinit block");
      }
    }
  }
}

// Actions, in PRISM's order: first use, module by module, command by command; then those a system's
// renaming introduces.
void define_actions(ModelFile& f, ModelDefinition& d, const std::string& file) {
  for (const auto& m : f.modules) {
    for (const auto& c : m.commands) {
      if (!c.action.empty() && std::find(d.actions.begin(), d.actions.end(), c.action) == d.actions.end())
        d.actions.push_back(c.action);
    }
  }
  if (f.system) {
    std::set<std::string, std::less<>> action_set(d.actions.begin(), d.actions.end());
    std::map<std::string, int, std::less<>> seen;
    check_system(f, *f.system, seen, action_set);
    for (const auto& m : f.modules) {
      if (seen.count(m.name) == 0)
        fail(file, f.system_position, "module " + m.name + " does not appear in the system construct");
    }
    system_actions(*f.system, d.actions);
    d.system = std::move(f.system);
  }
  d.index_actions();
}

// Modules: commands resolved and checked. Returns whether some update has a probability (or rate).
// An update's assignments: each to a variable this module may update, once, with a value of its type.
void check_assignments(Update& u, std::size_t mi, const Command& c, const ModelFile& f, const ModelDefinition& d,
                       const Names& names, const TypeContext& types, const std::string& file) {
  const Module& m = f.modules[mi];
  std::vector<std::int32_t> assigned;  // an update assigns a few variables
  for (auto& a : u.assignments) {
    a.variable_index = d.find_variable(a.variable);
    if (a.variable_index < 0) fail(file, a.position, "update of " + a.variable + "', which is not a variable");
    const auto& var = d.variables[static_cast<std::size_t>(a.variable_index)];
    if (var.module >= 0 && static_cast<std::size_t>(var.module) != mi) {
      fail(file, a.position,
           "module " + m.name + " cannot update variable " + a.variable + " of module " +
               f.modules[static_cast<std::size_t>(var.module)].name);
    }
    if (var.module < 0 && !c.action.empty()) {
      fail(file, a.position,
           "a synchronising command ([" + c.action + "]) cannot update global variable " + a.variable);
    }
    if (std::find(assigned.begin(), assigned.end(), a.variable_index) != assigned.end()) {
      fail(file, a.position, "variable " + a.variable + " is updated twice in one update");
    }
    assigned.push_back(a.variable_index);
    resolve_names(a.value, names, file);
    type_check(a.value, types, file);
    expect_type(file, a.value, var.kind == VariableDecl::Kind::kBool ? ValueType::kBool : ValueType::kInt,
                [&] { return "the new value of " + a.variable; });
  }
}

bool define_modules(ModelFile& f, ModelDefinition& d, const Names& names, const TypeContext& types,
                    const std::string& file) {
  bool any_probability = false;
  for (std::size_t mi = 0; mi < f.modules.size(); ++mi) {
    Module& m = f.modules[mi];
    ModelDefinition::ModuleDef def;
    def.name = m.name;
    def.position = m.position;
    for (std::size_t ci = 0; ci < m.commands.size(); ++ci) {
      Command& c = m.commands[ci];
      ModelDefinition::CommandDef cd;
      cd.action = c.action.empty() ? 0 : d.find_action(c.action);
      cd.position = c.position;
      cd.text = c.text;
      resolve_names(c.guard, names, file);
      type_check(c.guard, types, file);
      expect_type(file, c.guard, ValueType::kBool, [&] { return "the guard of a command"; });
      cd.guard = std::move(c.guard);
      for (auto& u : c.updates) {
        if (u.probability) {
          any_probability = true;
          resolve_names(*u.probability, names, file);
          type_check(*u.probability, types, file);
          expect_type(file, *u.probability, ValueType::kDouble, [&] { return "a probability or rate"; });
        }
        check_assignments(u, mi, c, f, d, names, types, file);
      }
      cd.updates = std::move(c.updates);
      if (cd.action != 0 && std::find(def.alphabet.begin(), def.alphabet.end(), cd.action) == def.alphabet.end())
        def.alphabet.push_back(cd.action);
      def.commands.push_back(std::move(cd));
    }
    std::sort(def.alphabet.begin(), def.alphabet.end());
    d.modules.push_back(std::move(def));
  }

  return any_probability;
}

// Model type: as declared, or PRISM's guess (an LTS when no command has a probability, else an MDP).
ModelType model_type(const ModelFile& f, bool any_probability) {
  if (!f.keyword) return any_probability ? ModelType::kMdp : ModelType::kLts;
  switch (*f.keyword) {
    case ModelKeyword::kDtmc:
      return ModelType::kDtmc;
    case ModelKeyword::kCtmc:
      return ModelType::kCtmc;
    default:
      return ModelType::kMdp;
  }
}

// Labels, reward structures, init ... endinit and the formulas kept for properties.
void define_labels_and_rewards(ModelFile& f, ModelDefinition& d, const Names& names, const TypeContext& types,
                               const std::string& file) {
  for (auto& l : f.labels) {
    resolve_names(l.expression, names, file);
    type_check(l.expression, types, file);
    expect_type(file, l.expression, ValueType::kBool, [&] { return "label \"" + l.name + "\""; });
    d.labels.push_back(std::move(l));
  }
  for (auto& r : f.rewards) {
    ModelDefinition::RewardDef rd;
    rd.name = r.name;
    rd.position = r.position;
    for (auto& item : r.items) {
      ModelDefinition::RewardItemDef id;
      id.transition = item.transition;
      id.position = item.position;
      if (item.transition && !item.action.empty()) {
        id.action = d.find_action(item.action);
        if (id.action == 0) {
          id.action = ModelDefinition::kNoAction;
          d.warnings.push_back(file + ":" + std::to_string(item.position.line) + ":" +
                               std::to_string(item.position.column) + ": reward structure" +
                               (r.name.empty() ? std::string() : " \"" + r.name + "\"") + " names action " +
                               item.action + ", which no command has");
        }
      }
      resolve_names(item.guard, names, file);
      type_check(item.guard, types, file);
      expect_type(file, item.guard, ValueType::kBool, [&] { return "the guard of a reward item"; });
      resolve_names(item.value, names, file);
      type_check(item.value, types, file);
      expect_type(file, item.value, ValueType::kDouble, [&] { return "a reward"; });
      id.guard = std::move(item.guard);
      id.value = std::move(item.value);
      rd.items.push_back(std::move(id));
    }
    d.rewards.push_back(std::move(rd));
  }
  if (f.init) {
    resolve_names(*f.init, names, file);
    type_check(*f.init, types, file);
    expect_type(file, *f.init, ValueType::kBool, [&] { return "the init ... endinit expression"; });
    d.init = std::move(f.init);
  }
  // Formulas kept for properties, resolved and type-checked like the rest (as PRISM checks every formula).
  for (auto& fm : d.formulas) {
    resolve_names(fm.expression, names, file);
    type_check(fm.expression, types, file);
  }
}

}  // namespace

ModelDefinition check_model(ModelFile f) {
  const std::string file = f.name;
  ModelDefinition d;
  d.name = file;
  d.source = f.source;
  refuse_unsupported(f, file);
  // Formulas, then renamed modules (PRISM expands formulas before renaming).
  expand_all_formulas(f);
  d.formulas = f.formulas;
  expand_renamed_modules(f);
  claim_names(f, file);
  define_constants(f, d, file);
  const TypeContext types = types_of(d, nullptr);
  check_constant_types(d, types, file);
  define_variables(f, d, types, file);
  define_actions(f, d, file);
  const Names names{&d, nullptr, true, ""};
  const bool any_probability = define_modules(f, d, names, types, file);
  d.type = model_type(f, any_probability);
  define_labels_and_rewards(f, d, names, types, file);
  return d;
}

}  // namespace carepath::mdp::prism::detail
