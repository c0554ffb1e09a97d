// Building a model: breadth-first exploration in batches (each batch's successors computed by the worker
// threads, its targets then interned in order with prefetching), PRISM's state numbering (ConstructModel's
// sortStates), the model's arrays in that order, and labels and rewards (ConstructRewards) over the states.
#include "explorer.hpp"

#include "compiled_model.hpp"
#include "expression.hpp"
#include "state_store.hpp"
#include "successors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>

namespace carepath::mdp::prism::detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The most states an init ... endinit block is tested on (PRISM enumerates every valuation, as here).
constexpr std::uint64_t kMaxInitCandidates = std::uint64_t{1} << 26;
// Products of synchronising commands: PRISM checks each command's sum to 1e-12 relative; the product of k
// of them can drift by about k times that.
constexpr double kBuilderSumTolerance = 1e-9;
// States per exploration batch, and the fewest worth splitting between threads.
constexpr std::uint32_t kBatch = 65536;
constexpr std::uint32_t kParallelBatch = 1024;
// States explored before the guards are indexed (for a model of a few states, the index costs more than
// the guards it saves).
constexpr std::uint32_t kIndexAfter = 2048;

unsigned thread_count(const BuildOptions& options) {
  if (options.threads != 0) return options.threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : hw;
}

