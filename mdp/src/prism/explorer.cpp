// State-space construction with PRISM's explicit-engine semantics. Per state: the enabled commands of each
// module (guards indexed by a variable where many commands test it for equality), then the choices in
// PRISM's order (Updater.calculateTransitions: unlabelled commands module by module, then each action in
// order of first use, a product of one command per module that has it, the first module varying fastest),
// each outcome's probability the product of its commands' (left to right), targets interned in a hash table
// of bit-packed states. Afterwards states are sorted by their variables' values (ConstructModel's
// sortStates) and the model's arrays are written in that order.
#include "explorer.hpp"

#include "expression.hpp"
#include "state_function.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace carepath::mdp::prism::detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// The most states an init ... endinit block is tested on (PRISM enumerates every valuation, as here).
constexpr std::uint64_t kMaxInitCandidates = std::uint64_t{1} << 26;
// Products of synchronising commands: PRISM checks each command's sum to 1e-12 relative; the product of k
// of them can drift by about k times that.
constexpr double kBuilderSumTolerance = 1e-9;

struct Layout {
  std::int64_t low = 0, high = 0;
  std::uint32_t word = 0, shift = 0, bits = 0;
  std::uint64_t mask = 0;
  bool boolean = false;
};

// A folded expression ready for states; its expression() is re-evaluated by the tree evaluator for the
// message when it faults.
using Compiled = StateFunction;

struct CompiledAssignment {
  std::uint32_t variable = 0;
  Compiled value;
};

struct CompiledUpdate {
  bool has_probability = false;
  Compiled probability;
  std::vector<CompiledAssignment> assignments;
};

struct CompiledCommand {
  std::uint32_t module = 0;
  std::uint32_t action = 0;
  Compiled guard;
  std::vector<CompiledUpdate> updates;
  const ModelDefinition::CommandDef* source = nullptr;
  std::uint32_t number = 0;  // 1-based within its module, as PRISM numbers commands in messages
};

struct CompiledModule {
  std::vector<std::uint32_t> commands;  // global command ids, in order
  // Guard index: commands a state of dispatch value v can enable are dispatch_list[dispatch_start[v - low] ..
  // dispatch_start[v - low + 1]) (in command order); -1: no index, every command is a candidate.
  std::int32_t dispatch_variable = -1;
  std::int64_t dispatch_low = 0;
  std::vector<std::uint32_t> dispatch_start;
  std::vector<std::uint32_t> dispatch_list;
};

struct Outcome {
  double probability = 0.0;
  std::uint32_t delta_start = 0, delta_count = 0;
};

struct Delta {
  std::uint32_t variable = 0;
  std::int32_t value = 0;
};

// One choice before its probabilities are combined: an action (0 unlabelled) and one command per
// participating module, in module order, at parts[first .. first + count).
struct Combination {
  std::uint32_t action = 0;
  std::uint32_t first = 0, count = 0;
};

struct RawTransition {
  std::uint32_t target = 0;
  double value = 0.0;
  std::uint32_t action = 0;
};

