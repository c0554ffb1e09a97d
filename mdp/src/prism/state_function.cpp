// Chooses a StateFunction's form: constant, a table over its one variable, a conjunction of bit tests and
// programs, or a program. A table is built only when every value of the variable evaluates without a fault,
// so a fault is still reported for the state where it happens.
#include "state_function.hpp"

#include "expression.hpp"

namespace carepath::mdp::prism::detail {
namespace {

bool small(const VariableRange& r) {
  return r.high - r.low + 1 <= StateFunction::kMaxTable;
}

}  // namespace

StateFunction::StateFunction(Expression folded, std::span<const VariableRange> ranges)
    : expression_(std::move(folded)) {
  const Expression& e = expression_;
  if (e.is_literal()) {
    form_ = Form::kConstant;
    if (e.type == ValueType::kDouble)
      constant_.d = e.value.to_double();
    else
      constant_.i = e.value.integer;
    return;
  }
  if (const std::int32_t v = single_variable(e); v >= 0) {
    const VariableRange& r = ranges[static_cast<std::size_t>(v)];
    if (small(r) && tabulate(e, v, r.low, r.high, ranges.size(), table_)) {
      form_ = Form::kTable;
      variable_ = static_cast<std::uint32_t>(v);
      low_ = ranges[static_cast<std::size_t>(v)].low;
      return;
    }
  }
  // A conjunction, or a disjunction of conjunctions: each conjunct a bit test where it reads one small
  // variable (and tabulates without a fault), else a program.
  auto add_conjunct = [&](const Expression& c) {
    const std::int32_t v = single_variable(c);
    Conjunct conjunct;
    std::vector<Slot> values;
    if (v >= 0 && small(ranges[static_cast<std::size_t>(v)]) &&
        tabulate(c, v, ranges[static_cast<std::size_t>(v)].low, ranges[static_cast<std::size_t>(v)].high, ranges.size(),
                 values)) {
      conjunct.variable = static_cast<std::uint32_t>(v);
      conjunct.low = ranges[conjunct.variable].low;
      conjunct.bits = static_cast<std::uint32_t>(bits_.size());
      bits_.resize(bits_.size() + (values.size() + 63) / 64, 0);
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (values[i].i != 0) bits_[conjunct.bits + (i >> 6)] |= std::uint64_t{1} << (i & 63);
      }
    } else {
      conjunct.program = static_cast<std::int32_t>(programs_.size());
      programs_.emplace_back(c, ranges);
    }
    conjuncts_.push_back(conjunct);
  };
  auto add_clause = [&](const Expression& c) {
    clause_start_.push_back(static_cast<std::uint32_t>(conjuncts_.size()));
    if (c.kind == ExprKind::kAnd) {
      for (const Expression& o : c.operands) add_conjunct(o);
    } else {
      add_conjunct(c);
    }
  };
  if (e.kind == ExprKind::kAnd) {
    add_clause(e);
    clause_start_.clear();
    form_ = Form::kConjunction;
    return;
  }
  if (e.kind == ExprKind::kOr) {
    for (const Expression& o : e.operands) add_clause(o);
    clause_start_.push_back(static_cast<std::uint32_t>(conjuncts_.size()));
    form_ = Form::kDisjunction;
    return;
  }
  form_ = Form::kProgram;
  program_ = Program(e, ranges);
}

}  // namespace carepath::mdp::prism::detail
