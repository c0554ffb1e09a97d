// Property expressions over every state (PRISM's explicit StateModelChecker, ProbModelChecker and
// NonProbModelChecker): model expressions state by state, labels as sets, P/R/S operators by the engine's
// analyses, filters, and the default filter over the initial states (ExpressionFilter.addDefaultFilterIfNeeded).
#include "checker.hpp"

#include <carepath/mdp/analysis.hpp>
#include <carepath/mdp/exact.hpp>
#include <carepath/mdp/graph.hpp>

#include "expression.hpp"
#include "state_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace carepath::mdp::prism::detail {
namespace {

// A step bound held as a double (after strictness) as a count: negative is none, and a bound past 2^64 is
// 2^64 - 1 (casting it was undefined behaviour: U>=3 with no upper bound computed 0 - 3 and cast it).
std::uint64_t step_count(double steps) {
  if (!(steps > 0.0)) return 0;
  if (steps >= 18446744073709551615.0) return ~std::uint64_t{0};
  return static_cast<std::uint64_t>(steps);
}

bool contains(const Expression& e, ExprKind kind) {
  if (e.kind == kind) return true;
  for (const auto& o : e.operands) {
    if (contains(o, kind)) return true;
  }
  return false;
}

Objective flipped(Objective o) {
  return o == Objective::kMaximize ? Objective::kMinimize : Objective::kMaximize;
}

BitSet complement(BitSet s) {
  s.flip();
  return s;
}

StateValues doubles(std::vector<double> v) {
  StateValues out;
  out.type = ValueType::kDouble;
  out.real = std::move(v);
  return out;
}

StateValues booleans(const BitSet& s) {
  StateValues out;
  out.type = ValueType::kBool;
  out.integer.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out.integer[i] = s.test(i) ? 1 : 0;
  return out;
}

bool compare(double value, Relation relation, double bound) {
  switch (relation) {
    case Relation::kLess:
      return value < bound;
    case Relation::kLessEqual:
      return value <= bound;
    case Relation::kGreater:
      return value > bound;
    case Relation::kGreaterEqual:
      return value >= bound;
    case Relation::kQuery:
      break;
  }
  return false;
}

// A state's reward rate: the state reward plus, per unit of time (CTMC) or per step (DTMC), its expected
// transition reward.
std::vector<double> rates_of(const BuiltModel& built, const RewardStructure& reward) {
  const Model& m = built.model;
  const std::size_t count = m.state_count();
  std::vector<double> rate(count, 0.0);
  if (built.type != ModelType::kCtmc) {
    for (StateIndex s = 0; s < count; ++s) rate[s] = reward.choice_reward[m.group_start()[s]];
    return rate;
  }
  const auto groups = m.group_start();
  const auto rows = m.row_start();
  for (StateIndex s = 0; s < count; ++s) {
    double r = reward.state_reward.empty() ? 0.0 : reward.state_reward[s];
    if (!reward.transition_reward.empty()) {
      for (std::uint32_t j = rows[groups[s]]; j < rows[groups[s + 1]]; ++j)
        r += m.rates()[j] * reward.transition_reward[j];
    }
    rate[s] = r;
  }
  return rate;
}

}  // namespace

Checker::Checker(const PropertyFile& file, const BuiltModel& built, std::vector<Value> constants,
                 const SolverOptions* options, Solver* solver, ModelAnalysis* analysis)
    : file_(file),
      built_(built),
      constants_(std::move(constants)),
      options_(options),
      solver_(solver),
      analysis_(analysis) {}

void Checker::reachability(const BitSet* avoid, const BitSet& target, Objective objective, const SolverOptions& options,
                           Result& r) {
  if (analysis_ != nullptr)
    solver_->reachability(*analysis_, avoid, target, objective, options, r);
  else
    solver_->reachability(built_.model, avoid, target, objective, options, r);
}

void Checker::total_reward(const RewardStructure& reward, const BitSet& target, Objective objective,
                           const SolverOptions& options, Result& r) {
  if (analysis_ != nullptr)
    solver_->total_reward(*analysis_, reward, target, objective, options, r);
  else
    solver_->total_reward(built_.model, reward, target, objective, options, r);
}

void Checker::fail(Position at, const std::string& problem) const {
  throw LanguageError(file_.name, at.line, at.column, problem);
}

void Checker::refuse(Position at, const std::string& problem) const {
  throw Unsupported(file_.name, at.line, at.column, problem);
}

Value Checker::constant(const Expression& e) {
  Value v;
  EvaluationError error;
  if (!evaluate(e, constants_, {}, v, error)) fail(error.position, error.problem);
  return v;
}

const BitSet& Checker::label(const Expression& e) {
  if (const BitSet* set = built_.model.label(e.name)) return *set;
  if (const auto it = file_labels_.find(e.name); it != file_labels_.end()) return *it->second;
  for (const auto& l : file_.labels) {
    if (l.name != e.name) continue;
    if (std::find(labels_in_progress_.begin(), labels_in_progress_.end(), l.name) != labels_in_progress_.end())
      fail(l.position, "label \"" + l.name + "\" is defined in terms of itself");
    labels_in_progress_.push_back(l.name);
    auto set = std::make_shared<BitSet>(states(l.expression));
    labels_in_progress_.pop_back();
    return *file_labels_.emplace(l.name, std::move(set)).first->second;
  }
  std::string known;
  for (const auto& name : built_.model.label_names()) known += (known.empty() ? "" : ", ") + ("\"" + name + "\"");
  for (const auto& l : file_.labels) known += (known.empty() ? "" : ", ") + ("\"" + l.name + "\"");
  fail(e.position,
       "unknown label \"" + e.name + "\" (there are " + (known.empty() ? std::string("none") : known) + ")");
}