std::uint64_t mix(std::uint64_t x) noexcept {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

bool doubles_close_relative(double a, double b) {
  // PRISM's PrismUtils.doublesAreCloseRel(a, b, 1e-12), used for distribution equality.
  if (std::isinf(a)) return std::isinf(b) && (a > 0) == (b > 0);
  if (std::isinf(b)) return false;
  if (b == 0.0) return a == 0.0;
  return std::abs((a - b) / a) < 1e-12;
}

class Explorer {
 public:
  Explorer(const ModelDefinition& d, std::vector<Value> constants, const BuildOptions& options)
      : d_(d), constants_(std::move(constants)), options_(options) {}

  BuiltModel run();

 private:
  [[noreturn]] void fail(Position at, const std::string& problem) const {
    throw LanguageError(d_.name, at.line, at.column, problem);
  }
  Compiled compile(const Expression& e, const std::string& what) const;
  void layout_variables();
  void compile_model();
  void build_dispatch(CompiledModule& m);
  std::vector<std::vector<std::int32_t>> initial_valuations();

  void encode(const std::int32_t* values, std::uint64_t* words) const noexcept;
  void decode(const std::uint64_t* words, std::int32_t* values) const noexcept;
  std::uint32_t intern(const std::uint64_t* words);
  [[nodiscard]] std::uint64_t key_of(const std::uint64_t* words) const noexcept;
  void grow_table();
  std::string describe_state(const std::int32_t* values) const;
  [[noreturn]] void fail_in_state(const CompiledCommand& c, const std::string& problem) const;
  [[noreturn]] void program_fault(const Compiled& c, const std::string& context, const CompiledCommand* command) const;

  void explore_state(std::uint32_t s);
  void collect_enabled();
  void default_combinations();
  void system_combinations();
  void evaluate_outcomes(std::uint32_t command);
  void expand(const Combination& combination);
  void finish_choice_mdp(std::uint32_t action, std::size_t first_transition);

  void number_states();
  void write_model(BuiltModel& out);
  void write_labels_rewards_valuations(BuiltModel& out);

  const ModelDefinition& d_;
  std::vector<Value> constants_;
  BuildOptions options_;
  ModelType type_ = ModelType::kMdp;

  std::vector<Layout> layout_;
  std::uint32_t words_ = 1;
  std::uint32_t total_bits_ = 0;
  std::vector<CompiledCommand> commands_;
  std::vector<CompiledModule> modules_;
  std::vector<std::vector<std::uint32_t>> modules_with_action_;  // per action id: modules whose alphabet has it

  // States, in discovery order.
  std::vector<std::uint64_t> packed_;
  struct TableEntry {
    std::uint64_t key = 0;
    std::uint32_t index = 0;  // state + 1; 0: empty
  };
  std::vector<TableEntry> table_;
  std::uint64_t table_mask_ = 0;
  std::uint32_t state_count_ = 0;
  std::vector<std::uint32_t> initial_;

  // Transitions, in discovery order: state -> choices -> transitions.
  std::vector<std::uint32_t> state_first_choice_;
  std::vector<std::uint32_t> choice_first_transition_;
  std::vector<std::uint32_t> choice_action_;
  std::vector<std::uint32_t> target_;
  std::vector<double> value_;
  std::vector<std::uint32_t> transition_action_;  // DTMC/CTMC
  std::vector<std::uint8_t> deadlock_;
  std::uint64_t normalised_states_ = 0;  // DTMC states with more than one enabled choice

  // Per-state scratch.
  std::uint32_t current_ = 0;
  std::vector<std::int32_t> values_;
  std::vector<std::uint64_t> words_scratch_;
  std::vector<std::uint32_t> stamp_;          // per command: current_ + 1 when its outcomes are evaluated
  std::vector<std::uint32_t> outcome_start_;  // per command
  std::vector<std::uint32_t> outcome_count_;
  std::vector<Outcome> outcomes_;
  std::vector<Delta> deltas_;
  std::vector<std::vector<std::uint32_t>> enabled_by_action_;  // [0]: unlabelled
  std::vector<std::uint32_t> touched_actions_;
  std::vector<Combination> combinations_;
  std::vector<Combination> previous_combinations_;
  std::vector<std::uint32_t> parts_;
  std::vector<std::uint32_t> digits_;
  std::vector<RawTransition> raw_;  // DTMC/CTMC: the state's transitions before merging
  std::vector<double> choice_sums_;

  // Numbering.
  std::vector<std::uint32_t> order_;  // final index -> discovery index
  std::vector<std::uint32_t> rank_;   // discovery index -> final index
};

Compiled Explorer::compile(const Expression& e, const std::string& what) const {
  Expression folded = e;
  EvaluationError error;
  if (!fold(folded, constants_, error)) fail(error.position, error.problem + " (in " + what + ")");
  std::vector<VariableRange> ranges(layout_.size());
  for (std::size_t v = 0; v < layout_.size(); ++v) ranges[v] = VariableRange{layout_[v].low, layout_[v].high};
  return StateFunction(std::move(folded), ranges);
}

void Explorer::layout_variables() {
  layout_.resize(d_.variables.size());
  std::uint32_t word = 0, used = 0;
  for (std::size_t v = 0; v < d_.variables.size(); ++v) {
    const auto& var = d_.variables[v];
    Layout& l = layout_[v];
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
      if (!evaluate(*var.low, constants_, {}, lo, error) || !evaluate(*var.high, constants_, {}, hi, error)) fail(error.position, error.problem);
      l.low = lo.integer;
      l.high = hi.integer;
      if (l.low > l.high) {
        fail(var.position, "the range of " + var.name + " is empty: [" + std::to_string(l.low) + ".." + std::to_string(l.high) + "]");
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
    total_bits_ += l.bits;
  }
  words_ = word + 1;
}

void Explorer::compile_model() {
  type_ = d_.type;
  modules_.resize(d_.modules.size());
  for (std::size_t m = 0; m < d_.modules.size(); ++m) {
    const auto& module = d_.modules[m];
    for (std::size_t ci = 0; ci < module.commands.size(); ++ci) {
      const auto& cd = module.commands[ci];
      const std::string what = "command " + std::to_string(ci + 1) + " of module " + module.name;
      CompiledCommand c;
      c.module = static_cast<std::uint32_t>(m);
      c.action = cd.action;
      c.source = &cd;
      c.number = static_cast<std::uint32_t>(ci + 1);
      c.guard = compile(cd.guard, "the guard of " + what);
      if (c.guard.is_false()) {
        // Never enabled (PRISM warns likewise); it still counts for its module's alphabet.
        continue;
      }
      for (const auto& u : cd.updates) {
        CompiledUpdate cu;
        if (u.probability) {
          cu.has_probability = true;
          cu.probability = compile(*u.probability, "a probability of " + what);
        }
        for (const auto& a : u.assignments) {
          cu.assignments.push_back(CompiledAssignment{static_cast<std::uint32_t>(a.variable_index), compile(a.value, "an update of " + what)});
        }
        c.updates.push_back(std::move(cu));
      }
      modules_[m].commands.push_back(static_cast<std::uint32_t>(commands_.size()));
      commands_.push_back(std::move(c));
    }
    build_dispatch(modules_[m]);
  }
  modules_with_action_.assign(d_.actions.size() + 1, {});
  for (std::size_t m = 0; m < d_.modules.size(); ++m) {
    for (const std::uint32_t a : d_.modules[m].alphabet) modules_with_action_[a].push_back(static_cast<std::uint32_t>(m));
  }
  enabled_by_action_.assign(d_.actions.size() + 1, {});
  stamp_.assign(commands_.size(), 0);
  outcome_start_.assign(commands_.size(), 0);
  outcome_count_.assign(commands_.size(), 0);
}

// The variable tested for equality (v = constant, a conjunct of the guard) by most of a module's commands, and
// per value the commands that can be enabled.
void Explorer::build_dispatch(CompiledModule& m) {
  if (m.commands.size() < 4) return;
  auto equality_of = [](const Expression& guard, std::int32_t& variable, std::int64_t& value) {
    auto test = [&](const Expression& e) {
      if (e.kind != ExprKind::kBinary || e.op != Operator::kEq) return false;
      const Expression& a = e.operands[0];
      const Expression& b = e.operands[1];
      if (a.kind == ExprKind::kVariable && b.is_literal() && b.type != ValueType::kDouble && a.type != ValueType::kBool) {
        variable = a.variable;
        value = b.value.integer;
        return true;
      }
      if (b.kind == ExprKind::kVariable && a.is_literal() && a.type != ValueType::kDouble && b.type != ValueType::kBool) {
        variable = b.variable;
        value = a.value.integer;
        return true;
      }
      return false;
    };
    std::vector<std::pair<std::int32_t, std::int64_t>> found;
    if (guard.kind == ExprKind::kAnd) {
      for (const auto& o : guard.operands) {
        if (test(o)) found.emplace_back(variable, value);
      }
    } else if (test(guard)) {
      found.emplace_back(variable, value);
    }
    return found;
  };
  std::vector<std::uint32_t> count(layout_.size(), 0);
  for (const std::uint32_t c : m.commands) {
    std::int32_t v = -1;
    std::int64_t value = 0;
    std::vector<bool> seen(layout_.size(), false);
    for (const auto& [var, val] : equality_of(commands_[c].guard.expression(), v, value)) {
      (void)val;
      if (!seen[static_cast<std::size_t>(var)]) ++count[static_cast<std::size_t>(var)];
      seen[static_cast<std::size_t>(var)] = true;
    }
  }
  std::int32_t best = -1;
  for (std::size_t v = 0; v < count.size(); ++v) {
    const auto span = static_cast<std::uint64_t>(layout_[v].high - layout_[v].low);
    if (count[v] >= 2 && span < 65536 && (best < 0 || count[v] > count[static_cast<std::size_t>(best)])) best = static_cast<std::int32_t>(v);
  }
  if (best < 0) return;
  const Layout& l = layout_[static_cast<std::size_t>(best)];
  const auto values = static_cast<std::size_t>(l.high - l.low + 1);
  std::vector<std::vector<std::uint32_t>> lists(values);
  for (const std::uint32_t c : m.commands) {
    std::int32_t v = -1;
    std::int64_t value = 0;
    bool constrained = false;
    std::int64_t wanted = 0;
    bool contradictory = false;
    for (const auto& [var, val] : equality_of(commands_[c].guard.expression(), v, value)) {
      if (var != best) continue;
      if (constrained && val != wanted) contradictory = true;
      constrained = true;
      wanted = val;
    }
    if (contradictory) continue;
    if (!constrained) {
      for (auto& list : lists) list.push_back(c);
    } else if (wanted >= l.low && wanted <= l.high) {
      lists[static_cast<std::size_t>(wanted - l.low)].push_back(c);
    }
  }
  m.dispatch_variable = best;
  m.dispatch_low = l.low;
  m.dispatch_start.assign(values + 1, 0);
  for (std::size_t i = 0; i < values; ++i) {
    m.dispatch_start[i + 1] = m.dispatch_start[i] + static_cast<std::uint32_t>(lists[i].size());
    m.dispatch_list.insert(m.dispatch_list.end(), lists[i].begin(), lists[i].end());
  }
}

void Explorer::encode(const std::int32_t* values, std::uint64_t* words) const noexcept {
  for (std::uint32_t w = 0; w < words_; ++w) words[w] = 0;
  for (std::size_t v = 0; v < layout_.size(); ++v) {
    const Layout& l = layout_[v];
    words[l.word] |= (static_cast<std::uint64_t>(values[v] - l.low) & l.mask) << l.shift;
  }
}

void Explorer::decode(const std::uint64_t* words, std::int32_t* values) const noexcept {
  for (std::size_t v = 0; v < layout_.size(); ++v) {
    const Layout& l = layout_[v];
    values[v] = static_cast<std::int32_t>(static_cast<std::int64_t>((words[l.word] >> l.shift) & l.mask) + l.low);
  }
}

std::uint64_t Explorer::key_of(const std::uint64_t* words) const noexcept {
  if (words_ == 1) return words[0];
  std::uint64_t h = 0;
  for (std::uint32_t k = 0; k < words_; ++k) h = mix(h ^ words[k]);
  return h;
}

void Explorer::grow_table() {
  const std::size_t size = table_.empty() ? 1024 : table_.size() * 2;
  table_.assign(size, TableEntry{});
  table_mask_ = size - 1;
  for (std::uint32_t i = 0; i < state_count_; ++i) {
    const std::uint64_t key = key_of(&packed_[static_cast<std::size_t>(i) * words_]);
    std::uint64_t slot = mix(key) & table_mask_;
    while (table_[slot].index != 0) slot = (slot + 1) & table_mask_;
    table_[slot] = TableEntry{key, i + 1};
  }
}

std::uint32_t Explorer::intern(const std::uint64_t* words) {
  // The key (the packed state itself when it fits a word, else its hash) sits in the table, so a lookup
  // touches packed_ only for a multi-word state whose hash matches.
  const std::uint64_t key = key_of(words);
  std::uint64_t slot = mix(key) & table_mask_;
  for (;;) {
    const TableEntry& entry = table_[slot];
    if (entry.index == 0) break;
    if (entry.key == key) {
      if (words_ == 1) return entry.index - 1;
      const std::uint64_t* w = &packed_[static_cast<std::size_t>(entry.index - 1) * words_];
      bool same = true;
      for (std::uint32_t k = 0; k < words_ && same; ++k) same = w[k] == words[k];
      if (same) return entry.index - 1;
    }
    slot = (slot + 1) & table_mask_;
  }
  if (state_count_ >= options_.max_states) {
    throw ModelError(d_.name + ": the model has more than " + std::to_string(options_.max_states) +
                     " reachable states (the limit; raise it with --max-states N)");
  }
  if (state_count_ >= 0xFFFFFFF0u) throw ModelError(d_.name + ": more than 2^32 states (carepath's indices are 32-bit)");
  const std::uint32_t index = state_count_++;
  packed_.insert(packed_.end(), words, words + words_);
  table_[slot] = TableEntry{key, index + 1};
  if (static_cast<std::uint64_t>(state_count_) * 2 > table_.size()) grow_table();
  return index;
}

std::string Explorer::describe_state(const std::int32_t* values) const {
  std::string s = "(";
  for (std::size_t v = 0; v < layout_.size(); ++v) {
    if (v > 0) s += ",";
    s += d_.variables[v].name + "=" + (layout_[v].boolean ? (values[v] != 0 ? "true" : "false") : std::to_string(values[v]));
  }
  return s + ")";
}

void Explorer::fail_in_state(const CompiledCommand& c, const std::string& problem) const {
  const auto& cd = *c.source;
  fail(cd.position, problem + ", in state " + describe_state(values_.data()) + ", command " + std::to_string(c.number) + " of module " +
                        d_.modules[c.module].name + ": " + cd.text);
}

void Explorer::program_fault(const Compiled& c, const std::string& context, const CompiledCommand* command) const {
  Value ignored;
  EvaluationError error;
  evaluate(c.expression(), constants_, values_, ignored, error);
  if (error.problem.empty()) error.problem = "evaluation failed";
  if (command != nullptr) fail_in_state(*command, context + ": " + error.problem);
  fail(error.position, context + ": " + error.problem + ", in state " + describe_state(values_.data()));
}

std::vector<std::vector<std::int32_t>> Explorer::initial_valuations() {
  std::vector<std::vector<std::int32_t>> out;
  const std::size_t n = layout_.size();
  if (!d_.init) {
    std::vector<std::int32_t> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& var = d_.variables[i];
      if (var.init) {
        Value x;
        EvaluationError error;
        if (!evaluate(*var.init, constants_, {}, x, error)) fail(error.position, error.problem);
        if (x.integer < layout_[i].low || x.integer > layout_[i].high) {
          fail(var.init->position, "the initial value of " + var.name + " (" + std::to_string(x.integer) + ") is outside its range [" +
                                       std::to_string(layout_[i].low) + ".." + std::to_string(layout_[i].high) + "]");
        }
        v[i] = static_cast<std::int32_t>(x.integer);
      } else {
        v[i] = static_cast<std::int32_t>(layout_[i].low);
      }
    }
    out.push_back(std::move(v));
    return out;
  }
  // init ... endinit: every valuation of the variables, in PRISM's order (the last variable fastest).
  std::uint64_t candidates = 1;
  for (const auto& l : layout_) {
    const auto size = static_cast<std::uint64_t>(l.high - l.low) + 1;
    if (candidates > kMaxInitCandidates / size) {
      fail(d_.init->position, "init ... endinit over more than " + std::to_string(kMaxInitCandidates) +
                                  " valuations of the variables (every one is tested, as PRISM does); narrow the ranges");
    }
    candidates *= size;
  }
  const Compiled init = compile(*d_.init, "the init ... endinit expression");
  std::vector<std::int32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::int32_t>(layout_[i].low);
  for (std::uint64_t k = 0; k < candidates; ++k) {
    bool holds = false;
    values_ = v;
    if (!init.boolean(v.data(), holds)) program_fault(init, "init ... endinit", nullptr);
    if (holds) out.push_back(v);
    for (std::size_t i = n; i-- > 0;) {
      if (v[i] < layout_[i].high) {
        ++v[i];
        break;
      }
      v[i] = static_cast<std::int32_t>(layout_[i].low);
    }
  }
  if (out.empty()) fail(d_.init->position, "no state satisfies the init ... endinit expression");
  return out;
}

void Explorer::collect_enabled() {
  for (const std::uint32_t a : touched_actions_) enabled_by_action_[a].clear();
  touched_actions_.clear();
  enabled_by_action_[0].clear();
  const std::int32_t* state = values_.data();
  for (std::size_t m = 0; m < modules_.size(); ++m) {
    const CompiledModule& module = modules_[m];
    const std::uint32_t* list = module.commands.data();
    std::size_t count = module.commands.size();
    if (module.dispatch_variable >= 0) {
      const auto i = static_cast<std::size_t>(state[module.dispatch_variable] - module.dispatch_low);
      list = module.dispatch_list.data() + module.dispatch_start[i];
      count = module.dispatch_start[i + 1] - module.dispatch_start[i];
    }
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t c = list[k];
      const CompiledCommand& command = commands_[c];
      bool enabled = false;
      if (!command.guard.boolean(state, enabled)) program_fault(command.guard, "the guard", &command);
      if (!enabled) continue;
      auto& bucket = enabled_by_action_[command.action];
      if (command.action != 0 && bucket.empty()) touched_actions_.push_back(command.action);
      bucket.push_back(c);
    }
  }
  std::sort(touched_actions_.begin(), touched_actions_.end());
}