// Runs f(part, begin, end) on `parts` consecutive slices of [begin, end) (part 0 on the calling thread), each
// slice start a multiple of `align`. Rethrows the exception of the lowest slice that threw, so that the
// error reported is the one a single thread would have met first.
template <typename F>
void parallel_slices(unsigned parts, std::uint64_t begin, std::uint64_t end, std::uint64_t align, F&& f) {
  if (parts <= 1 || end - begin < 2 * align) {
    f(0u, begin, end);
    return;
  }
  std::vector<std::uint64_t> bounds(parts + 1);
  for (unsigned p = 0; p <= parts; ++p) {
    std::uint64_t b = begin + (end - begin) * p / parts;
    if (p != 0 && p != parts) b = begin + (b - begin) / align * align;
    bounds[p] = p == parts ? end : b;
  }
  std::vector<std::exception_ptr> errors(parts);
  std::vector<std::thread> threads;
  threads.reserve(parts - 1);
  for (unsigned p = 1; p < parts; ++p) {
    threads.emplace_back([&, p] {
      try {
        f(p, bounds[p], bounds[p + 1]);
      } catch (...) {
        errors[p] = std::current_exception();
      }
    });
  }
  try {
    f(0u, bounds[0], bounds[1]);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

class Builder {
 public:
  Builder(const ModelDefinition& d, std::vector<Value> constants, const BuildOptions& options)
      : d_(d),
        options_(options),
        threads_(std::max(1u, thread_count(options))),
        model_(compile_model(d, std::move(constants))),
        store_(model_.codec.words(), options.max_states, d.name) {}

  BuiltModel run();

 private:
  std::vector<std::vector<std::int32_t>> initial_valuations() const;
  void explore();
  void append(const SuccessorBuffer& b);
  void write_model(BuiltModel& out) const;
  void prefetch_state(std::uint32_t s, std::uint32_t n, int stage) const;
  void write_labels_and_rewards(BuiltModel& out) const;
  struct RewardPlan {  // a reward structure's items, compiled
    std::vector<StateFunction> guards, values;
    std::vector<std::uint8_t> transition;
    std::vector<std::uint32_t> action;
    bool has_transition = false;
  };
  struct RewardScratch {  // one state's items: their values, whether their guards hold, the state reward
    std::vector<double> value;
    std::vector<std::uint8_t> holds;
    double state_reward = 0.0;
  };
  std::vector<RewardPlan> compile_reward_plans() const;
  void evaluate_items(const RewardPlan& plan, std::size_t r, const std::int32_t* state, bool fixed_deadlock,
                      RewardScratch& scratch) const;
  void reward_state(const Model& model, const RewardPlan& plan, const RewardScratch& scratch, std::uint32_t s,
                    RewardStructure& rew) const;

  const ModelDefinition& d_;
  BuildOptions options_;
  unsigned threads_;
  CompiledModel model_;
  StateStore store_;
  std::vector<std::uint32_t> initial_;

  // The explored model, in discovery order: state -> choices -> transitions.
  std::vector<std::uint32_t> state_first_choice_;
  std::vector<std::uint32_t> choice_first_transition_{0};
  std::vector<std::uint32_t> choice_action_;
  std::vector<std::uint32_t> target_;
  std::vector<double> value_;
  std::vector<std::uint32_t> transition_action_;  // DTMC/CTMC
  std::vector<std::uint8_t> deadlock_;
  std::uint64_t normalised_states_ = 0;

  std::vector<std::uint32_t> order_;  // final index -> discovery index
  std::vector<std::uint32_t> rank_;   // discovery index -> final index
};

std::vector<std::vector<std::int32_t>> Builder::initial_valuations() const {
  std::vector<std::vector<std::int32_t>> out;
  const StateCodec& codec = model_.codec;
  const std::size_t n = codec.variables();
  if (!d_.init) {
    std::vector<std::int32_t> v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& var = d_.variables[i];
      const Layout& l = codec.layout(i);
      if (var.init) {
        Value x;
        EvaluationError error;
        if (!evaluate(*var.init, model_.constants, {}, x, error)) model_.fail(error.position, error.problem);
        if (x.integer < l.low || x.integer > l.high) {
          model_.fail(var.init->position, "the initial value of " + var.name + " (" + std::to_string(x.integer) +
                                              ") is outside its range [" + std::to_string(l.low) + ".." +
                                              std::to_string(l.high) + "]");
        }
        v[i] = static_cast<std::int32_t>(x.integer);
      } else {
        v[i] = static_cast<std::int32_t>(l.low);
      }
    }
    out.push_back(std::move(v));
    return out;
  }
  // init ... endinit: every valuation of the variables, in PRISM's order (the last variable fastest).
  std::uint64_t candidates = 1;
  for (const auto& l : codec.layouts()) {
    const auto size = static_cast<std::uint64_t>(l.high - l.low) + 1;
    if (candidates > kMaxInitCandidates / size) {
      model_.fail(d_.init->position,
                  "init ... endinit over more than " + std::to_string(kMaxInitCandidates) +
                      " valuations of the variables (every one is tested, as PRISM does); narrow the ranges");
    }
    candidates *= size;
  }
  const StateFunction init = model_.compile(*d_.init, "the init ... endinit expression");
  std::vector<std::int32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::int32_t>(codec.layout(i).low);
  for (std::uint64_t k = 0; k < candidates; ++k) {
    bool holds = false;
    if (!init.boolean(v.data(), holds)) model_.function_fault(init, "init ... endinit", nullptr, v.data());
    if (holds) out.push_back(v);
    for (std::size_t i = n; i-- > 0;) {
      if (v[i] < codec.layout(i).high) {
        ++v[i];
        break;
      }
      v[i] = static_cast<std::int32_t>(codec.layout(i).low);
    }
  }
  if (out.empty()) model_.fail(d_.init->position, "no state satisfies the init ... endinit expression");
  return out;
}

// Appends one buffer's states to the model (in discovery order) and interns its targets, in order, each
// table slot prefetched a few lookups ahead.
void Builder::append(const SuccessorBuffer& b) {
  constexpr std::size_t kAhead = 8;
  const std::uint32_t words = store_.words();
  const std::size_t pending = b.pending_count(words);
  std::vector<std::uint64_t> keys(pending);
  std::vector<std::uint32_t> resolved(pending);
  for (std::size_t p = 0; p < pending; ++p) keys[p] = store_.key_of(b.pending.data() + p * words);
  for (std::size_t p = 0; p < pending; ++p) {
    if (p + kAhead < pending) store_.prefetch(keys[p + kAhead]);
    resolved[p] = store_.intern(b.pending.data() + p * words, keys[p]);
  }
  std::size_t choice = 0;
  for (std::size_t s = 0; s < b.choice_count.size(); ++s) {
    state_first_choice_.push_back(static_cast<std::uint32_t>(choice_action_.size()));
    deadlock_.push_back(b.deadlock[s]);
    for (std::uint32_t k = 0; k < b.choice_count[s]; ++k, ++choice) {
      choice_action_.push_back(b.choice_action[choice]);
      choice_first_transition_.push_back(choice_first_transition_.back() + b.transition_count[choice]);
    }
  }
  for (std::size_t j = 0; j < b.target.size(); ++j) target_.push_back(resolved[b.target[j]]);
  value_.insert(value_.end(), b.value.begin(), b.value.end());
  transition_action_.insert(transition_action_.end(), b.transition_action.begin(), b.transition_action.end());
  normalised_states_ += b.normalised_states;
}

void Builder::explore() {
  std::vector<SuccessorGenerator> generators;
  std::vector<SuccessorBuffer> buffers(threads_);
  for (unsigned t = 0; t < threads_; ++t) generators.emplace_back(model_, store_);
  for (std::uint32_t s = 0; s < store_.size();) {
    if (!model_.guards_indexed && store_.size() > kIndexAfter) index_guards(model_);
    const auto end = static_cast<std::uint32_t>(
        std::min<std::uint64_t>(store_.size(), std::uint64_t{s} + (model_.guards_indexed ? kBatch : kIndexAfter)));
    const unsigned parts = end - s >= kParallelBatch ? threads_ : 1;
    for (unsigned p = 0; p < parts; ++p) buffers[p].clear();
    parallel_slices(parts, s, end, 1, [&](unsigned part, std::uint64_t b, std::uint64_t e) {
      for (std::uint64_t i = b; i < e; ++i) generators[part].generate(static_cast<std::uint32_t>(i), buffers[part]);
    });
    for (unsigned p = 0; p < parts; ++p) append(buffers[p]);
    s = end;
  }
}

// States come in PRISM's order, so the discovery-order arrays are read at random: each is fetched a few
// states ahead (stage 0 the state's first choice, 1 its choices' first transitions, 2 their targets, 3 the
// targets' ranks).
void Builder::prefetch_state(std::uint32_t s, std::uint32_t n, int stage) const {
  if (s >= n) return;
  const std::uint32_t old = order_[s];
  if (stage == 0) {
    __builtin_prefetch(&state_first_choice_[old]);
    return;
  }
  const std::uint32_t c = state_first_choice_[old];
  if (stage == 1) {
    __builtin_prefetch(&choice_first_transition_[c]);
    __builtin_prefetch(&choice_action_[c]);
    return;
  }
  const std::uint32_t j = choice_first_transition_[c];
  if (stage == 2) {
    __builtin_prefetch(&target_[j]);
    __builtin_prefetch(&value_[j]);
    return;
  }
  __builtin_prefetch(&rank_[target_[j]]);
}

namespace {

// A choice's transitions [first, end) sorted by target (then action, for chains): an insertion sort, choices
// are short.
template <class ActionString>
void sort_transitions(ModelBuilder::Arrays& a, std::uint32_t first, std::uint32_t end, bool chain,
                      std::vector<std::uint32_t>& transition_ids, const ActionString& action_string) {
  for (std::uint32_t i = first + 1; i < end; ++i) {
    const StateIndex t = a.columns[i];
    const double v = a.values[i];
    const std::uint32_t act = chain ? transition_ids[i] : 0;
    std::uint32_t k = i;
    while (k > first && (a.columns[k - 1] > t || (chain && a.columns[k - 1] == t &&
                                                  action_string(transition_ids[k - 1]) > action_string(act)))) {
      a.columns[k] = a.columns[k - 1];
      a.values[k] = a.values[k - 1];
      if (chain) transition_ids[k] = transition_ids[k - 1];
      --k;
    }
    a.columns[k] = t;
    a.values[k] = v;
    if (chain) transition_ids[k] = act;
  }
}

// A CTMC choice's rates [first, end) into `rates`, its values made the embedded DTMC's (what untimed
// properties use, as in PRISM): rate / exit rate. Returns the exit rate.
double embed_rates(ModelBuilder::Arrays& a, std::uint32_t first, std::uint32_t end, std::vector<double>& rates) {
  double exit = 0.0;
  for (std::uint32_t i = first; i < end; ++i) exit += a.values[i];
  for (std::uint32_t i = first; i < end; ++i) {
    rates[i] = a.values[i];
    a.values[i] = a.values[i] / exit;
  }
  return exit;
}

}  // namespace

void Builder::write_model(BuiltModel& out) const {
  const auto n = static_cast<std::uint32_t>(order_.size());
  const std::size_t choices = choice_action_.size();
  const std::size_t transitions = target_.size();
  const bool chain = model_.is_chain();
  ModelBuilder builder;
  builder.set_sum_tolerance(kBuilderSumTolerance);
  // The solver builds the predecessor lists when a property needs them (as PRISM computes them while
  // model checking, not while constructing).
  builder.set_backward_graph(false);
  ModelBuilder::Arrays a = builder.fill(n, choices, transitions);
  std::vector<std::uint32_t> choice_ids(chain ? 0 : choices);
  std::vector<std::uint32_t> transition_ids(chain ? transitions : 0);
  std::vector<double> rates(model_.type == ModelType::kCtmc ? transitions : 0);
  std::vector<double> exit_rates(model_.type == ModelType::kCtmc ? n : 0);
  std::vector<std::string> table;
  table.emplace_back();
  for (const auto& name : d_.actions) table.push_back(name);
  // Java's Objects.toString(null) is "null": a DTMC's transitions to one target sort by action that way.
  auto action_string = [&](std::uint32_t id) -> std::string_view {
    return id == 0 ? std::string_view("null") : std::string_view(table[id]);
  };

  std::uint32_t c_out = 0, j_out = 0;
  constexpr std::uint32_t kAhead = 24;  // see prefetch_state
  for (std::uint32_t s = 0; s < n; ++s) {
    prefetch_state(s + kAhead, n, 0);
    prefetch_state(s + kAhead * 3 / 4, n, 1);
    prefetch_state(s + kAhead / 2, n, 2);
    prefetch_state(s + kAhead / 4, n, 3);
    const std::uint32_t old = order_[s];
    a.group_start[s] = c_out;
    const std::uint32_t c_begin = state_first_choice_[old];
    const std::uint32_t c_end = old + 1 < n ? state_first_choice_[old + 1] : static_cast<std::uint32_t>(choices);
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
      sort_transitions(a, first, j_out, chain, transition_ids, action_string);
      if (model_.type == ModelType::kCtmc) exit_rates[s] = embed_rates(a, first, j_out, rates);
      ++c_out;
    }
  }
  if (!chain) builder.set_choice_actions(table, std::move(choice_ids));
  std::uint32_t first_initial = std::numeric_limits<std::uint32_t>::max();
  for (const std::uint32_t i : initial_) first_initial = std::min(first_initial, rank_[i]);
  builder.set_initial_state(first_initial);
  builder.finish_into(out.model);
  out.model.set_type(model_.type);
  if (chain) out.model.set_transition_actions(std::move(table), std::move(transition_ids));
  if (model_.type == ModelType::kCtmc) out.model.set_rates(std::move(rates), std::move(exit_rates));
}

