// Compiling a checked model for one setting of its constants: variable ranges and the packed layout, each
// command's guard, probabilities and assignments (constant assignments merged into word patches, constant
// outcomes computed once), and each module's guard index (CompiledModule).
#include "compiled_model.hpp"

#include "expression.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace carepath::mdp::prism::detail {
namespace {

// Guard index limits: keys (value pairs of the index variables) and entries (key, command) per module.
constexpr std::uint64_t kMaxKeys = 8192;
constexpr std::uint64_t kMaxEntries = std::uint64_t{1} << 21;

std::vector<const Expression*> conjuncts_of(const Expression& guard) {
  std::vector<const Expression*> out;
  if (guard.kind == ExprKind::kAnd) {
    for (const auto& o : guard.operands) out.push_back(&o);
  } else {
    out.push_back(&guard);
  }
  return out;
}

std::vector<Layout> layout_of(const ModelDefinition& d, const std::vector<Value>& constants) {
  std::vector<Layout> layout(d.variables.size());
  std::uint32_t word = 0, used = 0;
  for (std::size_t v = 0; v < d.variables.size(); ++v) {
    const auto& var = d.variables[v];
    Layout& l = layout[v];
    if (var.kind == VariableDecl::Kind::kBool) {
      l.boolean = true;
      l.low = 0;
      l.high = 1;
    } else if (var.kind == VariableDecl::Kind::kUnboundedInt) {
      l.low = std::numeric_limits<std::int32_t>::min();
      l.high = std::numeric_limits<std::int32_t>::max();
    } else {
      Value lo, hi;
      EvaluationError error;
      if (!evaluate(*var.low, constants, {}, lo, error) || !evaluate(*var.high, constants, {}, hi, error)) {
        throw LanguageError(d.name, error.position.line, error.position.column, error.problem);
      }
      l.low = lo.integer;
      l.high = hi.integer;
      if (l.low > l.high) {
        throw LanguageError(
            d.name, var.position.line, var.position.column,
            "the range of " + var.name + " is empty: [" + std::to_string(l.low) + ".." + std::to_string(l.high) + "]");
      }
    }
    const auto span = static_cast<std::uint64_t>(l.high - l.low);
    l.bits = span == 0 ? 1u : static_cast<std::uint32_t>(std::bit_width(span));
    if (used + l.bits > 64) {
      ++word;
      used = 0;
    }
    l.word = word;
    l.shift = 64 - used - l.bits;  // the first variable in the highest bits: word order is PRISM's state order
    l.mask = l.bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << l.bits) - 1;
    used += l.bits;
  }
  return layout;
}

// The outcomes of a command whose probabilities and assignments are all constant, with the checks
// evaluate_outcomes() would make in each state (the fault kept for the first state that enables it).
void make_static(CompiledCommand& c, ModelType type) {
  for (const CompiledUpdate& u : c.updates) {
    if ((u.has_probability && !u.probability.is_constant()) || !u.dynamic.empty() || u.out_of_range >= 0) return;
  }
  const bool rates = type == ModelType::kCtmc;
  double sum = 0.0;
  for (const CompiledUpdate& u : c.updates) {
    double p = 1.0;
    if (u.has_probability) u.probability.real(nullptr, p);
    if (!std::isfinite(p) || p < 0.0) {
      c.static_fault = std::string(rates ? "rate " : "probability ") + Value::of_double(p).to_string() +
                       (std::isfinite(p) ? " is negative" : " is not finite");
      break;
    }
    if (p == 0.0) continue;
    sum += p;
    c.static_outcomes.push_back(Outcome{p, &u, 0, 0});
  }
  if (c.static_fault.empty() && c.static_outcomes.empty()) {
    c.static_fault =
        std::string(rates ? "the rates" : "the probabilities") + (c.updates.size() > 1 ? " sum to zero" : " is zero");
  }
  if (c.static_fault.empty() && (type == ModelType::kDtmc || type == ModelType::kMdp) &&
      !(std::abs((sum - 1.0) / sum) < 1e-12)) {
    c.static_fault = "the probabilities sum to " + Value::of_double(sum).to_string() + ", not 1";
  }
  c.is_static = true;
}