void Explorer::evaluate_outcomes(std::uint32_t c) {
  if (stamp_[c] == current_ + 1) return;
  stamp_[c] = current_ + 1;
  const CompiledCommand& command = commands_[c];
  const std::int32_t* state = values_.data();
  outcome_start_[c] = static_cast<std::uint32_t>(outcomes_.size());
  double sum = 0.0;
  const bool rates = type_ == ModelType::kCtmc;
  for (const CompiledUpdate& u : command.updates) {
    double p = 1.0;
    if (u.has_probability) {
      if (!u.probability.real(state, p)) program_fault(u.probability, rates ? "a rate" : "a probability", &command);
      if (!std::isfinite(p)) fail_in_state(command, std::string(rates ? "rate" : "probability") + " " + Value::of_double(p).to_string() + " is not finite");
      if (p < 0.0) fail_in_state(command, std::string(rates ? "rate" : "probability") + " " + Value::of_double(p).to_string() + " is negative");
    }
    if (p == 0.0) continue;
    sum += p;
    Outcome o;
    o.probability = p;
    o.delta_start = static_cast<std::uint32_t>(deltas_.size());
    for (const CompiledAssignment& a : u.assignments) {
      std::int64_t v = 0;
      if (!a.value.integer(state, v)) program_fault(a.value, "the update of " + d_.variables[a.variable].name, &command);
      const Layout& l = layout_[a.variable];
      if (v < l.low || v > l.high) {
        fail_in_state(command, "the update " + d_.variables[a.variable].name + "'=" + to_string(a.value.expression()) + " gives " +
                                   (l.boolean ? (v != 0 ? std::string("true") : std::string("false")) : std::to_string(v)) +
                                   ", outside the range [" + std::to_string(l.low) + ".." + std::to_string(l.high) + "] of " +
                                   d_.variables[a.variable].name);
      }
      deltas_.push_back(Delta{a.variable, static_cast<std::int32_t>(v)});
    }
    o.delta_count = static_cast<std::uint32_t>(deltas_.size()) - o.delta_start;
    outcomes_.push_back(o);
  }
  outcome_count_[c] = static_cast<std::uint32_t>(outcomes_.size()) - outcome_start_[c];
  if (outcome_count_[c] == 0) {
    fail_in_state(command, std::string(rates ? "the rates" : "the probabilities") + (command.updates.size() > 1 ? " sum to zero" : " is zero"));
  }
  if (type_ == ModelType::kDtmc || type_ == ModelType::kMdp) {
    // PRISM's explicit engine: |(sum - 1) / sum| < 1e-12 (Evaluator.checkProbabilitySum).
    if (!(std::abs((sum - 1.0) / sum) < 1e-12)) {
      fail_in_state(command, "the probabilities sum to " + Value::of_double(sum).to_string() + ", not 1");
    }
  }
}