// Per state: each item's value where its guard holds (for the transition rewards), and their state reward.
void Builder::evaluate_items(const RewardPlan& plan, std::size_t r, const std::int32_t* state, bool fixed_deadlock,
                             RewardScratch& scratch) const {
  const std::size_t items = plan.guards.size();
  scratch.value.assign(items, 0.0);
  scratch.holds.assign(items, 0);
  scratch.state_reward = 0.0;
  for (std::size_t i = 0; i < items; ++i) {
    if (plan.transition[i] != 0 && fixed_deadlock) continue;  // no reward on a fixed deadlock's loop (ConstructRewards)
    bool holds = false;
    if (!plan.guards[i].boolean(state, holds)) model_.function_fault(plan.guards[i], "a reward guard", nullptr, state);
    if (!holds) continue;
    double v = 0.0;
    if (!plan.values[i].real(state, v)) model_.function_fault(plan.values[i], "a reward", nullptr, state);
    if (!std::isfinite(v)) {
      model_.fail(d_.rewards[r].items[i].position, "the reward " + to_string(plan.values[i].expression()) + " is " +
                                                       Value::of_double(v).to_string() + " (not finite) in state " +
                                                       model_.describe_state(state));
    }
    scratch.holds[i] = 1;
    scratch.value[i] = v;
    if (plan.transition[i] == 0) scratch.state_reward += v;
  }
}