const BitSet& Checker::initial_states() {
  Expression init;
  init.kind = ExprKind::kLabel;
  init.name = "init";
  return label(init);
}

void Checker::record(const StepsTaken& taken, MethodUsed method) {
  report_.iterations += taken.steps;
  report_.methods |= method;
  if (taken.status == SolveStatus::kConverged) return;
  report_.status = taken.status;
  report_.guarantee = weaker(report_.guarantee, Guarantee::kEstimate);
}

void Checker::record(const TransientResult& t) {
  report_.error_bound += t.error_bound;
  report_.iterations += t.iterations;
  report_.methods |= kUsedUniformisation;
  report_.guarantee = weaker(report_.guarantee, Guarantee::kEstimate);
  if (t.status != SolveStatus::kConverged) report_.status = t.status;
}

void Checker::record(const Result& r, bool top) {
  Guarantee g = r.guarantee;
  if (g == Guarantee::kSoundBounds && !top) g = Guarantee::kEstimate;  // bounds not carried through expressions
  report_.guarantee = weaker(report_.guarantee, g);
  if (r.status != SolveStatus::kConverged) report_.status = r.status;
  report_.iterations += r.iterations;
  report_.methods |= r.methods;
  if (top) report_.solve = r;
}

// -- model expressions ---------------------------------------------------------------------------------------

StateValues Checker::plain(const Expression& e) {
  const std::size_t n = built_.model.state_count();
  Expression folded;
  EvaluationError error;
  if (!folded_copy(e, constants_, folded, error)) fail(error.position, error.problem);
  StateValues out;
  out.type = e.type;
  if (e.type == ValueType::kDouble)
    out.real.assign(n, 0.0);
  else
    out.integer.assign(n, 0);
  if (folded.is_literal()) {
    const Value v = cast_to(folded.value, e.type);
    if (e.type == ValueType::kDouble)
      std::fill(out.real.begin(), out.real.end(), v.real);
    else
      std::fill(out.integer.begin(), out.integer.end(), v.integer);
    return out;
  }
  std::vector<VariableRange> ranges;
  for (const auto& v : built_.variables) ranges.push_back(VariableRange{v.low, v.high});
  const StateFunction function(std::move(folded), ranges);
  std::vector<std::int32_t> state(built_.states.variables());
  for (std::size_t s = 0; s < n; ++s) {
    built_.states.values(s, state.data());
    bool ok = true;
    if (e.type == ValueType::kDouble) {
      ok = function.real(state.data(), out.real[s]);
    } else if (e.type == ValueType::kBool) {
      bool holds = false;
      ok = function.boolean(state.data(), holds);
      out.integer[s] = holds ? 1 : 0;
    } else {
      ok = function.integer(state.data(), out.integer[s]);
    }
    if (!ok) {
      Value ignored;
      EvaluationError why;
      evaluate(function.expression(), {}, state, ignored, why);
      fail(why.position, why.problem + " in state " + std::to_string(s));
    }
  }
  return out;
}

// A node above labels or operators: its operands' values, combined state by state by the evaluator (so
// PRISM's arithmetic, division and overflow rules hold), on a copy of the node whose operands are literals.
StateValues Checker::elementwise(const Expression& e) {
  std::vector<StateValues> operands;
  operands.reserve(e.operands.size());
  for (const auto& o : e.operands) operands.push_back(values(o));
  Expression node = node_without_operands(e);
  for (const auto& o : e.operands) node.operands.push_back(Expression::literal(Value{}, o.position));
  const std::size_t n = built_.model.state_count();
  StateValues out;
  out.type = e.type;
  if (e.type == ValueType::kDouble)
    out.real.resize(n);
  else
    out.integer.resize(n);
  out.single = std::all_of(operands.begin(), operands.end(), [](const StateValues& v) { return v.single; });
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t k = 0; k < operands.size(); ++k) {
      node.operands[k].value = operands[k].at(s);
      node.operands[k].type = operands[k].type;
    }
    Value v;
    EvaluationError error;
    if (!evaluate(node, constants_, {}, v, error))
      fail(error.position, error.problem + " in state " + std::to_string(s));
    v = cast_to(v, e.type);
    if (e.type == ValueType::kDouble)
      out.real[s] = v.real;
    else
      out.integer[s] = v.integer;
  }
  return out;
}

StateValues Checker::values(const Expression& e) {
  if (e.kind == ExprKind::kOperator) return check_operator(e);
  if (e.kind == ExprKind::kLabel) return booleans(label(e));
  if (!contains(e, ExprKind::kOperator) && !contains(e, ExprKind::kLabel)) return plain(e);
  if (e.type == ValueType::kBool &&
      (e.kind == ExprKind::kAnd || e.kind == ExprKind::kOr || (e.kind == ExprKind::kUnary && e.op == Operator::kNot))) {
    StateValues v = booleans(states(e));
    return v;
  }
  return elementwise(e);
}