void Explorer::default_combinations() {
  combinations_.clear();
  parts_.clear();
  // Unlabelled commands, module by module, command by command: a choice each.
  for (const std::uint32_t c : enabled_by_action_[0]) {
    combinations_.push_back(Combination{0, static_cast<std::uint32_t>(parts_.size()), 1});
    parts_.push_back(c);
  }
  // Each action, in order: a product over the modules that have it, if each has an enabled command. The
  // module's commands (k of them) multiply the choices so far, the earlier choices varying fastest.
  for (const std::uint32_t a : touched_actions_) {
    const auto& enabled = enabled_by_action_[a];
    const auto& needed = modules_with_action_[a];
    // enabled is in module order; count its distinct modules.
    std::size_t modules = 0;
    for (std::size_t i = 0; i < enabled.size(); ++i) {
      if (i == 0 || commands_[enabled[i]].module != commands_[enabled[i - 1]].module) ++modules;
    }
    if (modules < needed.size()) continue;
    const std::size_t first_combination = combinations_.size();
    std::size_t begin = 0;
    std::size_t participants = 0;
    while (begin < enabled.size()) {
      std::size_t end = begin + 1;
      while (end < enabled.size() && commands_[enabled[end]].module == commands_[enabled[begin]].module) ++end;
      const std::size_t count = end - begin;
      if (participants == 0) {
        for (std::size_t k = begin; k < end; ++k) {
          combinations_.push_back(Combination{a, static_cast<std::uint32_t>(parts_.size()), 1});
          parts_.push_back(enabled[k]);
        }
      } else {
        // New choices: for each of this module's commands k (slowest), each earlier choice l (fastest).
        const std::size_t n = combinations_.size() - first_combination;
        std::vector<Combination>& previous = previous_combinations_;
        previous.assign(combinations_.begin() + static_cast<std::ptrdiff_t>(first_combination), combinations_.end());
        combinations_.resize(first_combination);
        for (std::size_t k = 0; k < count; ++k) {
          for (std::size_t l = 0; l < n; ++l) {
            const Combination& p = previous[l];
            Combination next{a, static_cast<std::uint32_t>(parts_.size()), p.count + 1};
            for (std::uint32_t i = 0; i < p.count; ++i) parts_.push_back(parts_[p.first + i]);
            parts_.push_back(enabled[begin + k]);
            combinations_.push_back(next);
          }
        }
      }
      ++participants;
      begin = end;
    }
  }
}

}  // namespace

