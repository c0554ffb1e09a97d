// The successors of one state, as PRISM's explicit engine computes them (see successors.hpp), plus the
// system ... endsystem composition (PRISM's symbolic semantics; its explicit engine lacks the construct).
#include "successors.hpp"

#include "expression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace carepath::mdp::prism::detail {
namespace {

bool doubles_close_relative(double a, double b) {
  // PRISM's PrismUtils.doublesAreCloseRel(a, b, 1e-12), used for distribution equality.
  if (std::isinf(a)) return std::isinf(b) && (a > 0) == (b > 0);
  if (std::isinf(b)) return false;
  if (b == 0.0) return a == 0.0;
  return std::abs((a - b) / a) < 1e-12;
}

struct SystemChoice {
  std::uint32_t action = 0;
  std::vector<std::uint32_t> commands;
};

// The choices of a system expression from its operands': a module's enabled commands; hiding makes actions
// unlabelled, renaming renames them; a parallel operator interleaves what it does not synchronise and
// multiplies what it does (|| on the actions both alphabets have, |[a,...]| on those listed, ||| on none).
void compose(const SystemExpr& s, const ModelDefinition& d, std::span<const CompiledCommand> commands,
             const std::vector<std::vector<std::uint32_t>>& enabled_by_module, std::vector<SystemChoice>& out,
             std::vector<std::uint32_t>& alphabet) {
  switch (s.kind) {
    case SystemExpr::Kind::kModule: {
      std::uint32_t m = 0;
      while (d.modules[m].name != s.name) ++m;
      alphabet = d.modules[m].alphabet;
      for (const std::uint32_t c : enabled_by_module[m]) out.push_back(SystemChoice{commands[c].action, {c}});
      return;
    }
    case SystemExpr::Kind::kHide:
    case SystemExpr::Kind::kRename: {
      std::vector<SystemChoice> inner;
      compose(s.operands[0], d, commands, enabled_by_module, inner, alphabet);
      auto map = [&](std::uint32_t a) -> std::uint32_t {
        if (a == 0) return 0;
        const std::string& name = d.actions[a - 1];
        if (s.kind == SystemExpr::Kind::kHide)
          return std::find(s.actions.begin(), s.actions.end(), name) != s.actions.end() ? 0 : a;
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
    default:
      break;
  }
  std::vector<SystemChoice> left;
  std::vector<std::uint32_t> left_alphabet;
  compose(s.operands[0], d, commands, enabled_by_module, left, left_alphabet);
  for (std::size_t i = 1; i < s.operands.size(); ++i) {
    std::vector<SystemChoice> right;
    std::vector<std::uint32_t> right_alphabet;
    compose(s.operands[i], d, commands, enabled_by_module, right, right_alphabet);
    std::vector<std::uint32_t> sync;
    if (s.kind == SystemExpr::Kind::kFullParallel) {
      std::set_intersection(left_alphabet.begin(), left_alphabet.end(), right_alphabet.begin(), right_alphabet.end(),
                            std::back_inserter(sync));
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
    std::set_union(left_alphabet.begin(), left_alphabet.end(), right_alphabet.begin(), right_alphabet.end(),
                   std::back_inserter(merged));
    left = std::move(result);
    left_alphabet = std::move(merged);
  }
  out.insert(out.end(), left.begin(), left.end());
  alphabet = std::move(left_alphabet);
}

}  // namespace

void SuccessorBuffer::clear() noexcept {
  choice_count.clear();
  deadlock.clear();
  transition_count.clear();
  choice_action.clear();
  target.clear();
  value.clear();
  transition_action.clear();
  pending_words = 0;
  normalised_states = 0;
}

SuccessorGenerator::SuccessorGenerator(const CompiledModel& model, const StateStore& states)
    : model_(model), states_(states), words_(states.words()) {
  values_.assign(model.codec.variables(), 0);
  words_scratch_.assign(words_, 0);
  stamp_.assign(model.commands.size(), 0);
  outcome_start_.assign(model.commands.size(), 0);
  outcome_count_.assign(model.commands.size(), 0);
}

std::uint32_t SuccessorGenerator::push_pending(const std::uint64_t* words, SuccessorBuffer& out) const {
  if (out.pending_words + words_ > out.pending.size())
    out.pending.resize(std::max<std::size_t>(1024, out.pending.size() * 2));
  std::uint64_t* at = out.pending.data() + out.pending_words;
  for (std::uint32_t w = 0; w < words_; ++w) at[w] = words[w];
  const auto index = static_cast<std::uint32_t>(out.pending_words / words_);
  out.pending_words += words_;
  return index;
}

bool SuccessorGenerator::pending_equals(const SuccessorBuffer& out, std::uint32_t pending,
                                        const std::uint64_t* words) const noexcept {
  const std::uint64_t* p = out.pending.data() + static_cast<std::size_t>(pending) * words_;
  for (std::uint32_t w = 0; w < words_; ++w) {
    if (p[w] != words[w]) return false;
  }
  return true;
}

bool SuccessorGenerator::pending_less(const SuccessorBuffer& out, std::uint32_t a, std::uint32_t b) const noexcept {
  const std::uint64_t* x = out.pending.data() + static_cast<std::size_t>(a) * words_;
  const std::uint64_t* y = out.pending.data() + static_cast<std::size_t>(b) * words_;
  for (std::uint32_t w = 0; w < words_; ++w) {
    if (x[w] != y[w]) return x[w] < y[w];
  }
  return false;
}

// Below this many outcomes a linear scan merges them faster than a hash index.
constexpr std::size_t kLinearMerge = 24;

std::uint64_t SuccessorGenerator::hash_words(const std::uint64_t* words, std::uint32_t action) const noexcept {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ action;
  for (std::uint32_t w = 0; w < words_; ++w) {
    h ^= words[w];
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  return h;
}

void SuccessorGenerator::reset_merge_index(std::size_t expected) {
  merge_indexed_ = expected > kLinearMerge;
  if (!merge_indexed_) return;
  std::size_t size = 64;
  while (size < 2 * expected) size *= 2;
  merge_slots_.assign(size, 0u);
  merge_mask_ = size - 1;
}

std::size_t SuccessorGenerator::find_merge(const SuccessorBuffer& out, std::size_t first, const std::uint64_t* words,
                                           std::uint32_t action, bool check_action) const noexcept {
  if (!merge_indexed_) {
    for (std::size_t j = first; j < out.target.size(); ++j) {
      if ((!check_action || out.transition_action[j] == action) && pending_equals(out, out.target[j], words)) return j;
    }
    return SIZE_MAX;
  }
  for (std::size_t slot = hash_words(words, check_action ? action : 0) & merge_mask_;;
       slot = (slot + 1) & merge_mask_) {
    const std::uint32_t entry = merge_slots_[slot];
    if (entry == 0) return SIZE_MAX;
    const std::size_t j = first + entry - 1;
    if ((!check_action || out.transition_action[j] == action) && pending_equals(out, out.target[j], words)) return j;
  }
}

void SuccessorGenerator::add_merge(const SuccessorBuffer& out, std::size_t first, std::size_t index) {
  if (!merge_indexed_) return;
  const std::uint64_t* words = out.pending.data() + static_cast<std::size_t>(out.target[index]) * words_;
  const bool chain = model_.is_chain();
  std::size_t slot = hash_words(words, chain ? out.transition_action[index] : 0) & merge_mask_;
  while (merge_slots_[slot] != 0) slot = (slot + 1) & merge_mask_;
  merge_slots_[slot] = static_cast<std::uint32_t>(index - first + 1);
}

void SuccessorGenerator::collect_enabled() {
  enabled_.clear();
  const std::int32_t* state = values_.data();
  for (const CompiledModule& module : model_.modules) {
    if (module.v1 < 0) {
      for (const std::uint32_t c : module.commands) {
        const CompiledCommand& command = model_.commands[c];
        bool enabled = false;
        if (!command.guard.boolean(state, enabled)) model_.function_fault(command.guard, "the guard", &command, state);
        if (enabled) enabled_.push_back(Enabled{model_.summary[c].action, model_.summary[c].module, c});
      }
      continue;
    }
    std::uint64_t key = static_cast<std::uint64_t>(state[module.v1] - module.low1) * module.size2;
    if (module.v2 >= 0) key += static_cast<std::uint64_t>(state[module.v2] - module.low2);
    for (std::uint32_t i = module.entry_start[key]; i < module.entry_start[key + 1]; ++i) {
      const DispatchEntry& entry = module.entries[i];
      if (entry.residual >= 0) {
        bool enabled = false;
        const StateFunction& residual = model_.residuals[static_cast<std::size_t>(entry.residual)];
        if (!residual.boolean(state, enabled))
          model_.function_fault(residual, "the guard", &model_.commands[entry.command], state);
        if (!enabled) continue;
      }
      const CompiledModel::CommandSummary& command = model_.summary[entry.command];
      enabled_.push_back(Enabled{command.action, command.module, entry.command});
    }
  }
  // Grouped by action (unlabelled first), each group in module then command order: a stable insertion sort
  // of a short list, usually sorted already.
  for (std::size_t i = 1; i < enabled_.size(); ++i) {
    if (enabled_[i - 1].action <= enabled_[i].action) continue;
    const Enabled e = enabled_[i];
    std::size_t j = i;
    while (j > 0 && enabled_[j - 1].action > e.action) {
      enabled_[j] = enabled_[j - 1];
      --j;
    }
    enabled_[j] = e;
  }
}

void SuccessorGenerator::evaluate_outcomes(std::uint32_t c) {
  const std::int32_t* state = values_.data();
  if (model_.summary[c].is_static) {
    if (model_.summary[c].static_faulty)
      model_.fail_in_state(model_.commands[c], state, model_.commands[c].static_fault);
    return;
  }
  const CompiledCommand& command = model_.commands[c];
  if (stamp_[c] == stamp_value_) return;
  stamp_[c] = stamp_value_;
  outcome_start_[c] = static_cast<std::uint32_t>(outcomes_.size());
  double sum = 0.0;
  const bool rates = model_.type == ModelType::kCtmc;
  auto out_of_range = [&](std::uint32_t variable, const Expression& value, std::int64_t v) {
    const Layout& l = model_.codec.layout(variable);
    const std::string& name = model_.definition->variables[variable].name;
    model_.fail_in_state(command, state,
                         "the update " + name + "'=" + to_string(value) + " gives " +
                             (l.boolean ? (v != 0 ? std::string("true") : std::string("false")) : std::to_string(v)) +
                             ", outside the range [" + std::to_string(l.low) + ".." + std::to_string(l.high) + "] of " +
                             name);
  };
  for (const CompiledUpdate& u : command.updates) {
    double p = 1.0;
    if (u.has_probability) {
      if (!u.probability.real(state, p))
        model_.function_fault(u.probability, rates ? "a rate" : "a probability", &command, state);
      if (!std::isfinite(p))
        model_.fail_in_state(
            command, state,
            std::string(rates ? "rate " : "probability ") + Value::of_double(p).to_string() + " is not finite");
      if (p < 0.0)
        model_.fail_in_state(
            command, state,
            std::string(rates ? "rate " : "probability ") + Value::of_double(p).to_string() + " is negative");
    }
    if (p == 0.0) continue;
    sum += p;
    if (u.out_of_range >= 0) {
      const auto& a = u.source->assignments[static_cast<std::size_t>(u.out_of_range)];
      Expression folded = a.value;
      EvaluationError error;
      fold(folded, model_.constants, error);
      out_of_range(static_cast<std::uint32_t>(a.variable_index), folded, folded.value.integer);
    }
    Outcome o{p, &u, static_cast<std::uint32_t>(deltas_.size()), 0};
    for (const CompiledAssignment& a : u.dynamic) {
      std::int64_t v = 0;
      if (!a.value.integer(state, v))
        model_.function_fault(a.value, "the update of " + model_.definition->variables[a.variable].name, &command,
                              state);
      const Layout& l = model_.codec.layout(a.variable);
      if (v < l.low || v > l.high) out_of_range(a.variable, a.value.expression(), v);
      deltas_.push_back(Delta{a.variable, static_cast<std::int32_t>(v)});
    }
    o.delta_count = static_cast<std::uint32_t>(deltas_.size()) - o.delta_start;
    outcomes_.push_back(o);
  }
  outcome_count_[c] = static_cast<std::uint32_t>(outcomes_.size()) - outcome_start_[c];
  if (outcome_count_[c] == 0) {
    model_.fail_in_state(command, state,
                         std::string(rates ? "the rates" : "the probabilities") +
                             (command.updates.size() > 1 ? " sum to zero" : " is zero"));
  }
  if (model_.type == ModelType::kDtmc || model_.type == ModelType::kMdp) {
    // PRISM's explicit engine: |(sum - 1) / sum| < 1e-12 (Evaluator.checkProbabilitySum).
    if (!(std::abs((sum - 1.0) / sum) < 1e-12)) {
      model_.fail_in_state(command, state, "the probabilities sum to " + Value::of_double(sum).to_string() + ", not 1");
    }
  }
}

void SuccessorGenerator::default_combinations() {
  combinations_.clear();
  parts_.clear();
  const std::size_t n = enabled_.size();
  std::size_t i = 0;
  // Unlabelled commands, module by module, command by command: a choice each.
  for (; i < n && enabled_[i].action == 0; ++i) {
    combinations_.push_back(Combination{0, static_cast<std::uint32_t>(parts_.size()), 1});
    parts_.push_back(enabled_[i].command);
  }
  // Each action, in order: a product over the modules that have it, if each has an enabled command. A
  // module's k commands multiply the choices so far, the earlier choices varying fastest.
  while (i < n) {
    const std::uint32_t a = enabled_[i].action;
    const std::size_t group_begin = i;
    std::size_t modules = 0;
    for (; i < n && enabled_[i].action == a; ++i) {
      if (i == group_begin || enabled_[i].module != enabled_[i - 1].module) ++modules;
    }
    const std::size_t group_end = i;
    if (modules < model_.modules_with_action[a].size()) continue;
    if (modules == group_end - group_begin) {  // one command per module (the usual case): one choice
      combinations_.push_back(
          Combination{a, static_cast<std::uint32_t>(parts_.size()), static_cast<std::uint32_t>(modules)});
      for (std::size_t k = group_begin; k < group_end; ++k) parts_.push_back(enabled_[k].command);
      continue;
    }
    const std::size_t first_combination = combinations_.size();
    std::size_t begin = group_begin;
    bool first_module = true;
    while (begin < group_end) {
      std::size_t end = begin + 1;
      while (end < group_end && enabled_[end].module == enabled_[begin].module) ++end;
      if (first_module) {
        for (std::size_t k = begin; k < end; ++k) {
          combinations_.push_back(Combination{a, static_cast<std::uint32_t>(parts_.size()), 1});
          parts_.push_back(enabled_[k].command);
        }
      } else {
        const std::size_t so_far = combinations_.size() - first_combination;
        previous_combinations_.assign(combinations_.begin() + static_cast<std::ptrdiff_t>(first_combination),
                                      combinations_.end());
        combinations_.resize(first_combination);
        for (std::size_t k = begin; k < end; ++k) {
          for (std::size_t l = 0; l < so_far; ++l) {
            const Combination& p = previous_combinations_[l];
            const Combination next{a, static_cast<std::uint32_t>(parts_.size()), p.count + 1};
            for (std::uint32_t x = 0; x < p.count; ++x) parts_.push_back(parts_[p.first + x]);
            parts_.push_back(enabled_[k].command);
            combinations_.push_back(next);
          }
        }
      }
      first_module = false;
      begin = end;
    }
  }
}

void SuccessorGenerator::system_combinations() {
  combinations_.clear();
  parts_.clear();
  const ModelDefinition& d = *model_.definition;
  std::vector<std::vector<std::uint32_t>> enabled_by_module(d.modules.size());
  for (const Enabled& e : enabled_) enabled_by_module[e.module].push_back(e.command);
  for (auto& list : enabled_by_module) std::sort(list.begin(), list.end());
  std::vector<SystemChoice> choices;
  std::vector<std::uint32_t> alphabet;
  compose(*d.system, d, model_.commands, enabled_by_module, choices, alphabet);
  // Unlabelled choices first, then by action, as the default composition orders them.
  std::stable_sort(choices.begin(), choices.end(),
                   [](const SystemChoice& x, const SystemChoice& y) { return x.action < y.action; });
  for (auto& ch : choices) {
    // The commands in module order, so that probabilities multiply as in the default composition.
    std::sort(ch.commands.begin(), ch.commands.end(),
              [&](std::uint32_t x, std::uint32_t y) { return model_.summary[x].module < model_.summary[y].module; });
    combinations_.push_back(Combination{ch.action, static_cast<std::uint32_t>(parts_.size()),
                                        static_cast<std::uint32_t>(ch.commands.size())});
    parts_.insert(parts_.end(), ch.commands.begin(), ch.commands.end());
  }
}

// The outcomes of one combination in PRISM's order (the first command's outcome varying fastest). Targets
// stay packed (pending); an MDP's equal targets within the choice merge, a chain's go to raw_ first.
void SuccessorGenerator::expand(const Combination& combination, SuccessorBuffer& out) {
  bases_.resize(combination.count);
  counts_.resize(combination.count);
  for (std::uint32_t i = 0; i < combination.count; ++i) evaluate_outcomes(parts_[combination.first + i]);
  std::uint64_t total = 1;
  for (std::uint32_t i = 0; i < combination.count; ++i) {
    const std::uint32_t c = parts_[combination.first + i];
    const CompiledModel::CommandSummary& command = model_.summary[c];
    bases_[i] = command.is_static ? command.static_outcomes : outcomes_.data() + outcome_start_[c];
    counts_[i] = command.is_static ? command.static_count : outcome_count_[c];
    total *= counts_[i];
  }
  digits_.assign(combination.count, 0);
  if (model_.type == ModelType::kMdp) reset_merge_index(total);
  const std::uint64_t* current = states_.state(current_);
  std::uint64_t* words = words_scratch_.data();
  const bool chain = model_.is_chain();
  const bool mdp = model_.type == ModelType::kMdp;
  const std::size_t choice_first = out.target.size();
  double sum = 0.0;
  for (std::uint64_t t = 0; t < total; ++t) {
    double p = 0.0;
    for (std::uint32_t w = 0; w < words_; ++w) words[w] = current[w];
    for (std::uint32_t i = 0; i < combination.count; ++i) {
      const Outcome& o = bases_[i][digits_[i]];
      p = i == 0 ? o.probability : p * o.probability;
      for (const WordPatch& patch : o.update->patches)
        words[patch.word] = (words[patch.word] & ~patch.clear) | patch.set;
      for (std::uint32_t k = 0; k < o.delta_count; ++k) {
        const Delta& delta = deltas_[o.delta_start + k];
        model_.codec.set(words, delta.variable, delta.value);
      }
    }
    for (std::uint32_t i = 0; i < combination.count; ++i) {  // the mixed-radix counter, first digit fastest
      if (++digits_[i] < counts_[i]) break;
      digits_[i] = 0;
    }
    sum += p;
    if (p == 0.0) continue;  // an underflowed product: PRISM drops zero probabilities
    if (chain) {
      raw_.push_back(RawTransition{push_pending(words, out), p, combination.action});
      continue;
    }
    if (mdp) {  // Distribution.add: probabilities to one target sum, in outcome order (not for an LTS)
      const std::size_t j = find_merge(out, choice_first, words, 0, false);
      if (j != SIZE_MAX) {
        out.value[j] += p;
        continue;
      }
    }
    out.target.push_back(push_pending(words, out));
    out.value.push_back(p);
    if (mdp) add_merge(out, choice_first, out.target.size() - 1);
  }
  choice_sums_.push_back(sum);
}

void SuccessorGenerator::finish_mdp_choice(std::uint32_t action, std::size_t first, SuccessorBuffer& out) {
  // Transitions sorted by their states' packed words, so that duplicate choices compare entry by entry.
  const std::size_t n = out.target.size() - first;
  for (std::size_t i = first + 1; i < out.target.size(); ++i) {
    const std::uint32_t t = out.target[i];
    const double v = out.value[i];
    std::size_t j = i;
    while (j > first && pending_less(out, t, out.target[j - 1])) {
      out.target[j] = out.target[j - 1];
      out.value[j] = out.value[j - 1];
      --j;
    }
    out.target[j] = t;
    out.value[j] = v;
  }
  // PRISM's explicit engine drops a choice equal to an earlier one of the state (same action, same
  // distribution within 1e-12 relative: MDPSimple.allowDupes = false).
  const std::size_t state_first_choice = out.choice_action.size() - (state_choices_.size() - 1);
  for (std::size_t k = 0; k + 1 < state_choices_.size(); ++k) {
    if (out.choice_action[state_first_choice + k] != action) continue;
    const std::size_t b = state_choices_[k], e = state_choices_[k + 1];
    if (e - b != n) continue;
    bool same = true;
    for (std::size_t x = 0; x < n && same; ++x) {
      same = pending_equals(out, out.target[b + x],
                            out.pending.data() + static_cast<std::size_t>(out.target[first + x]) * words_) &&
             doubles_close_relative(out.value[b + x], out.value[first + x]);
    }
    if (same) {
      out.target.resize(first);
      out.value.resize(first);
      return;
    }
  }
  out.choice_action.push_back(action);
  out.transition_count.push_back(static_cast<std::uint32_t>(n));
  state_choices_.push_back(static_cast<std::uint32_t>(out.target.size()));
}

void SuccessorGenerator::generate(std::uint32_t state, SuccessorBuffer& out) {
  current_ = state;
  if (++stamp_value_ == 0) {  // the stamps wrapped: start them again
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    stamp_value_ = 1;
  }
  model_.codec.decode(states_.state(state), values_.data());
  outcomes_.clear();
  deltas_.clear();
  choice_sums_.clear();
  collect_enabled();
  if (model_.definition->system)
    system_combinations();
  else
    default_combinations();

  const std::size_t choices_before = out.choice_action.size();
  if (model_.is_chain()) {
    raw_.clear();
    for (const Combination& c : combinations_) expand(c, out);
    const std::size_t first = out.target.size();
    if (raw_.empty()) {
      out.deadlock.push_back(1);
      out.target.push_back(push_pending(states_.state(state), out));
      out.value.push_back(1.0);
      out.transition_action.push_back(0);
    } else {
      out.deadlock.push_back(0);
      if (model_.type == ModelType::kDtmc) {
        // Updater: a DTMC's probabilities are scaled by 1 / (the sum over all its choices).
        double total = 0.0;
        for (const double c : choice_sums_) total += c;
        if (combinations_.size() > 1) ++out.normalised_states;
        const double factor = 1.0 / total;
        for (auto& t : raw_) t.value *= factor;
      }
      // DTMCSimple.addToProbability: one transition per (target, action), probabilities summed in order.
      reset_merge_index(raw_.size());
      for (const RawTransition& t : raw_) {
        if (t.value == 0.0) continue;
        const std::uint64_t* words = out.pending.data() + static_cast<std::size_t>(t.target) * words_;
        const std::size_t j = find_merge(out, first, words, t.action, true);
        if (j != SIZE_MAX) {
          out.value[j] += t.value;
        } else {
          out.target.push_back(t.target);
          out.value.push_back(t.value);
          out.transition_action.push_back(t.action);
          add_merge(out, first, out.target.size() - 1);
        }
      }
    }
    out.choice_action.push_back(0);
    out.transition_count.push_back(static_cast<std::uint32_t>(out.target.size() - first));
    out.choice_count.push_back(1);
    return;
  }
  state_choices_.assign(1, static_cast<std::uint32_t>(out.target.size()));
  for (const Combination& c : combinations_) {
    const std::size_t first = out.target.size();
    expand(c, out);
    if (model_.type == ModelType::kLts) {
      // An LTS choice per outcome (each command has exactly one update), no merging.
      for (std::size_t j = first; j < out.target.size(); ++j) {
        out.choice_action.push_back(c.action);
        out.transition_count.push_back(1);
      }
      continue;
    }
    finish_mdp_choice(c.action, first, out);
  }
  if (out.choice_action.size() == choices_before) {
    out.deadlock.push_back(1);
    out.target.push_back(push_pending(states_.state(state), out));
    out.value.push_back(1.0);
    out.choice_action.push_back(0);
    out.transition_count.push_back(1);
  } else {
    out.deadlock.push_back(0);
  }
  out.choice_count.push_back(static_cast<std::uint32_t>(out.choice_action.size() - choices_before));
}

}  // namespace carepath::mdp::prism::detail