// The guard index of a module: the variable whose single-variable conjuncts decide most guards, and a second
// variable deciding most of the rest, within kMaxKeys value pairs.
void build_dispatch(CompiledModel& model, CompiledModule& m) {
  const StateCodec& codec = model.codec;
  if (m.commands.size() < 2) return;
  struct Guard {
    std::vector<const Expression*> conjuncts;
    std::vector<std::vector<std::int32_t>> reads;
  };
  std::vector<Guard> guards;
  for (const std::uint32_t c : m.commands) {
    Guard g;
    g.conjuncts = conjuncts_of(model.commands[c].guard.expression());
    for (const Expression* e : g.conjuncts) g.reads.push_back(variables_read(*e));
    guards.push_back(std::move(g));
  }
  auto size_of = [&](std::int32_t v) {
    const Layout& l = codec.layout(static_cast<std::size_t>(v));
    return static_cast<std::uint64_t>(l.high - l.low) + 1;
  };
  auto within = [](const std::vector<std::int32_t>& reads, std::int32_t a, std::int32_t b) {
    return !reads.empty() && std::all_of(reads.begin(), reads.end(), [&](std::int32_t v) { return v == a || v == b; });
  };
  std::int32_t v1 = -1;
  std::size_t best = 0;
  for (std::size_t v = 0; v < codec.variables(); ++v) {
    const auto i = static_cast<std::int32_t>(v);
    if (size_of(i) > kMaxKeys) continue;
    std::size_t score = 0;
    for (const Guard& g : guards) {
      if (std::any_of(g.reads.begin(), g.reads.end(), [&](const auto& r) { return within(r, i, i); })) ++score;
    }
    if (score > best) {
      best = score;
      v1 = i;
    }
  }
  if (v1 < 0) return;
  std::int32_t v2 = -1;
  std::size_t best2 = 0;
  for (std::size_t v = 0; v < codec.variables(); ++v) {
    const auto i = static_cast<std::int32_t>(v);
    if (i == v1 || size_of(v1) * size_of(i) > kMaxKeys) continue;
    std::size_t score = 0;  // conjuncts the pair decides and v1 alone does not
    for (const Guard& g : guards) {
      if (std::any_of(g.reads.begin(), g.reads.end(),
                      [&](const auto& r) { return within(r, v1, i) && !within(r, v1, v1); }))
        ++score;
    }
    if (score > best2) {
      best2 = score;
      v2 = i;
    }
  }
  const std::uint64_t size1 = size_of(v1), size2 = v2 >= 0 ? size_of(v2) : 1;
  const std::int64_t low1 = codec.layout(static_cast<std::size_t>(v1)).low;
  const std::int64_t low2 = v2 >= 0 ? codec.layout(static_cast<std::size_t>(v2)).low : 0;
  // Residual guards are shared between keys: one per (command, set of undecided conjuncts).
  std::vector<std::pair<std::pair<std::uint32_t, std::vector<bool>>, std::int32_t>> residual_index;
  auto residual_for = [&](std::size_t k, const std::vector<bool>& left) -> std::int32_t {
    const std::uint32_t c = m.commands[k];
    for (const auto& [key, index] : residual_index) {
      if (key.first == c && key.second == left) return index;
    }
    std::vector<Expression> operands;
    for (std::size_t i = 0; i < left.size(); ++i) {
      if (left[i]) operands.push_back(*guards[k].conjuncts[i]);
    }
    Expression e;
    if (operands.size() == 1) {
      e = std::move(operands.front());
    } else {
      e.kind = ExprKind::kAnd;
      e.type = ValueType::kBool;
      e.position = model.commands[c].guard.expression().position;
      e.operands = std::move(operands);
    }
    model.residuals.push_back(model.compile(e, "a guard"));
    const auto index = static_cast<std::int32_t>(model.residuals.size() - 1);
    residual_index.push_back({{c, left}, index});
    return index;
  };
  std::vector<std::int32_t> state(codec.variables(), 0);
  m.entry_start.assign(size1 * size2 + 1, 0);
  for (std::uint64_t key = 0; key < size1 * size2; ++key) {
    state[static_cast<std::size_t>(v1)] = static_cast<std::int32_t>(low1 + static_cast<std::int64_t>(key / size2));
    if (v2 >= 0)
      state[static_cast<std::size_t>(v2)] = static_cast<std::int32_t>(low2 + static_cast<std::int64_t>(key % size2));
    for (std::size_t k = 0; k < guards.size(); ++k) {
      const Guard& g = guards[k];
      std::vector<bool> left(g.conjuncts.size(), false);
      bool possible = true, any_left = false;
      for (std::size_t i = 0; i < g.conjuncts.size() && possible; ++i) {
        if (!within(g.reads[i], v1, v2 >= 0 ? v2 : v1)) {
          left[i] = any_left = true;
          continue;
        }
        Value v;
        EvaluationError error;
        if (!evaluate(*g.conjuncts[i], {}, state, v, error)) {
          left[i] = any_left = true;  // a fault: left for the state where it happens
          continue;
        }
        possible = v.integer != 0;
      }
      if (!possible) continue;
      m.entries.push_back(DispatchEntry{m.commands[k], any_left ? residual_for(k, left) : -1});
      if (m.entries.size() > kMaxEntries) {  // too big to be worth it: test every guard
        m.entries.clear();
        m.entry_start.clear();
        return;
      }
    }
    m.entry_start[key + 1] = static_cast<std::uint32_t>(m.entries.size());
  }
  m.v1 = v1;
  m.v2 = v2;
  m.low1 = low1;
  m.low2 = low2;
  m.size2 = size2;
}

}  // namespace