// The system ... endsystem composition (PRISM's symbolic semantics, which its explicit engine lacks): each
// operator's choices from its operands', actions hidden (unlabelled) or renamed on the way up.
namespace {

struct SystemChoice {
  std::uint32_t action = 0;
  std::vector<std::uint32_t> commands;
};

void compose(const SystemExpr& s, const ModelDefinition& d, const std::vector<std::vector<std::uint32_t>>& enabled_by_module,
             std::vector<SystemChoice>& out, std::vector<std::uint32_t>& alphabet) {
  switch (s.kind) {
    case SystemExpr::Kind::kModule: {
      std::uint32_t m = 0;
      while (d.modules[m].name != s.name) ++m;
      alphabet = d.modules[m].alphabet;
      for (const std::uint32_t c : enabled_by_module[m]) out.push_back(SystemChoice{0, {c}});
      return;
    }
    case SystemExpr::Kind::kHide:
    case SystemExpr::Kind::kRename: {
      std::vector<SystemChoice> inner;
      compose(s.operands[0], d, enabled_by_module, inner, alphabet);
      auto map = [&](std::uint32_t a) -> std::uint32_t {
        if (a == 0) return 0;
        const std::string& name = d.actions[a - 1];
        if (s.kind == SystemExpr::Kind::kHide) return std::find(s.actions.begin(), s.actions.end(), name) != s.actions.end() ? 0 : a;
        for (const auto& [from, to] : s.renames) {
          if (from == name) return d.find_action(to);
        }
        return a;
      };
      for (auto& c : inner) c.action = map(c.action);
      std::vector<std::uint32_t> mapped;
      for (const std::uint32_t a : alphabet) {
        const std::uint32_t b = map(a);
        if (b != 0 && std::find(mapped.begin(), mapped.end(), b) == mapped.end()) mapped.push_back(b);
      }
      std::sort(mapped.begin(), mapped.end());
      alphabet = std::move(mapped);
      out.insert(out.end(), inner.begin(), inner.end());
      return;
    }
    default: break;
  }
  // Parallel operators, folded left to right.
  std::vector<SystemChoice> left;
  std::vector<std::uint32_t> left_alphabet;
  compose(s.operands[0], d, enabled_by_module, left, left_alphabet);
  for (std::size_t i = 1; i < s.operands.size(); ++i) {
    std::vector<SystemChoice> right;
    std::vector<std::uint32_t> right_alphabet;
    compose(s.operands[i], d, enabled_by_module, right, right_alphabet);
    std::vector<std::uint32_t> sync;
    if (s.kind == SystemExpr::Kind::kFullParallel) {
      std::set_intersection(left_alphabet.begin(), left_alphabet.end(), right_alphabet.begin(), right_alphabet.end(), std::back_inserter(sync));
    } else if (s.kind == SystemExpr::Kind::kParallel) {
      for (const auto& name : s.actions) sync.push_back(d.find_action(name));
      std::sort(sync.begin(), sync.end());
    }
    auto synchronised = [&](std::uint32_t a) { return a != 0 && std::binary_search(sync.begin(), sync.end(), a); };
    std::vector<SystemChoice> result;
    for (const auto& c : left) {
      if (!synchronised(c.action)) result.push_back(c);
    }
    for (const auto& c : right) {
      if (!synchronised(c.action)) result.push_back(c);
    }
    for (const auto& l : left) {
      if (!synchronised(l.action)) continue;
      for (const auto& r : right) {
        if (r.action != l.action) continue;
        SystemChoice both{l.action, l.commands};
        both.commands.insert(both.commands.end(), r.commands.begin(), r.commands.end());
        result.push_back(std::move(both));
      }
    }
    std::vector<std::uint32_t> merged;
    std::set_union(left_alphabet.begin(), left_alphabet.end(), right_alphabet.begin(), right_alphabet.end(), std::back_inserter(merged));
    left = std::move(result);
    left_alphabet = std::move(merged);
  }
  out.insert(out.end(), left.begin(), left.end());
  alphabet = std::move(left_alphabet);
}

}  // namespace