BitSet Checker::states(const Expression& e) {
  const std::size_t n = built_.model.state_count();
  if (e.kind == ExprKind::kLabel) return label(e);
  if (e.kind == ExprKind::kUnary && e.op == Operator::kNot) return complement(states(e.operands[0]));
  if (e.kind == ExprKind::kAnd || e.kind == ExprKind::kOr) {
    if (contains(e, ExprKind::kOperator) || contains(e, ExprKind::kLabel)) {
      BitSet s = states(e.operands[0]);
      for (std::size_t i = 1; i < e.operands.size(); ++i) {
        if (e.kind == ExprKind::kAnd)
          s &= states(e.operands[i]);
        else
          s |= states(e.operands[i]);
      }
      return s;
    }
  }
  const StateValues v = values(e);
  if (v.type != ValueType::kBool) fail(e.position, "expected a boolean state formula: " + to_string(e));
  BitSet out(n);
  for (std::size_t s = 0; s < n; ++s) {
    if (v.integer[s] != 0) out.set(s);
  }
  return out;
}

// -- operators -------------------------------------------------------------------------------------------------

Checker::Bounds Checker::bounds_of(const OperatorNode& n, const Expression& e) {
  Bounds b;
  const bool continuous = built_.type == ModelType::kCtmc;
  auto read = [&](OperandSlot slot, bool strict, bool upper, double& out) {
    const Expression& x = e.operands[static_cast<std::size_t>(slot)];
    const Value v = constant(x);
    double t = v.to_double();
    if (!continuous) {
      std::int64_t k = v.integer;
      if (strict) k += upper ? -1 : 1;
      t = static_cast<double>(k);
    }
    if (t < 0.0 || std::isnan(t))
      fail(x.position,
           "the time bound " + to_string(x) + " is negative" + (strict ? " (once strict: <k is <=k-1)" : ""));
    out = t;
  };
  if (n.lower != kNoOperand) {
    b.has_lower = true;
    read(n.lower, n.lower_strict, false, b.lower);
  }
  if (n.upper != kNoOperand) {
    b.has_upper = true;
    read(n.upper, n.upper_strict, true, b.upper);
  }
  return b;
}

std::vector<double> Checker::until(const BitSet* phi, const BitSet& psi, const Bounds& bounds, Objective objective,
                                   bool top) {
  const Model& m = built_.model;
  const std::size_t n = m.state_count();
  const bool continuous = built_.type == ModelType::kCtmc;
  const BitSet not_phi = phi != nullptr ? complement(*phi) : BitSet(n);
  const BitSet* avoid = phi != nullptr ? &not_phi : nullptr;
  Result r;
  auto unbounded = [&]() {
    reachability(avoid, psi, objective, *options_, r);
    record(r, top && !bounds.has_lower);
    return r.values;
  };
  if (!bounds.has_lower && !bounds.has_upper) return unbounded();
  if (bounds.has_lower && bounds.has_upper && bounds.upper < bounds.lower)
    throw std::invalid_argument("the time bound is an empty interval (its upper bound is below its lower bound)");
  std::vector<double> x;
  if (!continuous) {
    const std::uint64_t k2 = bounds.has_upper ? step_count(bounds.upper - (bounds.has_lower ? bounds.lower : 0.0)) : 0;
    if (!bounds.has_upper) {
      x = unbounded();
    } else if (!bounds.has_lower) {
      solver_->bounded_reachability(m, avoid, psi, k2, objective, *options_, r);
      record(r, top);
      return r.values;
    } else {
      x.assign(n, 0.0);
      psi.for_each([&](std::size_t s) { x[s] = 1.0; });
      record(bounded_steps(m, x, k2, phi, &psi, objective, *options_), kUsedStepBounded);
    }
    record(bounded_steps(m, x, step_count(bounds.lower), phi, nullptr, objective, *options_), kUsedStepBounded);
    return x;
  }
  // CTMC: uniformisation.
  if (!bounds.has_upper) {
    x = unbounded();
  } else {
    const double t = bounds.upper - (bounds.has_lower ? bounds.lower : 0.0);
    BitSet absorbing = psi;
    absorbing |= not_phi;
    std::vector<double> start(n, 0.0);
    psi.for_each([&](std::size_t s) { start[s] = 1.0; });
    const TransientResult tr = ctmc_transient(m, std::move(start), t, &absorbing, *options_);
    record(tr);
    x = tr.values;
    if (!bounds.has_lower || bounds.lower == 0.0) return x;
  }
  if (bounds.lower == 0.0) return x;
  for (std::size_t s = 0; s < n; ++s) {
    if (phi != nullptr && !phi->test(s)) x[s] = 0.0;
  }
  const TransientResult tr =
      ctmc_transient(m, std::move(x), bounds.lower, phi != nullptr ? &not_phi : nullptr, *options_);
  record(tr);
  return tr.values;
}