StateCodec::StateCodec(std::vector<Layout> layout) : layout_(std::move(layout)) {
  std::uint32_t words = 1;
  for (const Layout& l : layout_) {
    words = std::max(words, l.word + 1);
    fields_.push_back(Field{static_cast<std::uint32_t>(l.mask), static_cast<std::int32_t>(l.low),
                            static_cast<std::uint16_t>(l.word), static_cast<std::uint8_t>(l.shift)});
  }
  words_ = words;
  used_bits_.assign(words_, 0);
  for (const Layout& l : layout_) used_bits_[l.word] += l.bits;
}

void StateCodec::encode(const std::int32_t* values, std::uint64_t* words) const noexcept {
  for (std::uint32_t w = 0; w < words_; ++w) words[w] = 0;
  for (std::size_t v = 0; v < layout_.size(); ++v) {
    const Layout& l = layout_[v];
    words[l.word] |= (static_cast<std::uint64_t>(values[v] - l.low) & l.mask) << l.shift;
  }
}

StateFunction CompiledModel::compile(const Expression& e, std::string_view what, std::string_view owner) const {
  if (e.is_literal()) return StateFunction(e, ranges);  // nothing to fold (reward values, `true` guards)
  Expression folded;
  EvaluationError error;
  if (!folded_copy(e, constants, folded, error)) {
    fail(error.position,
         error.problem + " (in " + std::string(what) + (owner.empty() ? "" : " " + std::string(owner)) + ")");
  }
  return StateFunction(std::move(folded), ranges);
}

void CompiledModel::fail(Position at, const std::string& problem) const {
  throw LanguageError(definition->name, at.line, at.column, problem);
}

std::string CompiledModel::describe_state(const std::int32_t* values) const {
  std::string s = "(";
  for (std::size_t v = 0; v < codec.variables(); ++v) {
    if (v > 0) s += ",";
    s += definition->variables[v].name + "=" +
         (codec.layout(v).boolean ? (values[v] != 0 ? "true" : "false") : std::to_string(values[v]));
  }
  return s + ")";
}

// A command's text on one line: each run of blanks and line breaks (and any comment) as one space.
static std::string one_line(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    }
    const bool blank = i >= text.size() || text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r';
    if (blank) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += text[i];
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

void CompiledModel::fail_in_state(const CompiledCommand& c, const std::int32_t* values,
                                  const std::string& problem) const {
  const auto& cd = *c.source;
  fail(cd.position, problem + ", in state " + describe_state(values) + ", command " + std::to_string(c.number) +
                        " of module " + definition->modules[c.module].name + ": " + one_line(cd.text));
}

