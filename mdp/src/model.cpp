// Model accessors and ModelBuilder: validation of every distribution, CSR assembly, the backward graph.
#include <carepath/mdp/model.hpp>

#include "graph_internals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace carepath::mdp {

namespace {
// The builder's two distribution faults, worded once for the calls and for fill()'s whole-array check.
std::string probability_fault(double probability, StateIndex target) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "probability %.17g to state %u is outside (0, 1]", probability, target);
  return buffer;
}
std::string sum_fault(double sum, double tolerance) {
  char buffer[112];
  std::snprintf(buffer, sizeof buffer, "probabilities sum to %.17g, not 1 (tolerance %g)", sum, tolerance);
  return buffer;
}
}  // namespace

std::string_view model_type_name(ModelType type) noexcept {
  switch (type) {
    case ModelType::kDtmc:
      return "dtmc";
    case ModelType::kCtmc:
      return "ctmc";
    case ModelType::kMdp:
      return "mdp";
    case ModelType::kLts:
      return "lts";
  }
  return "mdp";
}

void Model::set_rates(std::vector<double> rates, std::vector<double> exit_rates) {
  if (rates.size() != transition_count() || exit_rates.size() != state_count()) {
    throw ModelError("CTMC rates: " + std::to_string(rates.size()) + " rates for " +
                     std::to_string(transition_count()) + " transitions, " + std::to_string(exit_rates.size()) +
                     " exit rates for " + std::to_string(state_count()) + " states");
  }
  rates_ = std::move(rates);
  exit_rates_ = std::move(exit_rates);
  set_type(ModelType::kCtmc);
}

void Model::set_transition_actions(std::vector<std::string> table, std::vector<std::uint32_t> ids) {
  if (ids.size() != transition_count()) {
    throw ModelError("transition actions: " + std::to_string(ids.size()) + " for " +
                     std::to_string(transition_count()) + " transitions");
  }
  if (table.empty() || !table.front().empty())
    throw ModelError("transition actions: entry 0 of the action table must be \"\"");
  for (const std::uint32_t id : ids) {
    if (id >= table.size())
      throw ModelError("transition actions: id " + std::to_string(id) + " outside the table of " +
                       std::to_string(table.size()));
  }
  if (!action_ids_.empty() && table.size() < action_table_.size()) {
    throw ModelError("transition actions: the table must extend the choices' action table");
  }
  action_table_ = std::move(table);
  transition_action_ids_ = std::move(ids);
}

const BitSet* Model::label(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < label_names_.size(); ++i) {
    if (label_names_[i] == name) return &labels_[i];
  }
  return nullptr;
}