namespace {

void Explorer::system_combinations() {
  combinations_.clear();
  parts_.clear();
  std::vector<std::vector<std::uint32_t>> enabled_by_module(d_.modules.size());
  for (std::size_t a = 0; a < enabled_by_action_.size(); ++a) {
    for (const std::uint32_t c : enabled_by_action_[a]) enabled_by_module[commands_[c].module].push_back(c);
  }
  for (auto& list : enabled_by_module) std::sort(list.begin(), list.end());
  std::vector<SystemChoice> choices;
  std::vector<std::uint32_t> alphabet;
  compose(*d_.system, d_, enabled_by_module, choices, alphabet);
  for (auto& ch : choices) {
    // Each choice's commands in module order, so products multiply as the default composition does.
    std::sort(ch.commands.begin(), ch.commands.end(), [&](std::uint32_t x, std::uint32_t y) { return commands_[x].module < commands_[y].module; });
    // The choice's action is the one it carries after hiding/renaming; the commands keep their own.
    combinations_.push_back(Combination{ch.action, static_cast<std::uint32_t>(parts_.size()), static_cast<std::uint32_t>(ch.commands.size())});
    parts_.insert(parts_.end(), ch.commands.begin(), ch.commands.end());
  }
}

// Enumerates the outcomes of one combination in PRISM's order (the first command's outcome varying
// fastest), appending (target, probability) to the state's transitions: raw_ for DTMCs and CTMCs, the
// choice's entries for MDPs and LTSs.
void Explorer::expand(const Combination& combination) {
  for (std::uint32_t i = 0; i < combination.count; ++i) evaluate_outcomes(parts_[combination.first + i]);
  std::uint64_t total = 1;
  for (std::uint32_t i = 0; i < combination.count; ++i) total *= outcome_count_[parts_[combination.first + i]];
  digits_.assign(combination.count, 0);
  const std::uint64_t* current = &packed_[static_cast<std::size_t>(current_) * words_];
  std::uint64_t* words = words_scratch_.data();
  double sum = 0.0;
  for (std::uint64_t t = 0; t < total; ++t) {
    double p = 0.0;
    for (std::uint32_t w = 0; w < words_; ++w) words[w] = current[w];
    for (std::uint32_t i = 0; i < combination.count; ++i) {
      const std::uint32_t c = parts_[combination.first + i];
      const Outcome& o = outcomes_[outcome_start_[c] + digits_[i]];
      p = i == 0 ? o.probability : p * o.probability;
      for (std::uint32_t k = 0; k < o.delta_count; ++k) {
        const Delta& delta = deltas_[o.delta_start + k];
        const Layout& l = layout_[delta.variable];
        words[l.word] = (words[l.word] & ~(l.mask << l.shift)) | ((static_cast<std::uint64_t>(delta.value - l.low) & l.mask) << l.shift);
      }
    }
    // Advance the mixed-radix counter (first digit fastest).
    for (std::uint32_t i = 0; i < combination.count; ++i) {
      if (++digits_[i] < outcome_count_[parts_[combination.first + i]]) break;
      digits_[i] = 0;
    }
    sum += p;
    const std::uint32_t target = intern(words);
    current = &packed_[static_cast<std::size_t>(current_) * words_];  // interning may have grown packed_
    if (p == 0.0) continue;  // an underflowed product: PRISM drops zero probabilities
    if (type_ == ModelType::kDtmc || type_ == ModelType::kCtmc) {
      raw_.push_back(RawTransition{target, p, combination.action});
    } else {
      // Distribution.add: probabilities to one target sum, in outcome order.
      const std::size_t first = choice_first_transition_.back();
      bool merged = false;
      if (type_ == ModelType::kMdp) {
        for (std::size_t j = first; j < target_.size(); ++j) {
          if (target_[j] == target) {
            value_[j] += p;
            merged = true;
            break;
          }
        }
      }
      if (!merged) {
        target_.push_back(target);
        value_.push_back(p);
      }
    }
  }
  choice_sums_.push_back(sum);
}

void Explorer::finish_choice_mdp(std::uint32_t action, std::size_t first) {
  // Sort the new choice's transitions by discovery index, so that duplicates compare entry by entry.
  const std::size_t n = target_.size() - first;
  for (std::size_t i = first + 1; i < target_.size(); ++i) {
    const std::uint32_t t = target_[i];
    const double v = value_[i];
    std::size_t j = i;
    while (j > first && target_[j - 1] > t) {
      target_[j] = target_[j - 1];
      value_[j] = value_[j - 1];
      --j;
    }
    target_[j] = t;
    value_[j] = v;
  }
  // PRISM's explicit engine drops a choice equal to an earlier one of the state (same action, same
  // distribution within 1e-12 relative: MDPSimple.allowDupes = false).
  if (type_ == ModelType::kMdp) {
    const std::uint32_t state_first = state_first_choice_.back();
    for (std::size_t c = state_first; c + 1 < choice_first_transition_.size(); ++c) {
      if (choice_action_[c] != action) continue;
      const std::size_t b = choice_first_transition_[c], e = choice_first_transition_[c + 1];
      if (e - b != n) continue;
      bool same = true;
      for (std::size_t k = 0; k < n && same; ++k) same = target_[b + k] == target_[first + k] && doubles_close_relative(value_[b + k], value_[first + k]);
      if (same) {
        target_.resize(first);
        value_.resize(first);
        return;
      }
    }
  }
  choice_action_.push_back(action);
  choice_first_transition_.push_back(static_cast<std::uint32_t>(target_.size()));
}

void Explorer::explore_state(std::uint32_t s) {
  current_ = s;
  decode(&packed_[static_cast<std::size_t>(s) * words_], values_.data());
  outcomes_.clear();
  deltas_.clear();
  collect_enabled();
  if (d_.system) system_combinations();
  else default_combinations();

  state_first_choice_.push_back(static_cast<std::uint32_t>(choice_action_.size()));
  choice_sums_.clear();
  const bool chain = type_ == ModelType::kDtmc || type_ == ModelType::kCtmc;
  if (chain) {
    raw_.clear();
    for (const Combination& c : combinations_) expand(c);
    if (raw_.empty()) {
      deadlock_.push_back(1);
      target_.push_back(s);
      value_.push_back(1.0);
      transition_action_.push_back(0);
    } else {
      deadlock_.push_back(0);
      if (type_ == ModelType::kDtmc) {
        // Updater: a DTMC's probabilities are scaled by 1 / (the sum over all its choices).
        double total = 0.0;
        for (const double c : choice_sums_) total += c;
        if (combinations_.size() > 1) ++normalised_states_;
        const double factor = 1.0 / total;
        for (auto& t : raw_) t.value *= factor;
      }
      // DTMCSimple.addToProbability: one transition per (target, action), probabilities summed in order.
      const std::size_t first = target_.size();
      for (const RawTransition& t : raw_) {
        if (t.value == 0.0) continue;
        bool merged = false;
        for (std::size_t j = first; j < target_.size(); ++j) {
          if (target_[j] == t.target && transition_action_[j] == t.action) {
            value_[j] += t.value;
            merged = true;
            break;
          }
        }
        if (!merged) {
          target_.push_back(t.target);
          value_.push_back(t.value);
          transition_action_.push_back(t.action);
        }
      }
    }
    choice_action_.push_back(0);
    choice_first_transition_.push_back(static_cast<std::uint32_t>(target_.size()));
    return;
  }
  for (const Combination& c : combinations_) {
    const std::size_t first = target_.size();
    if (type_ == ModelType::kLts) {
      // An LTS choice per outcome (each command has exactly one update).
      expand(c);
      for (std::size_t j = first; j < target_.size(); ++j) {
        choice_action_.push_back(c.action);
        choice_first_transition_.push_back(static_cast<std::uint32_t>(j + 1));
      }
      continue;
    }
    expand(c);
    finish_choice_mdp(c.action, first);
  }
  if (choice_action_.size() == state_first_choice_.back()) {
    deadlock_.push_back(1);
    target_.push_back(s);
    value_.push_back(1.0);
    choice_action_.push_back(0);
    choice_first_transition_.push_back(static_cast<std::uint32_t>(target_.size()));
  } else {
    deadlock_.push_back(0);
  }
}

void Explorer::number_states() {
  // PRISM's order: lexicographic in the variables' values (State.compareTo), which is the order of the
  // packed words, read as unsigned numbers from the first word.
  const std::uint32_t n = state_count_;
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  if (words_ == 1 && total_bits_ <= 64) {
    // LSD radix sort on the used (top) bits, 16 at a time.
    const std::uint32_t bits = total_bits_;
    std::vector<std::uint64_t> keys(n);
    for (std::uint32_t i = 0; i < n; ++i) keys[i] = bits == 0 ? 0 : packed_[i] >> (64 - bits);
    std::vector<std::uint32_t> scratch(n);
    std::vector<std::uint32_t> count(65537);
    for (std::uint32_t shift = 0; shift < bits; shift += 16) {
      std::fill(count.begin(), count.end(), 0u);
      for (std::uint32_t i = 0; i < n; ++i) ++count[((keys[order_[i]] >> shift) & 0xFFFF) + 1];
      for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
      for (std::uint32_t i = 0; i < n; ++i) scratch[count[(keys[order_[i]] >> shift) & 0xFFFF]++] = order_[i];
      order_.swap(scratch);
    }
  } else {
    const std::uint32_t w = words_;
    const std::uint64_t* p = packed_.data();
    std::sort(order_.begin(), order_.end(), [p, w](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t* x = p + static_cast<std::size_t>(a) * w;
      const std::uint64_t* y = p + static_cast<std::size_t>(b) * w;
      for (std::uint32_t k = 0; k < w; ++k) {
        if (x[k] != y[k]) return x[k] < y[k];
      }
      return false;
    });
  }
  rank_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) rank_[order_[i]] = i;
}