void CompiledModel::function_fault(const StateFunction& f, const std::string& context, const CompiledCommand* command,
                                   const std::int32_t* values) const {
  Value ignored;
  EvaluationError error;
  evaluate(f.expression(), constants, std::span<const std::int32_t>(values, codec.variables()), ignored, error);
  if (error.problem.empty()) error.problem = "evaluation failed";
  if (command != nullptr) fail_in_state(*command, values, context + ": " + error.problem);
  fail(error.position, context + ": " + error.problem + ", in state " + describe_state(values));
}

void index_guards(CompiledModel& model) {
  for (auto& m : model.modules) build_dispatch(model, m);
  model.guards_indexed = true;
}

CompiledModel compile_model(const ModelDefinition& d, std::vector<Value> constants) {
  CompiledModel model;
  model.definition = &d;
  model.type = d.type;
  model.codec = StateCodec(layout_of(d, constants));
  for (std::size_t v = 0; v < model.codec.variables(); ++v)
    model.ranges.push_back(VariableRange{model.codec.layout(v).low, model.codec.layout(v).high});
  model.constants = std::move(constants);
  const StateCodec& codec = model.codec;
  model.modules.resize(d.modules.size());
  for (std::size_t m = 0; m < d.modules.size(); ++m) {
    const auto& module = d.modules[m];
    for (std::size_t ci = 0; ci < module.commands.size(); ++ci) {
      const auto& cd = module.commands[ci];
      const std::string_view what = module.name;  // "... of module M" (the message names the command by its position)
      CompiledCommand c;
      c.module = static_cast<std::uint32_t>(m);
      c.action = cd.action;
      c.source = &cd;
      c.number = static_cast<std::uint32_t>(ci + 1);
      c.guard = model.compile(cd.guard, "a guard of module", what);
      if (c.guard.is_false()) continue;  // never enabled (PRISM warns likewise); it still counts for the alphabet
      for (const auto& u : cd.updates) {
        CompiledUpdate cu;
        cu.source = &u;
        if (u.probability) {
          cu.has_probability = true;
          cu.probability = model.compile(*u.probability, "a probability of module", what);
        }
        for (std::size_t k = 0; k < u.assignments.size(); ++k) {
          const auto& a = u.assignments[k];
          const auto variable = static_cast<std::uint32_t>(a.variable_index);
          StateFunction value = model.compile(a.value, "an update of module", what);
          if (!value.is_constant()) {
            cu.dynamic.push_back(CompiledAssignment{variable, std::move(value)});
            continue;
          }
          std::int64_t v = 0;
          value.integer(nullptr, v);
          const Layout& l = codec.layout(variable);
          if (v < l.low || v > l.high) {
            if (cu.out_of_range < 0) cu.out_of_range = static_cast<std::int32_t>(k);
            continue;
          }
          const std::uint64_t clear = l.mask << l.shift;
          const std::uint64_t set = (static_cast<std::uint64_t>(v - l.low) & l.mask) << l.shift;
          auto patch =
              std::find_if(cu.patches.begin(), cu.patches.end(), [&](const WordPatch& p) { return p.word == l.word; });
          if (patch == cu.patches.end()) {
            cu.patches.push_back(WordPatch{l.word, clear, set});
          } else {
            patch->clear |= clear;
            patch->set |= set;
          }
        }
        c.updates.push_back(std::move(cu));
      }
      make_static(c, model.type);
      model.modules[m].commands.push_back(static_cast<std::uint32_t>(model.commands.size()));
      model.commands.push_back(std::move(c));
    }
  }
  // (Static outcomes point into their command's `updates`: moving a command moves that vector's buffer,
  // not its elements, so the pointers stay valid.)
  model.summary.reserve(model.commands.size());
  for (const CompiledCommand& c : model.commands) {
    model.summary.push_back(CompiledModel::CommandSummary{
        c.action, c.module, c.is_static ? c.static_outcomes.data() : nullptr,
        static_cast<std::uint32_t>(c.static_outcomes.size()), c.is_static, !c.static_fault.empty()});
  }
  model.modules_with_action.assign(d.actions.size() + 1, {});
  for (std::size_t m = 0; m < d.modules.size(); ++m) {
    for (const std::uint32_t a : d.modules[m].alphabet)
      model.modules_with_action[a].push_back(static_cast<std::uint32_t>(m));
  }
  return model;
}

}  // namespace carepath::mdp::prism::detail