std::vector<double> Checker::probabilities(const OperatorNode& n, const Expression& e, Objective objective, bool top) {
  const std::size_t count = built_.model.state_count();
  auto operand = [&](OperandSlot s) -> const Expression& { return e.operands[static_cast<std::size_t>(s)]; };
  const Bounds bounds = bounds_of(n, e);
  auto one_minus = [](std::vector<double> v) {
    for (double& x : v) x = 1.0 - x;
    return v;
  };
  switch (n.path) {
    case PathKind::kNone: {
      std::vector<double> v(count, 0.0);
      states(operand(n.right)).for_each([&](std::size_t s) { v[s] = 1.0; });
      return v;
    }
    case PathKind::kNext: {
      if (bounds.has_lower || bounds.has_upper)
        refuse(n.position, "time-bounded next (X with a bound) is outside what carepath checks");
      return next_probabilities(built_.model, states(operand(n.right)), objective);
    }
    case PathKind::kEventually:
      return until(nullptr, states(operand(n.right)), bounds, objective, top);
    case PathKind::kGlobally:
      report_.solve.reset();
      return one_minus(until(nullptr, complement(states(operand(n.right))), bounds, flipped(objective), false));
    case PathKind::kUntil: {
      const BitSet phi = states(operand(n.left));
      return until(&phi, states(operand(n.right)), bounds, objective, top);
    }
    case PathKind::kWeakUntil: {
      // a W b = !((!b) U (!a & !b))
      const BitSet a = states(operand(n.left));
      const BitSet b = states(operand(n.right));
      const BitSet not_b = complement(b);
      BitSet neither = complement(a);
      neither &= not_b;
      return one_minus(until(&not_b, neither, bounds, flipped(objective), false));
    }
    case PathKind::kRelease: {
      // a R b = !((!a) U (!b))
      const BitSet not_a = complement(states(operand(n.left)));
      return one_minus(until(&not_a, complement(states(operand(n.right))), bounds, flipped(objective), false));
    }
    default:
      break;
  }
  fail(n.position, "not a path formula of P");
}

// R[C]: total reward (see docs/semantics.md, "The property language").
std::vector<double> Checker::total_rewards(const RewardStructure& reward_structure, Objective objective, bool top) {
  const Model& m = built_.model;
  const std::size_t count = m.state_count();
  const bool nondeterministic = built_.type == ModelType::kMdp;
  const RewardStructure* reward = &reward_structure;
  auto reward_rates = [&]() { return rates_of(built_, *reward); };
  Result r;
  if (nondeterministic) {
    // Rmin: stopping in an end component that earns nothing costs nothing more: R[F Z], Z their union.
    // Rmax: infinite wherever an end component with a rewarding choice can be reached; elsewhere value
    // iteration from 0 (zero-reward end components may be left for more).
    const auto& reward_of = reward->choice_reward;
    if (objective == Objective::kMinimize) {
      BitSet stop(count);
      std::vector<bool> free(m.choice_count());
      for (std::uint32_t c = 0; c < m.choice_count(); ++c) free[c] = reward_of[c] == 0.0;
      for (const auto& ec : maximal_end_components(m, free)) {
        for (const StateIndex s : ec.states) stop.set(s);
      }
      total_reward(*reward, stop, objective, *options_, r);
      record(r, top);
      return r.values;
    }
    BitSet rewarding(count);
    for (const auto& ec : maximal_end_components(m)) {
      const bool earns =
          std::any_of(ec.choices.begin(), ec.choices.end(), [&](std::uint32_t c) { return reward_of[c] > 0.0; });
      if (earns) {
        for (const StateIndex s : ec.states) rewarding.set(s);
      }
    }
    BitSet infinite(count);
    if (!rewarding.none()) {
      BitSet cannot;
      GraphScratch g;
      prob0a(m, nullptr, rewarding, cannot, g);  // the states that cannot reach one
      infinite = complement(cannot);
    }
    IterationResult it = max_total_reward(m, *reward, infinite, *options_);
    record(it.taken, kUsedGaussSeidel);
    report_.guarantee = weaker(report_.guarantee, Guarantee::kEstimate);
    return std::move(it.values);
  }
  // Total reward is finite exactly where the chain ends, almost surely, in BSCCs earning nothing:
  // R[C] = R[F Z] with Z their union (infinite where Z is missed with positive probability).
  const std::vector<double> rate = reward_rates();
  BitSet zero(count);
  for (const auto& b : bottom_sccs(m)) {
    if (std::all_of(b.begin(), b.end(), [&](StateIndex s) { return rate[s] == 0.0; })) {
      for (const StateIndex s : b) zero.set(s);
    }
  }
  total_reward(*reward, zero, objective, *options_, r);
  record(r, top);
  return r.values;
}

const RewardStructure& Checker::reward_structure(const OperatorNode& n, const Expression& e) {
  const Model& m = built_.model;
  if (n.reward_index != kNoOperand) {
    const std::int64_t k = constant(e.operands[static_cast<std::size_t>(n.reward_index)]).integer;
    if (k < 1 || static_cast<std::size_t>(k) > m.rewards().size())
      fail(n.position, "reward structure index " + std::to_string(k) + " is out of range (the model has " +
                           std::to_string(m.rewards().size()) + ")");
    return m.rewards()[static_cast<std::size_t>(k - 1)];
  }
  const RewardStructure* reward = m.reward(n.reward_name);
  if (reward == nullptr) {
    if (n.reward_name.empty()) fail(n.position, "the model has no reward structures");
    fail(n.position, "reward structure \"" + n.reward_name + "\" is not defined");
  }
  return *reward;
}