// State s's rewards in one structure: its state reward, and per choice (or, for a chain, per transition)
// PRISM's sum of every item whose action is the choice's (or transition's) and whose guard holds.
void Builder::reward_state(const Model& model, const RewardPlan& plan, const RewardScratch& scratch, std::uint32_t s,
                           RewardStructure& rew) const {
  const auto gs = model.group_start();
  const auto rs = model.row_start();
  const bool chain = model_.is_chain();
  const bool ctmc = model_.type == ModelType::kCtmc;
  const double state_reward = scratch.state_reward;
  rew.state_reward[s] = state_reward;
  auto action_reward = [&](std::uint32_t action) {
    double sum = 0.0;
    for (std::size_t i = 0; i < plan.guards.size(); ++i) {
      if (plan.transition[i] != 0 && scratch.holds[i] != 0 && plan.action[i] == action) sum += scratch.value[i];
    }
    return sum;
  };
  const auto choice_actions = model.action_ids();
  const auto transition_actions = model.transition_action_ids();
  for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
    if (!chain) {
      const double t = plan.has_transition ? action_reward(choice_actions.empty() ? 0 : choice_actions[c]) : 0.0;
      rew.transition_reward[c] = t;
      rew.choice_reward[c] = state_reward + t;
      continue;
    }
    double expected = 0.0;
    for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
      const double t = plan.has_transition ? action_reward(transition_actions[j]) : 0.0;
      rew.transition_reward[j] = t;
      expected += (ctmc ? model.rates()[j] : model.values()[j]) * t;
    }
    // A CTMC's reward per visit of its embedded DTMC: (state rate reward + sum of rate * reward) / exit rate.
    rew.choice_reward[c] = ctmc ? (state_reward + expected) / model.exit_rates()[s] : state_reward + expected;
  }
}