const RewardStructure* Model::reward(std::string_view name) const noexcept {
  if (name.empty()) return rewards_.empty() ? nullptr : &rewards_.front();
  for (const auto& r : rewards_) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

void Model::set_initial_state(StateIndex s) {
  if (s >= state_count()) throw ModelError("initial state " + std::to_string(s) + " is out of range");
  initial_ = s;
}

void IntegerColumn::grow_and_push(std::int64_t value) {
  if (!fits(value, width_)) {
    unsigned width = width_;
    while (!fits(value, width)) width *= 2;
    IntegerColumn wider;
    wider.width_ = static_cast<std::uint8_t>(width);
    wider.bytes_.resize(std::max(bytes_.size() / width_, size_ + 1) * width);
    for (std::size_t i = 0; i < size_; ++i) wider.store(i, (*this)[i]);
    wider.size_ = size_;
    *this = std::move(wider);
  }
  const std::size_t need = (size_ + 1) * width_;
  if (need > bytes_.size()) bytes_.resize(std::max(need, std::max(bytes_.capacity(), 2 * bytes_.size())));
  store(size_++, value);
}

std::size_t StateValuations::variable_index(std::string_view name) const noexcept {
  for (std::size_t v = 0; v < variables.size(); ++v) {
    if (variables[v] == name) return v;
  }
  return kNoVariable;
}

void Model::set_state_valuations(StateValuations valuations) {
  const std::size_t width = valuations.variables.size();
  const bool sized = std::all_of(valuations.columns.begin(), valuations.columns.end(),
                                 [&](const IntegerColumn& c) { return c.size() == state_count(); });
  if (valuations.is_boolean.size() != width || valuations.columns.size() != width || !sized) {
    throw ModelError("state valuations: " + std::to_string(valuations.columns.size()) + " columns of values (" +
                     std::to_string(width) + " variables) do not each give the " + std::to_string(state_count()) +
                     " states a value");
  }
  valuations_ = std::move(valuations);
}

void Model::set_label(std::string name, BitSet states) {
  if (states.size() != state_count()) throw ModelError("label '" + name + "' has the wrong number of states");
  for (std::size_t i = 0; i < label_names_.size(); ++i) {
    if (label_names_[i] == name) {
      labels_[i] = std::move(states);
      return;
    }
  }
  label_names_.push_back(std::move(name));
  labels_.push_back(std::move(states));
}

void Model::add_reward(RewardStructure reward) {
  if (reward.choice_reward.size() != choice_count()) {
    throw ModelError("reward structure '" + reward.name + "' has " + std::to_string(reward.choice_reward.size()) +
                     " entries for " + std::to_string(choice_count()) + " choices");
  }
  for (auto& r : rewards_) {
    if (r.name == reward.name) {
      r = std::move(reward);
      return;
    }
  }
  rewards_.push_back(std::move(reward));
}

void ModelBuilder::set_choice_actions(std::vector<std::string> table, std::vector<std::uint32_t> ids) {
  action_table_ = std::move(table);
  action_ids_ = std::move(ids);
  any_action_ = true;
}

void ModelBuilder::reserve(std::size_t states, std::size_t choices, std::size_t transitions) {
  group_start_.reserve(states);
  row_start_.reserve(choices);
  columns_.reserve(transitions);
  values_.reserve(transitions);
}

void ModelBuilder::clear() noexcept {
  group_start_.clear();
  row_start_.clear();
  columns_.clear();
  values_.clear();
  action_ids_.clear();
  action_table_.clear();
  action_index_.clear();
  any_action_ = false;
  choice_open_ = false;
  filled_ = false;
  initial_ = 0;
}

ModelBuilder::Arrays ModelBuilder::fill(std::size_t states, std::size_t choices, std::size_t transitions) {
  clear();
  filled_ = true;
  // One more each for the closing entries finish_into appends (no reallocation there).
  group_start_.reserve(states + 1);
  row_start_.reserve(choices + 1);
  group_start_.resize(states);
  row_start_.resize(choices);
  columns_.resize(transitions);
  values_.resize(transitions);
  return Arrays{group_start_, row_start_, columns_, values_};
}

bool ModelBuilder::filled_arrays_valid() const noexcept {
  // Branch-free accumulation of every condition check_filled names; the offsets first, since the sums
  // read through them.
  const std::size_t states = group_start_.size() - 1;  // the closing entries are appended
  const std::size_t choices = row_start_.size() - 1;
  const std::uint32_t* gs = group_start_.data();
  const std::uint32_t* rs = row_start_.data();
  const StateIndex* cols = columns_.data();
  const double* vals = values_.data();
  bool bad = gs[0] != 0 || rs[0] != 0;  // (the closing entries are the counts themselves)
  for (std::size_t s = 0; s < states; ++s) bad |= gs[s + 1] <= gs[s];
  for (std::size_t c = 0; c < choices; ++c) bad |= rs[c + 1] <= rs[c];
  if (bad) return false;
  const auto state_count = static_cast<StateIndex>(states);
  // One pass over the choices: each one's sum, and the smallest and largest probability and the largest
  // target seen (min/max without branches; a NaN slips through them but not through its choice's sum).
  double smallest = 1.0, largest = 0.0;
  StateIndex last_target = 0;
  for (std::size_t c = 0; c < choices; ++c) {
    double sum = 0.0;
    for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
      const double p = vals[j];
      sum += p;
      smallest = p < smallest ? p : smallest;
      largest = p > largest ? p : largest;
      last_target = cols[j] > last_target ? cols[j] : last_target;
    }
    bad |= !(std::abs(sum - 1.0) <= sum_tolerance_);
  }
  bad |= !(smallest > 0.0) || !(largest <= 1.0) || last_target >= state_count;
  return !bad;
}