std::vector<double> Checker::rewards(const OperatorNode& n, const Expression& e, Objective objective, bool top) {
  const Model& m = built_.model;
  const bool continuous = built_.type == ModelType::kCtmc;
  const bool nondeterministic = built_.type == ModelType::kMdp;
  const RewardStructure* reward = &reward_structure(n, e);
  auto reward_rates = [&]() { return rates_of(built_, *reward); };
  const Bounds bounds = bounds_of(n, e);
  Result r;
  switch (n.path) {
    case PathKind::kReachReward:
      total_reward(*reward, states(e.operands[static_cast<std::size_t>(n.right)]), objective, *options_, r);
      record(r, top);
      return r.values;
    case PathKind::kCumulative: {
      if (!continuous) {
        StepResult steps = cumulative_reward(m, *reward, step_count(bounds.upper), objective, *options_);
        record(steps.taken, kUsedStepBounded);
        return std::move(steps.values);
      }
      const TransientResult tr = ctmc_cumulative(m, reward_rates(), bounds.upper, *options_);
      record(tr);
      return tr.values;
    }
    case PathKind::kInstantaneous: {
      if (reward->state_reward.empty() && !reward->choice_reward.empty())
        fail(n.position, "instantaneous rewards (I=t) need the structure's state rewards");
      std::vector<double> state_reward = reward->state_reward;
      if (!continuous) {
        StepResult steps = instantaneous_reward(m, state_reward, step_count(bounds.upper), objective, *options_);
        record(steps.taken, kUsedStepBounded);
        return std::move(steps.values);
      }
      const TransientResult tr = ctmc_transient(m, std::move(state_reward), bounds.upper, nullptr, *options_);
      record(tr);
      return tr.values;
    }
    case PathKind::kTotal:
      return total_rewards(*reward, objective, top);
    case PathKind::kLongRun: {
      if (nondeterministic)
        refuse(n.position, "long-run average rewards (R[S]) on MDPs are outside what carepath checks");
      const LongRunResult lr = long_run_values(m, reward_rates(), *options_, *solver_);
      report_.methods |= kUsedSteadyState;
      report_.guarantee = weaker(report_.guarantee, lr.guarantee);
      report_.iterations += lr.iterations;
      return lr.values;
    }
    default:
      break;
  }
  fail(n.position, "not a reward formula");
}

std::vector<double> Checker::steady_state(const OperatorNode& n, const Expression& e) {
  if (built_.type == ModelType::kMdp)
    refuse(n.position, "the steady-state operator S on MDPs is outside what carepath checks (DTMCs and CTMCs)");
  const BitSet target = states(e.operands[static_cast<std::size_t>(n.right)]);
  std::vector<double> indicator(built_.model.state_count(), 0.0);
  target.for_each([&](std::size_t s) { indicator[s] = 1.0; });
  const LongRunResult lr = long_run_values(built_.model, indicator, *options_, *solver_);
  report_.methods |= kUsedSteadyState;
  report_.guarantee = weaker(report_.guarantee, lr.guarantee);
  report_.iterations += lr.iterations;
  return lr.values;
}

namespace {

// CTL over the model's graph (a transition of positive probability or rate is an edge): the sets of
// PRISM's NonProbModelChecker, from E [X], E [U] (bounded or not) and E [G] (bounded or not).
// Its predecessor lists keep one entry per transition (not the model's distinct sources): E [G]'s counters
// count a state's transitions into the set, and each removal must take back one per transition.
class Ctl {
 public:
  explicit Ctl(const Model& m) : m_(m), n_(m.state_count()), pred_start_(n_ + 1, 0) {
    const auto groups = m.group_start();
    const auto rows = m.row_start();
    const auto columns = m.columns();
    for (StateIndex s = 0; s < n_; ++s) {
      for (std::uint32_t j = rows[groups[s]]; j < rows[groups[s + 1]]; ++j) ++pred_start_[columns[j] + 1];
    }
    for (std::size_t t = 0; t < n_; ++t) pred_start_[t + 1] += pred_start_[t];
    pred_.resize(pred_start_[n_]);
    std::vector<std::uint32_t> fill(pred_start_.begin(), pred_start_.end() - 1);
    for (StateIndex s = 0; s < n_; ++s) {
      for (std::uint32_t j = rows[groups[s]]; j < rows[groups[s + 1]]; ++j) pred_[fill[columns[j]]++] = s;
    }
  }
  // States with a successor in `to`.
  BitSet pre(const BitSet& to) const {
    BitSet out(n_);
    to.for_each([&](std::size_t t) {
      for (std::uint32_t k = pred_start_[t]; k < pred_start_[t + 1]; ++k) out.set(pred_[k]);
    });
    return out;
  }
  // E [phi U<=k psi] (k empty: unbounded): backward search from psi through phi, k layers at most.
  BitSet until(const BitSet& phi, const BitSet& psi, std::optional<std::uint64_t> k) const {
    BitSet reached = psi;
    std::vector<StateIndex> frontier;
    psi.for_each([&](std::size_t s) { frontier.push_back(static_cast<StateIndex>(s)); });
    for (std::uint64_t layer = 0; !frontier.empty() && (!k || layer < *k); ++layer) {
      std::vector<StateIndex> next;
      for (const StateIndex t : frontier) {
        for (std::uint32_t j = pred_start_[t]; j < pred_start_[t + 1]; ++j) {
          const StateIndex s = pred_[j];
          if (!reached.test(s) && phi.test(s)) {
            reached.set(s);
            next.push_back(s);
          }
        }
      }
      frontier.swap(next);
    }
    return reached;
  }
  // E [G<=k phi] (k empty: G): the greatest set inside phi whose states each have a successor in it.
  BitSet globally(const BitSet& phi, std::optional<std::uint64_t> k) const {
    if (k) {
      BitSet s = phi;
      for (std::uint64_t i = 0; i < *k; ++i) {
        BitSet next = pre(s);
        next &= phi;
        if (next == s) break;
        s = std::move(next);
      }
      return s;
    }
    const auto groups = m_.group_start();
    const auto rows = m_.row_start();
    const auto columns = m_.columns();
    std::vector<std::uint32_t> inside(n_, 0);
    BitSet s = phi;
    std::vector<StateIndex> removed;
    for (StateIndex v = 0; v < n_; ++v) {
      if (!s.test(v)) continue;
      for (std::uint32_t j = rows[groups[v]]; j < rows[groups[v + 1]]; ++j) inside[v] += s.test(columns[j]) ? 1u : 0u;
      if (inside[v] == 0) removed.push_back(v);
    }
    for (const StateIndex v : removed) s.reset(v);
    while (!removed.empty()) {
      const StateIndex t = removed.back();
      removed.pop_back();
      for (std::uint32_t j = pred_start_[t]; j < pred_start_[t + 1]; ++j) {
        const StateIndex v = pred_[j];
        if (s.test(v) && --inside[v] == 0) {
          s.reset(v);
          removed.push_back(v);
        }
      }
    }
    return s;
  }