void Explorer::write_model(BuiltModel& out) {
  const std::uint32_t n = state_count_;
  const std::size_t choices = choice_action_.size();
  const std::size_t transitions = target_.size();
  const bool chain = type_ == ModelType::kDtmc || type_ == ModelType::kCtmc;
  ModelBuilder builder;
  builder.set_sum_tolerance(kBuilderSumTolerance);
  ModelBuilder::Arrays a = builder.fill(n, choices, transitions);
  std::vector<std::uint32_t> choice_ids(chain ? 0 : choices);
  std::vector<std::uint32_t> transition_ids(chain ? transitions : 0);
  std::vector<double> rates(type_ == ModelType::kCtmc ? transitions : 0);
  std::vector<double> exit_rates(type_ == ModelType::kCtmc ? n : 0);
  std::vector<std::string> table;
  table.emplace_back();
  for (const auto& name : d_.actions) table.push_back(name);
  // Java's Objects.toString(null) is "null": DTMC transitions to one target sort by action string that way.
  auto action_string = [&](std::uint32_t id) -> std::string_view { return id == 0 ? std::string_view("null") : std::string_view(table[id]); };

  std::uint32_t c_out = 0, j_out = 0;
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint32_t old = order_[s];
    a.group_start[s] = c_out;
    const std::uint32_t c_begin = state_first_choice_[old];
    const std::uint32_t c_end = old + 1 < n ? state_first_choice_[old + 1] : static_cast<std::uint32_t>(choices);
    double exit = 0.0;
    for (std::uint32_t c = c_begin; c < c_end; ++c) {
      a.row_start[c_out] = j_out;
      if (!chain) choice_ids[c_out] = choice_action_[c];
      const std::uint32_t j_begin = choice_first_transition_[c], j_end = choice_first_transition_[c + 1];
      const std::uint32_t first = j_out;
      for (std::uint32_t j = j_begin; j < j_end; ++j) {
        a.columns[j_out] = rank_[target_[j]];
        a.values[j_out] = value_[j];
        if (chain) transition_ids[j_out] = transition_action_[j];
        ++j_out;
      }
      // Sort by target (then action, for chains): insertion sort, choices are short.
      for (std::uint32_t i = first + 1; i < j_out; ++i) {
        const StateIndex t = a.columns[i];
        const double v = a.values[i];
        const std::uint32_t act = chain ? transition_ids[i] : 0;
        std::uint32_t k = i;
        while (k > first && (a.columns[k - 1] > t || (chain && a.columns[k - 1] == t && action_string(transition_ids[k - 1]) > action_string(act)))) {
          a.columns[k] = a.columns[k - 1];
          a.values[k] = a.values[k - 1];
          if (chain) transition_ids[k] = transition_ids[k - 1];
          --k;
        }
        a.columns[k] = t;
        a.values[k] = v;
        if (chain) transition_ids[k] = act;
      }
      if (type_ == ModelType::kCtmc) {
        for (std::uint32_t i = first; i < j_out; ++i) exit += a.values[i];
        for (std::uint32_t i = first; i < j_out; ++i) {
          rates[i] = a.values[i];
          a.values[i] = a.values[i] / exit;
        }
        exit_rates[s] = exit;
      }
      ++c_out;
    }
  }
  if (!chain) builder.set_choice_actions(table, std::move(choice_ids));
  std::uint32_t first_initial = kNone;
  for (const std::uint32_t i : initial_) first_initial = std::min(first_initial, rank_[i]);
  builder.set_initial_state(first_initial);
  builder.finish_into(out.model);
  out.model.set_type(type_);
  if (chain) out.model.set_transition_actions(std::move(table), std::move(transition_ids));
  if (type_ == ModelType::kCtmc) out.model.set_rates(std::move(rates), std::move(exit_rates));
}

