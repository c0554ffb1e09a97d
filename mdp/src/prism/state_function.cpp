// Chooses a StateFunction's form: constant, a table over its one variable, a conjunction of bit tests and
// programs, or a program. A table is built only when every value of the variable evaluates without a fault,
// so a fault is still reported for the state where it happens.
#include "state_function.hpp"

#include "expression.hpp"

#include <set>

namespace carepath::mdp::prism::detail {
namespace {

std::set<std::int32_t> variables_read(const Expression& e) {
  std::set<std::int32_t> out;
  visit(e, [&](const Expression& x) {
    if (x.kind == ExprKind::kVariable) out.insert(x.variable);
  });
  return out;
}

// The expression's value at each value of `variable` (the only one it reads); false if one of them faults.
bool tabulate(const Expression& e, std::int32_t variable, const VariableRange& range, std::size_t variables, std::vector<Slot>& out) {
  std::vector<std::int32_t> state(variables, 0);
  out.clear();
  for (std::int64_t v = range.low; v <= range.high; ++v) {
    state[static_cast<std::size_t>(variable)] = static_cast<std::int32_t>(v);
    Value value;
    EvaluationError error;
    if (!evaluate(e, {}, state, value, error)) return false;
    Slot s{0};
    if (e.type == ValueType::kDouble) s.d = value.to_double();
    else s.i = value.integer;
    out.push_back(s);
  }
  return true;
}

bool small(const VariableRange& r) { return r.high - r.low + 1 <= StateFunction::kMaxTable; }

}  // namespace

StateFunction::StateFunction(Expression folded, std::span<const VariableRange> ranges) : expression_(std::move(folded)) {
  const Expression& e = expression_;
  if (e.is_literal()) {
    form_ = Form::kConstant;
    if (e.type == ValueType::kDouble) constant_.d = e.value.to_double();
    else constant_.i = e.value.integer;
    return;
  }
  const auto read = variables_read(e);
  if (read.size() == 1) {
    const std::int32_t v = *read.begin();
    if (small(ranges[static_cast<std::size_t>(v)]) && tabulate(e, v, ranges[static_cast<std::size_t>(v)], ranges.size(), table_)) {
      form_ = Form::kTable;
      variable_ = static_cast<std::uint32_t>(v);
      low_ = ranges[static_cast<std::size_t>(v)].low;
      return;
    }
  }
  if (e.kind == ExprKind::kAnd) {
    bool any_test = false;
    for (const Expression& c : e.operands) {
      const auto r = variables_read(c);
      Conjunct conjunct;
      std::vector<Slot> values;
      if (r.size() == 1 && small(ranges[static_cast<std::size_t>(*r.begin())]) &&
          tabulate(c, *r.begin(), ranges[static_cast<std::size_t>(*r.begin())], ranges.size(), values)) {
        conjunct.variable = static_cast<std::uint32_t>(*r.begin());
        conjunct.low = ranges[conjunct.variable].low;
        conjunct.bits = static_cast<std::uint32_t>(bits_.size());
        bits_.resize(bits_.size() + (values.size() + 63) / 64, 0);
        for (std::size_t i = 0; i < values.size(); ++i) {
          if (values[i].i != 0) bits_[conjunct.bits + (i >> 6)] |= std::uint64_t{1} << (i & 63);
        }
        any_test = true;
      } else {
        conjunct.program = static_cast<std::int32_t>(programs_.size());
        programs_.emplace_back(c);
      }
      conjuncts_.push_back(conjunct);
    }
    if (any_test) {
      form_ = Form::kConjunction;
      return;
    }
    conjuncts_.clear();
    programs_.clear();
  }
  form_ = Form::kProgram;
  program_ = Program(e);
}

}  // namespace carepath::mdp::prism::detail