 private:
  const Model& m_;
  std::size_t n_;
  std::vector<std::uint32_t> pred_start_;
  std::vector<StateIndex> pred_;
};

}  // namespace

BitSet Checker::path_quantifier(const OperatorNode& n, const Expression& e) {
  const std::size_t count = built_.model.state_count();
  const Bounds bounds = bounds_of(n, e);
  // As in PRISM, CTL's path formulas are unbounded (its NonProbModelChecker refuses bounded ones).
  if (bounds.has_lower || bounds.has_upper)
    fail(n.position, "bounded path formulas are not allowed in CTL's E [...] and A [...] (as in PRISM)");
  const std::optional<std::uint64_t> k;
  const Ctl ctl(built_.model);
  auto operand = [&](OperandSlot s) { return states(e.operands[static_cast<std::size_t>(s)]); };
  const BitSet all(count, true);
  const bool exists = n.kind == OperatorKind::kExistsPath;
  switch (n.path) {
    case PathKind::kNone:
      return operand(n.right);
    case PathKind::kNext:
      if (k) refuse(n.position, "a time-bounded X in CTL is outside what carepath checks");
      return exists ? ctl.pre(operand(n.right)) : complement(ctl.pre(complement(operand(n.right))));
    case PathKind::kEventually:
      return exists ? ctl.until(all, operand(n.right), k) : complement(ctl.globally(complement(operand(n.right)), k));
    case PathKind::kGlobally:
      return exists ? ctl.globally(operand(n.right), k) : complement(ctl.until(all, complement(operand(n.right)), k));
    case PathKind::kUntil:
    case PathKind::kWeakUntil: {
      const BitSet a = operand(n.left), b = operand(n.right);
      if (exists) {
        BitSet out = ctl.until(a, b, k);
        if (n.path == PathKind::kWeakUntil) out |= ctl.globally(a, k);
        return out;
      }
      // A [a U b] = !(E [!b U (!a & !b)] | E [G !b]); A [a W b] = !E [!b U (!a & !b)].
      const BitSet not_b = complement(b);
      BitSet neither = complement(a);
      neither &= not_b;
      BitSet bad = ctl.until(not_b, neither, k);
      if (n.path == PathKind::kUntil) bad |= ctl.globally(not_b, k);
      return complement(bad);
    }
    case PathKind::kRelease: {
      // a R b = !(!a U !b): E [a R b] = !A [!a U !b], A [a R b] = !E [!a U !b].
      const BitSet not_a = complement(operand(n.left)), not_b = complement(operand(n.right));
      if (!exists) return complement(ctl.until(not_a, not_b, k));
      BitSet neither = operand(n.left);  // !(!a) & !(!b) = a & b
      neither &= operand(n.right);
      BitSet bad = ctl.until(operand(n.right), neither, k);
      bad |= ctl.globally(operand(n.right), k);
      return bad;
    }
    default:
      break;
  }
  fail(n.position, "not a path formula");
}