void Explorer::write_labels_rewards_valuations(BuiltModel& out) {
  Model& model = out.model;
  const std::uint32_t n = state_count_;
  const std::size_t vars = layout_.size();
  BitSet init(n), deadlock(n);
  for (const std::uint32_t i : initial_) init.set(rank_[i]);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (deadlock_[i] != 0) deadlock.set(rank_[i]);
  }
  std::vector<Compiled> labels;
  for (const auto& l : d_.labels) labels.push_back(compile(l.expression, "label \"" + l.name + "\""));
  std::vector<BitSet> label_sets(labels.size(), BitSet(n));

  struct RewardPlan {
    std::vector<Compiled> guards, values;
    std::vector<std::uint8_t> transition;
    std::vector<std::uint32_t> action;
    bool has_state = false, has_transition = false;
  };
  std::vector<RewardPlan> plans(d_.rewards.size());
  for (std::size_t r = 0; r < d_.rewards.size(); ++r) {
    const auto& def = d_.rewards[r];
    const std::string what = "reward structure " + (def.name.empty() ? std::to_string(r + 1) : "\"" + def.name + "\"");
    for (const auto& item : def.items) {
      plans[r].guards.push_back(compile(item.guard, "a guard of " + what));
      plans[r].values.push_back(compile(item.value, "a reward of " + what));
      plans[r].transition.push_back(item.transition ? 1 : 0);
      plans[r].action.push_back(item.action);
      (item.transition ? plans[r].has_transition : plans[r].has_state) = true;
    }
  }
  const auto gs = model.group_start();
  const auto rs = model.row_start();
  const auto values = model.values();
  const auto rates = model.rates();
  const bool chain = type_ == ModelType::kDtmc || type_ == ModelType::kCtmc;
  std::vector<RewardStructure> rewards(d_.rewards.size());
  for (std::size_t r = 0; r < rewards.size(); ++r) {
    rewards[r].name = d_.rewards[r].name;
    rewards[r].state_reward.assign(n, 0.0);
    rewards[r].transition_reward.assign(chain ? model.transition_count() : model.choice_count(), 0.0);
    rewards[r].choice_reward.assign(model.choice_count(), 0.0);
  }
  StateValuations valuations;
  if (options_.state_valuations) {
    for (std::size_t v = 0; v < vars; ++v) {
      valuations.variables.push_back(d_.variables[v].name);
      valuations.is_boolean.push_back(layout_[v].boolean ? 1 : 0);
    }
    valuations.values.resize(static_cast<std::size_t>(n) * vars);
  }
  std::vector<double> item_value;
  std::vector<std::uint8_t> item_holds;
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint32_t old = order_[s];
    decode(&packed_[static_cast<std::size_t>(old) * words_], values_.data());
    const std::int32_t* state = values_.data();
    if (options_.state_valuations) {
      for (std::size_t v = 0; v < vars; ++v) valuations.values[static_cast<std::size_t>(s) * vars + v] = state[v];
    }
    for (std::size_t l = 0; l < labels.size(); ++l) {
      bool holds = false;
      if (!labels[l].boolean(state, holds)) program_fault(labels[l], "label \"" + d_.labels[l].name + "\"", nullptr);
      if (holds) label_sets[l].set(s);
    }
    for (std::size_t r = 0; r < plans.size(); ++r) {
      const RewardPlan& plan = plans[r];
      RewardStructure& rew = rewards[r];
      const std::size_t items = plan.guards.size();
      item_value.assign(items, 0.0);
      item_holds.assign(items, 0);
      double state_reward = 0.0;
      for (std::size_t i = 0; i < items; ++i) {
        if (plan.transition[i] != 0 && deadlock.test(s)) continue;  // no reward on a fixed deadlock's loop
        bool holds = false;
        if (!plan.guards[i].boolean(state, holds)) program_fault(plan.guards[i], "a reward guard", nullptr);
        if (!holds) continue;
        double v = 0.0;
        if (!plan.values[i].real(state, v)) program_fault(plan.values[i], "a reward", nullptr);
        if (!std::isfinite(v)) {
          fail(d_.rewards[r].items[i].position, "the reward " + to_string(plan.values[i].expression()) + " is " + Value::of_double(v).to_string() +
                                                     " (not finite) in state " + describe_state(state));
        }
        item_holds[i] = 1;
        item_value[i] = v;
        if (plan.transition[i] == 0) state_reward += v;
      }
      rew.state_reward[s] = state_reward;
      auto action_reward = [&](std::uint32_t action) {
        double sum = 0.0;
        for (std::size_t i = 0; i < items; ++i) {
          if (plan.transition[i] != 0 && item_holds[i] != 0 && plan.action[i] == action) sum += item_value[i];
        }
        return sum;
      };
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if (!chain) {
          const double t = plan.has_transition ? action_reward(model.action_ids().empty() ? 0 : model.action_ids()[c]) : 0.0;
          rew.transition_reward[c] = t;
          rew.choice_reward[c] = state_reward + t;
          continue;
        }
        double expected = 0.0;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          const double t = plan.has_transition ? action_reward(model.transition_action_ids()[j]) : 0.0;
          rew.transition_reward[j] = t;
          expected += (type_ == ModelType::kCtmc ? rates[j] : values[j]) * t;
        }
        // CTMC: the embedded DTMC's reward per visit, (state rate reward + sum rate * reward) / exit rate.
        rew.choice_reward[c] = type_ == ModelType::kCtmc ? (state_reward + expected) / model.exit_rates()[s] : state_reward + expected;
      }
    }
  }
  model.set_label("init", std::move(init));
  model.set_label("deadlock", std::move(deadlock));
  for (std::size_t l = 0; l < labels.size(); ++l) model.set_label(d_.labels[l].name, std::move(label_sets[l]));
  for (auto& r : rewards) model.add_reward(std::move(r));
  if (options_.state_valuations) model.set_state_valuations(std::move(valuations));
}

BuiltModel Explorer::run() {
  const auto t0 = Clock::now();
  BuiltModel out;
  out.type = d_.type;
  layout_variables();
  compile_model();
  values_.assign(layout_.size(), 0);
  words_scratch_.assign(words_, 0);
  const auto initial = initial_valuations();
  out.statistics.constants_seconds = seconds_since(t0);

  const auto t1 = Clock::now();
  grow_table();
  for (const auto& v : initial) {
    encode(v.data(), words_scratch_.data());
    initial_.push_back(intern(words_scratch_.data()));
  }
  choice_first_transition_.push_back(0);
  for (std::uint32_t s = 0; s < state_count_; ++s) explore_state(s);
  out.statistics.exploration_seconds = seconds_since(t1);

  const auto t2 = Clock::now();
  table_ = {};
  number_states();
  write_model(out);
  out.statistics.numbering_seconds = seconds_since(t2);

  const auto t3 = Clock::now();
  write_labels_rewards_valuations(out);
  out.statistics.labels_rewards_seconds = seconds_since(t3);

  for (std::size_t v = 0; v < layout_.size(); ++v) {
    const auto& var = d_.variables[v];
    out.variables.push_back(VariableInfo{var.name, layout_[v].boolean ? ValueType::kBool : ValueType::kInt, layout_[v].low, layout_[v].high,
                                         var.module < 0 ? std::string() : d_.modules[static_cast<std::size_t>(var.module)].name});
  }
  for (std::size_t c = 0; c < d_.constants.size(); ++c) out.constants.emplace(d_.constants[c].name, constants_[c]);
  auto& st = out.statistics;
  st.states = out.model.state_count();
  st.choices = out.model.choice_count();
  st.transitions = out.model.transition_count();
  st.initial_states = out.model.label("init")->count();
  st.deadlocks = out.model.label("deadlock")->count();
  st.build_seconds = seconds_since(t0);
  (void)normalised_states_;
  return out;
}

}  // namespace

std::vector<Value> constant_values(const ModelDefinition& model, const ConstantValues& given) {
  std::vector<Value> values(model.constants.size());
  std::vector<bool> known(model.constants.size(), false);
  for (const std::uint32_t i : model.evaluation_order) {
    const auto& c = model.constants[i];
    Value v;
    if (c.value) {
      EvaluationError error;
      if (!evaluate(*c.value, values, {}, v, error)) {
        throw LanguageError(model.name, error.position.line, error.position.column, error.problem + " (in the definition of constant " + c.name + ")");
      }
    } else {
      const auto it = given.find(c.name);
      if (it == given.end()) {
        throw std::invalid_argument("constant " + c.name + " (" + std::string(type_name(c.type)) + ") of " + model.name +
                                    " has no value: give it with --const " + c.name + "=VALUE");
      }
      v = it->second;
      const bool ok = v.type == c.type || (c.type == ValueType::kDouble && v.type == ValueType::kInt);
      if (!ok) {
        throw std::invalid_argument("constant " + c.name + " of " + model.name + " is declared " + std::string(type_name(c.type)) + ", but is given " +
                                    v.to_string() + " (" + std::string(type_name(v.type)) + ")");
      }
    }
    values[i] = cast_to(v, c.type);
    known[i] = true;
  }
  return values;
}

BuiltModel build_model(const ModelDefinition& model, const ConstantValues& given, const BuildOptions& options) {
  Explorer explorer(model, constant_values(model, given), options);
  return explorer.run();
}

}  // namespace carepath::mdp::prism::detail