// The reward structures' items, compiled.
std::vector<Builder::RewardPlan> Builder::compile_reward_plans() const {
  std::vector<RewardPlan> plans(d_.rewards.size());
  for (std::size_t r = 0; r < d_.rewards.size(); ++r) {
    const auto& def = d_.rewards[r];
    const std::string what = "reward structure " + (def.name.empty() ? std::to_string(r + 1) : "\"" + def.name + "\"");
    for (const auto& item : def.items) {
      plans[r].guards.push_back(model_.compile(item.guard, "a guard of", what));
      plans[r].values.push_back(model_.compile(item.value, "a reward of", what));
      plans[r].transition.push_back(item.transition ? 1 : 0);
      plans[r].action.push_back(item.action);
      plans[r].has_transition = plans[r].has_transition || item.transition;
    }
  }
  return plans;
}

void Builder::write_labels_and_rewards(BuiltModel& out) const {
  Model& model = out.model;
  const auto n = static_cast<std::uint32_t>(order_.size());
  BitSet init(n), deadlock(n);
  for (const std::uint32_t i : initial_) init.set(rank_[i]);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (deadlock_[i] != 0) deadlock.set(rank_[i]);
  }
  std::vector<StateFunction> labels;
  for (const auto& l : d_.labels) labels.push_back(model_.compile(l.expression, "label", l.name));
  std::vector<BitSet> label_sets(labels.size(), BitSet(n));
  const std::vector<RewardPlan> plans = compile_reward_plans();
  const bool chain = model_.is_chain();
  std::vector<RewardStructure> rewards(d_.rewards.size());
  for (std::size_t r = 0; r < rewards.size(); ++r) {
    rewards[r].name = d_.rewards[r].name;
    rewards[r].state_reward.assign(n, 0.0);
    rewards[r].transition_reward.assign(chain ? model.transition_count() : model.choice_count(), 0.0);
    rewards[r].choice_reward.assign(model.choice_count(), 0.0);
  }
  // Slices of states on 64-state boundaries, so that threads never share a label's bit word.
  parallel_slices(threads_, 0, n, 64, [&](unsigned, std::uint64_t begin, std::uint64_t end) {
    std::vector<std::int32_t> state(model_.codec.variables());
    RewardScratch scratch;
    for (auto s = static_cast<std::uint32_t>(begin); s < end; ++s) {
      model_.codec.decode(store_.state(order_[s]), state.data());
      for (std::size_t l = 0; l < labels.size(); ++l) {
        bool holds = false;
        if (!labels[l].boolean(state.data(), holds))
          model_.function_fault(labels[l], "label \"" + d_.labels[l].name + "\"", nullptr, state.data());
        if (holds) label_sets[l].set(s);
      }
      for (std::size_t r = 0; r < plans.size(); ++r) {
        evaluate_items(plans[r], r, state.data(), deadlock.test(s), scratch);
        reward_state(model, plans[r], scratch, s, rewards[r]);
      }
    }
  });
  model.set_label("init", std::move(init));
  model.set_label("deadlock", std::move(deadlock));
  for (std::size_t l = 0; l < labels.size(); ++l) model.set_label(d_.labels[l].name, std::move(label_sets[l]));
  for (auto& r : rewards) model.add_reward(std::move(r));
}