StateValues Checker::check_operator(const Expression& e) {
  const OperatorNode& n = file_.operators.at(static_cast<std::size_t>(e.variable));
  if (n.kind == OperatorKind::kFilter) return filter(n, e);
  if (n.kind == OperatorKind::kExistsPath || n.kind == OperatorKind::kAllPaths) return booleans(path_quantifier(n, e));
  if (options_ == nullptr || solver_ == nullptr) fail(n.position, "a property operator cannot be used in a label");
  const bool top = depth_ == 0;
  ++depth_;
  struct Leave {
    int& depth;
    ~Leave() { --depth; }
  } leave{depth_};
  const bool nondeterministic = built_.type == ModelType::kMdp;
  Objective objective = Objective::kMaximize;
  if (n.objective) {
    objective = *n.objective;
  } else if (n.relation != Relation::kQuery) {
    // P>=p holds when every policy reaches p: the minimum; P<=p when every policy stays below: the maximum.
    objective = (n.relation == Relation::kGreater || n.relation == Relation::kGreaterEqual) ? Objective::kMinimize
                                                                                            : Objective::kMaximize;
  } else if (nondeterministic && n.kind != OperatorKind::kSteadyState) {
    const char* op = n.kind == OperatorKind::kProbability ? "P" : "R";
    fail(n.position, std::string("can't use \"") + op + "=?\" for nondeterministic models; use \"" + op +
                         "min=?\" or \"" + op + "max=?\"");
  }
  std::vector<double> v;
  switch (n.kind) {
    case OperatorKind::kProbability:
      v = probabilities(n, e, objective, top);
      break;
    case OperatorKind::kReward:
      v = rewards(n, e, objective, top);
      break;
    case OperatorKind::kSteadyState:
      v = steady_state(n, e);
      break;
    case OperatorKind::kFilter:
    case OperatorKind::kExistsPath:
    case OperatorKind::kAllPaths:
      break;
  }
  if (n.relation == Relation::kQuery) return doubles(std::move(v));
  const Expression& bound_expression = e.operands[static_cast<std::size_t>(n.bound)];
  const double bound = constant(bound_expression).to_double();
  if (n.kind != OperatorKind::kReward && (bound < 0.0 || bound > 1.0))
    fail(bound_expression.position, "the probability bound " + to_string(bound_expression) + " is not in [0,1]");
  StateValues out;
  out.type = ValueType::kBool;
  out.integer.resize(v.size());
  for (std::size_t s = 0; s < v.size(); ++s) out.integer[s] = compare(v[s], n.relation, bound) ? 1 : 0;
  return out;
}

StateValues Checker::filter(const OperatorNode& n, const Expression& e) {
  const std::size_t count = built_.model.state_count();
  ++depth_;
  struct Leave {
    int& depth;
    ~Leave() { --depth; }
  } leave{depth_};
  const StateValues inner = values(e.operands[static_cast<std::size_t>(n.filtered)]);
  const BitSet where =
      n.states != kNoOperand ? states(e.operands[static_cast<std::size_t>(n.states)]) : BitSet(count, true);
  if (where.none()) fail(n.position, "the filter's states are empty (filter satisfies no states)");
  std::vector<std::size_t> chosen;
  where.for_each([&](std::size_t s) { chosen.push_back(s); });
  auto constant_result = [&](Value v) {
    StateValues out;
    out.type = v.type;
    out.single = true;
    if (v.type == ValueType::kDouble)
      out.real.assign(count, v.real);
    else
      out.integer.assign(count, v.integer);
    return out;
  };
  switch (n.filter) {
    case FilterOp::kMin:
    case FilterOp::kMax:
    case FilterOp::kRange: {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const std::size_t s : chosen) {
        lo = std::min(lo, inner.number(s));
        hi = std::max(hi, inner.number(s));
      }
      const double pick = n.filter == FilterOp::kMax ? hi : lo;
      StateValues out = constant_result(
          inner.type == ValueType::kDouble ? Value::of_double(pick) : Value::of_int(static_cast<std::int64_t>(pick)));
      if (n.filter == FilterOp::kRange) out.range = std::pair{lo, hi};
      return out;
    }
    case FilterOp::kArgmin:
    case FilterOp::kArgmax: {
      double best = n.filter == FilterOp::kArgmax ? -std::numeric_limits<double>::infinity()
                                                  : std::numeric_limits<double>::infinity();
      for (const std::size_t s : chosen)
        best = n.filter == FilterOp::kArgmax ? std::max(best, inner.number(s)) : std::min(best, inner.number(s));
      BitSet out(count);
      for (const std::size_t s : chosen) {
        if (inner.number(s) == best) out.set(s);
      }
      return booleans(out);
    }
    case FilterOp::kCount: {
      std::int64_t k = 0;
      for (const std::size_t s : chosen) k += inner.integer[s] != 0 ? 1 : 0;
      return constant_result(Value::of_int(k));
    }
    case FilterOp::kSum:
    case FilterOp::kAvg: {
      double total = 0.0;
      std::int64_t itotal = 0;
      for (const std::size_t s : chosen) {
        total += inner.number(s);
        if (inner.type != ValueType::kDouble) itotal += inner.integer[s];
      }
      if (n.filter == FilterOp::kAvg)
        return constant_result(Value::of_double(total / static_cast<double>(chosen.size())));
      return constant_result(inner.type == ValueType::kDouble ? Value::of_double(total) : Value::of_int(itotal));
    }
    case FilterOp::kFirst:
      return constant_result(inner.at(chosen.front()));
    case FilterOp::kState:
      if (chosen.size() != 1)
        fail(n.position, "filter(state, ...) needs exactly one state, but " + std::to_string(chosen.size()) +
                             " satisfy the filter");
      return constant_result(inner.at(chosen.front()));
    case FilterOp::kForall:
    case FilterOp::kExists: {
      const bool all = n.filter == FilterOp::kForall;
      bool result = all;
      for (const std::size_t s : chosen) {
        if ((inner.integer[s] != 0) != all) {
          result = !all;
          break;
        }
      }
      return constant_result(Value::of_bool(result));
    }
    case FilterOp::kPrint:
    case FilterOp::kPrintAll:
      for (const std::size_t s : chosen) {
        const Value v = inner.at(s);
        if (n.filter == FilterOp::kPrint && v.type != ValueType::kBool && v.to_double() == 0.0) continue;
        if (n.filter == FilterOp::kPrint && v.type == ValueType::kBool && v.integer == 0) continue;
        report_.printed.push_back(std::to_string(s) + ":" + v.to_string());
      }
      return inner;
  }
  return inner;
}