void ModelBuilder::check_filled() const {
  if (filled_arrays_valid()) return;
  // Something is wrong: find the first entry at fault, in state order, and name it.
  const std::size_t states = group_start_.size() - 1;
  const std::size_t choices = row_start_.size() - 1;
  const std::size_t transitions = columns_.size();
  if (group_start_[0] != 0) throw ModelError("group_start[0] is " + std::to_string(group_start_[0]) + ", not 0");
  if (row_start_[0] != 0) throw ModelError("row_start[0] is " + std::to_string(row_start_[0]) + ", not 0");
  for (std::size_t s = 0; s < states; ++s) {
    const std::uint32_t c_begin = group_start_[s], c_end = group_start_[s + 1];
    if (c_end <= c_begin || c_end > choices) {
      if (c_end == c_begin) reject(static_cast<StateIndex>(s), 0, "state has no choices");
      throw ModelError("state " + std::to_string(s) + ": choices [" + std::to_string(c_begin) + ", " +
                       std::to_string(c_end) + ") are not an ascending range within " + std::to_string(choices) +
                       " choices");
    }
    for (std::uint32_t c = c_begin; c < c_end; ++c) {
      const std::uint32_t j_begin = row_start_[c], j_end = row_start_[c + 1];
      if (j_end <= j_begin || j_end > transitions) [[unlikely]] {
        if (j_end == j_begin) reject(static_cast<StateIndex>(s), c - c_begin, "choice has no transitions");
        reject(static_cast<StateIndex>(s), c - c_begin,
               "transitions [" + std::to_string(j_begin) + ", " + std::to_string(j_end) +
                   ") are not an ascending range within " + std::to_string(transitions) + " transitions");
      }
      double sum = 0.0;
      for (std::uint32_t j = j_begin; j < j_end; ++j) {
        const double p = values_[j];
        if (!(p > 0.0 && p <= 1.0)) [[unlikely]] {
          reject(static_cast<StateIndex>(s), c - c_begin, probability_fault(p, columns_[j]));
        }
        if (columns_[j] >= states) [[unlikely]] {
          reject(static_cast<StateIndex>(s), c - c_begin,
                 "target state " + std::to_string(columns_[j]) + " is out of range (" + std::to_string(states) +
                     " states)");
        }
        sum += p;
      }
      if (!(std::abs(sum - 1.0) <= sum_tolerance_)) [[unlikely]] {
        reject(static_cast<StateIndex>(s), c - c_begin, sum_fault(sum, sum_tolerance_));
      }
    }
  }
  // (Unreachable: the search above looks at every entry the fast pass does.)
  throw ModelError("the filled arrays are inconsistent");
}

void ModelBuilder::reject(StateIndex s, std::size_t local_choice, const std::string& what) const {
  throw ModelError("state " + std::to_string(s) + ", choice " + std::to_string(local_choice) + ": " + what);
}

void ModelBuilder::reject_choice(double sum) const {
  const auto s = static_cast<StateIndex>(group_start_.size() - 1);
  const std::size_t local = row_start_.size() - 1 - group_start_.back();
  if (row_start_.back() == columns_.size()) reject(s, local, "choice has no transitions");
  reject(s, local, sum_fault(sum, sum_tolerance_));
}