BuiltModel Builder::run() {
  const auto t0 = Clock::now();
  BuiltModel out;
  out.type = d_.type;
  const auto initial = initial_valuations();
  out.statistics.constants_seconds = seconds_since(t0);

  const auto t1 = Clock::now();
  std::vector<std::uint64_t> words(store_.words());
  for (const auto& v : initial) {
    model_.codec.encode(v.data(), words.data());
    initial_.push_back(store_.intern(words.data()));
  }
  explore();
  store_.release_table();
  out.statistics.exploration_seconds = seconds_since(t1);

  const auto t2 = Clock::now();
  order_ = store_.sorted_order(model_.codec.used_bits());
  rank_.resize(order_.size());
  for (std::uint32_t i = 0; i < order_.size(); ++i) rank_[order_[i]] = i;
  write_model(out);
  out.statistics.numbering_seconds = seconds_since(t2);

  const auto t3 = Clock::now();
  write_labels_and_rewards(out);
  std::vector<StateSpace::Field> fields;
  for (const Layout& l : model_.codec.layouts()) fields.push_back(StateSpace::Field{l.word, l.shift, l.mask, l.low});
  out.states = StateSpace(std::move(fields), store_.words(), store_.permuted(order_));
  out.statistics.labels_rewards_seconds = seconds_since(t3);

  for (std::size_t v = 0; v < model_.codec.variables(); ++v) {
    const auto& var = d_.variables[v];
    const Layout& l = model_.codec.layout(v);
    out.variables.push_back(
        VariableInfo{var.name, l.boolean ? ValueType::kBool : ValueType::kInt, l.low, l.high,
                     var.module < 0 ? std::string() : d_.modules[static_cast<std::size_t>(var.module)].name});
  }
  for (std::size_t c = 0; c < d_.constants.size(); ++c)
    out.constants.emplace(d_.constants[c].name, model_.constants[c]);
  if (options_.state_valuations) out.model.set_state_valuations(state_valuations(out));
  auto& st = out.statistics;
  st.states = out.model.state_count();
  st.choices = out.model.choice_count();
  st.transitions = out.model.transition_count();
  st.initial_states = out.model.label("init")->count();
  st.deadlocks = out.model.label("deadlock")->count();
  st.build_seconds = seconds_since(t0);
  return out;
}

}  // namespace

std::vector<Value> constant_values(const ModelDefinition& model, const ConstantValues& given) {
  std::vector<Value> values(model.constants.size());
  for (const std::uint32_t i : model.evaluation_order) {
    const auto& c = model.constants[i];
    values[i] = constant_value(model.name, c.name, c.type, c.value ? &*c.value : nullptr, values, given);
  }
  return values;
}

BuiltModel build_model(const ModelDefinition& model, const ConstantValues& given, const BuildOptions& options) {
  Builder builder(model, constant_values(model, given), options);
  return builder.run();
}

}  // namespace carepath::mdp::prism::detail