PropertyResult Checker::check_property(const Expression& e) {
  report_ = PropertyResult{};
  StateValues v = values(e);
  const BitSet& init = initial_states();
  std::vector<std::size_t> initial;
  init.for_each([&](std::size_t s) { initial.push_back(s); });
  if (initial.empty()) fail(e.position, "the model has no initial state");
  if (v.single) {
    report_.value = v.at(initial.front());
    report_.range = v.range;
  } else if (v.type == ValueType::kBool) {
    bool all = true;
    for (const std::size_t s : initial) all = all && v.integer[s] != 0;
    report_.value = Value::of_bool(all);
  } else if (initial.size() == 1) {
    report_.value = v.at(initial.front());
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::size_t s : initial) {
      lo = std::min(lo, v.number(s));
      hi = std::max(hi, v.number(s));
    }
    report_.value = v.at(initial.front());
    if (lo != hi) report_.range = std::pair{lo, hi};
  }
  if (report_.solve && (e.kind != ExprKind::kOperator || report_.value.type != ValueType::kDouble))
    report_.solve.reset();
  if (report_.solve) report_.solve->value = report_.value.real;
  return report_;
}

PropertyResult Checker::check_property_exact(const Expression& e) {
  report_ = PropertyResult{};
  const auto refuse_exact = [&](const std::string& why) {
    refuse(e.position, "exact arithmetic (-exact) " + why +
                           " (carepath checks P and R of F and U, unbounded, alone and over state formulas, on DTMCs "
                           "and MDPs)");
  };
  if (e.kind != ExprKind::kOperator) refuse_exact("of an expression over operators is not supported");
  const OperatorNode& n = file_.operators.at(static_cast<std::size_t>(e.variable));
  const bool probability =
      n.kind == OperatorKind::kProbability && (n.path == PathKind::kEventually || n.path == PathKind::kUntil);
  const bool reward = n.kind == OperatorKind::kReward && n.path == PathKind::kReachReward;
  if (!probability && !reward) refuse_exact("of this operator is not supported");
  if (n.lower != kNoOperand || n.upper != kNoOperand) refuse_exact("of time-bounded formulas is not supported");
  if (n.relation != Relation::kQuery) refuse_exact("of bounded operators (P>=p) is not supported");
  if (built_.type == ModelType::kCtmc) refuse_exact("on CTMCs is not supported");
  for (const auto& o : e.operands) {
    if (contains(o, ExprKind::kOperator)) refuse_exact("of nested operators is not supported");
  }
  const bool nondeterministic = built_.type == ModelType::kMdp;
  if (nondeterministic && !n.objective) {
    const char* op = probability ? "P" : "R";
    fail(n.position, std::string("can't use \"") + op + "=?\" for nondeterministic models; use \"" + op +
                         "min=?\" or \"" + op + "max=?\"");
  }
  const Objective objective = n.objective.value_or(Objective::kMaximize);
  const Model& m = built_.model;
  const BitSet target = states(e.operands[static_cast<std::size_t>(n.right)]);
  std::optional<BitSet> not_phi;
  if (n.left != kNoOperand) not_phi = complement(states(e.operands[static_cast<std::size_t>(n.left)]));
  // The floating-point optimum's policy first: policy iteration in rationals then needs a round or none.
  ExactOptions exact;
  SolverOptions floating = *options_;
  floating.produce_policy = nondeterministic;
  floating.sound = false;
  Result r;
  const RewardStructure* structure = nullptr;
  if (reward) {
    structure = &reward_structure(n, e);
    total_reward(*structure, target, objective, floating, r);
  } else {
    reachability(not_phi ? &*not_phi : nullptr, target, objective, floating, r);
  }
  if (nondeterministic) exact.initial_policy = r.policy;
  const ExactResult x = reward ? exact_total_reward(m, *structure, target, objective, exact)
                               : exact_reachability(m, not_phi ? &*not_phi : nullptr, target, objective, exact);
  const BitSet& init = initial_states();
  std::vector<std::size_t> initial;
  init.for_each([&](std::size_t s) { initial.push_back(s); });
  if (initial.empty()) fail(e.position, "the model has no initial state");
  const ExactValue& first = x.values[initial.front()];
  for (const std::size_t s : initial) {
    if (!(x.values[s] == first))
      refuse_exact("over several initial states with different values (a range) is not supported");
  }
  report_.value = Value::of_double(first.approximate);
  report_.exact = first.text;
  report_.exact_policy_rounds = x.policy_rounds;
  report_.iterations = x.policy_rounds;
  report_.methods = kUsedGraph | kUsedPolicyIteration;
  report_.guarantee = Guarantee::kDirect;
  return report_;
}

}  // namespace carepath::mdp::prism::detail