void ModelBuilder::reject_transition(StateIndex target, double probability) const {
  if (!choice_open_) {
    throw ModelError("add_transition before add_choice of state " + std::to_string(group_start_.size() - 1));
  }
  reject(static_cast<StateIndex>(group_start_.size() - 1), row_start_.size() - 1 - group_start_.back(),
         probability_fault(probability, target));
}

void ModelBuilder::record_action(std::string_view action) {
  if (!any_action_) {
    any_action_ = true;
    action_table_.assign(1, std::string{});
    action_index_.clear();
    action_index_.emplace(std::string{}, 0);
    action_ids_.assign(row_start_.size() - 1, 0);  // the choices before the first named one
  }
  // One name per distinct action (a string per choice cost zeroconf's parse 1.5 million strings).
  auto [it, inserted] =
      action_index_.try_emplace(std::string{action}, static_cast<std::uint32_t>(action_table_.size()));
  if (inserted) action_table_.emplace_back(action);
  action_ids_.push_back(it->second);
}

void detail::build_backward_graph(const Model& m, bool choices, BackwardGraph& out,
                                  std::vector<std::uint32_t>& last_seen, std::vector<std::uint32_t>& cursor) {
  // Count distinct predecessors per target, prefix-sum, fill in source order (so each list ascends).
  constexpr StateIndex kNone = std::numeric_limits<StateIndex>::max();
  const std::size_t states = m.state_count();
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  out.start.assign(states + 1, 0);
  out.sources.resize(cols.size());  // upper bound; trimmed below without freeing
  std::vector<StateIndex>& last = last_seen;
  last.resize(states);
  auto for_each_edge = [&](auto&& f) {
    std::fill(last.begin(), last.end(), kNone);
    for (std::size_t s = 0; s < states; ++s) {
      for (std::uint32_t t = rs[gs[s]]; t < rs[gs[s + 1]]; ++t) {
        const StateIndex target = cols[t];
        if (last[target] != s) {
          last[target] = static_cast<StateIndex>(s);
          f(static_cast<StateIndex>(s), target);
        }
      }
    }
  };
  for_each_edge([&](StateIndex, StateIndex target) { ++out.start[target + 1]; });
  for (std::size_t i = 1; i <= states; ++i) out.start[i] += out.start[i - 1];
  cursor.assign(out.start.begin(), out.start.end() - 1);
  for_each_edge([&](StateIndex source, StateIndex target) { out.sources[cursor[target]++] = source; });
  out.sources.resize(out.start[states]);
  if (choices) build_backward_choices(m, out, last_seen, cursor);
}

void detail::build_backward_choices(const Model& m, BackwardGraph& out, std::vector<std::uint32_t>& last_seen,
                                    std::vector<std::uint32_t>& cursor) {
  // The same with choices as out.sources (a choice with two transitions into t counts once).
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const std::size_t states = m.state_count();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  std::vector<std::uint32_t>& last = last_seen;
  last.resize(states);
  const std::size_t choices = m.choice_count();
  out.choice_start.assign(states + 1, 0);
  out.choice_sources.resize(cols.size());
  out.choice_source_states.resize(cols.size());
  auto for_each_choice_edge = [&](auto&& f) {
    std::fill(last.begin(), last.end(), kNone);
    for (std::uint32_t c = 0; c < choices; ++c) {
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        const StateIndex target = cols[j];
        if (last[target] != c) {
          last[target] = c;
          f(c, target);
        }
      }
    }
  };
  for_each_choice_edge([&](std::uint32_t, StateIndex target) { ++out.choice_start[target + 1]; });
  for (std::size_t i = 1; i <= states; ++i) out.choice_start[i] += out.choice_start[i - 1];
  cursor.assign(out.choice_start.begin(), out.choice_start.end() - 1);
  for_each_choice_edge([&](std::uint32_t c, StateIndex target) {
    const std::uint32_t at = cursor[target]++;
    out.choice_sources[at] = c;
    out.choice_source_states[at] = m.state_of_choice(c);
  });
  out.choice_sources.resize(out.choice_start[states]);
  out.choice_source_states.resize(out.choice_start[states]);
}

Model ModelBuilder::finish() {
  Model model;
  finish_into(model);
  return model;
}

void ModelBuilder::finish_into(Model& m) {
  if (group_start_.empty()) throw ModelError("the model has no states");
  close_choice();
  const std::size_t states = group_start_.size();
  if (filled_) {
    // Close the offsets first (within the capacity fill reserved), so that the checks see whole ranges.
    group_start_.push_back(static_cast<std::uint32_t>(row_start_.size()));
    row_start_.push_back(static_cast<std::uint32_t>(columns_.size()));
    try {
      check_filled();
      if (any_action_) {
        if (action_ids_.size() != row_start_.size() - 1 || action_table_.empty() || !action_table_.front().empty()) {
          throw ModelError("choice actions: " + std::to_string(action_ids_.size()) + " ids for " +
                           std::to_string(row_start_.size() - 1) + " choices (and entry 0 of the table must be \"\")");
        }
        for (const std::uint32_t id : action_ids_) {
          if (id >= action_table_.size())
            throw ModelError("choice actions: id " + std::to_string(id) + " outside the table");
        }
      }
    } catch (...) {
      group_start_.pop_back();  // the builder stays as the caller left it
      row_start_.pop_back();
      throw;
    }
  } else {
    if (group_start_.back() == row_start_.size()) {
      reject(static_cast<StateIndex>(group_start_.size() - 1), 0, "state has no choices");
    }
    // Targets in range: one scan; the offending state and choice are looked up only on error.
    for (std::size_t t = 0; t < columns_.size(); ++t) {
      if (columns_[t] < states) continue;
      const auto c = static_cast<std::uint32_t>(
          std::upper_bound(row_start_.begin(), row_start_.end(), static_cast<std::uint32_t>(t)) - row_start_.begin() -
          1);
      const auto st = static_cast<StateIndex>(std::upper_bound(group_start_.begin(), group_start_.end(), c) -
                                              group_start_.begin() - 1);
      reject(
          st, c - group_start_[st],
          "target state " + std::to_string(columns_[t]) + " is out of range (" + std::to_string(states) + " states)");
    }
    group_start_.push_back(static_cast<std::uint32_t>(row_start_.size()));
    row_start_.push_back(static_cast<std::uint32_t>(columns_.size()));
  }
  if (initial_ >= states) {
    group_start_.pop_back();
    row_start_.pop_back();
    throw ModelError("initial state " + std::to_string(initial_) + " is out of range");
  }
  // Move the arrays in; the model's old vectors come back to the builder to be reused.
  std::swap(m.group_start_, group_start_);
  std::swap(m.row_start_, row_start_);
  std::swap(m.columns_, columns_);
  std::swap(m.values_, values_);
  std::swap(m.action_ids_, action_ids_);
  std::swap(m.action_table_, action_table_);
  m.initial_ = initial_;
  m.transition_action_ids_.clear();
  m.rates_.clear();
  m.exit_rates_.clear();
  m.has_type_ = false;
  m.label_names_.clear();
  m.labels_.clear();
  m.rewards_.clear();
  m.valuations_.variables.clear();
  m.valuations_.is_boolean.clear();
  m.valuations_.columns.clear();

  const std::size_t choices = m.row_start_.size() - 1;
  m.choice_state_.resize(choices);
  for (std::size_t s = 0; s < states; ++s) {
    for (std::uint32_t c = m.group_start_[s]; c < m.group_start_[s + 1]; ++c)
      m.choice_state_[c] = static_cast<StateIndex>(s);
  }
  if (backward_graph_) {
    detail::build_backward_graph(m, true, m.backward_, backward_last_, backward_cursor_);
  } else {
    m.backward_.start.clear();
    m.backward_.sources.clear();
    m.backward_.choice_start.clear();
    m.backward_.choice_sources.clear();
    m.backward_.choice_source_states.clear();
  }
  clear();
}

}  // namespace carepath::mdp
