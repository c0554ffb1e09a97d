// Internal: a folded PRISM expression prepared for evaluation on millions of states. The common shapes skip
// the interpreter: a constant; a table over the one variable the expression reads (min(y+1,37), b=1|b=2,
// 1/(k+1)); a guard's conjunction of such tables (bit tests) and programs, kept in the source's order.
#pragma once

#include "ast.hpp"
#include "program.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace carepath::mdp::prism::detail {

class StateFunction {
 public:
  /// A table is built for an expression (or a conjunct) reading one variable of at most this many values.
  static constexpr std::int64_t kMaxTable = Program::kMaxTable;

  StateFunction() = default;
  /// `folded` must be type-checked and folded (no constants left). `ranges` gives each variable's range.
  StateFunction(Expression folded, std::span<const VariableRange> ranges);

  [[nodiscard]] const Expression& expression() const noexcept { return expression_; }
  [[nodiscard]] ValueType type() const noexcept { return expression_.type; }
  [[nodiscard]] bool is_constant() const noexcept { return form_ == Form::kConstant; }
  [[nodiscard]] bool is_false() const noexcept { return expression_.is_false(); }

  // Each returns false on an evaluation fault (the caller re-evaluates expression() for the message).
  bool boolean(const std::int32_t* state, bool& out) const noexcept {
    switch (form_) {
      case Form::kConstant:
        out = constant_.i != 0;
        return true;
      case Form::kTable:
        out = table_[static_cast<std::size_t>(state[variable_] - low_)].i != 0;
        return true;
      case Form::kConjunction:
        return clause(0, conjuncts_.size(), state, out);
      case Form::kDisjunction:
        return disjunction(state, out);
      case Form::kProgram:
        break;
    }
    Slot s;
    if (!program_.run(state, s)) return false;
    out = s.i != 0;
    return true;
  }
  bool integer(const std::int32_t* state, std::int64_t& out) const noexcept {
    Slot s;
    if (!slot(state, s)) return false;
    out = s.i;
    return true;
  }
  bool real(const std::int32_t* state, double& out) const noexcept {
    Slot s;
    if (!slot(state, s)) return false;
    out = expression_.type == ValueType::kDouble ? s.d : static_cast<double>(s.i);
    return true;
  }

 private:
  enum class Form : std::uint8_t { kConstant, kTable, kConjunction, kDisjunction, kProgram };
  struct Conjunct {
    std::int32_t program = -1;  ///< index into programs_, or -1 for a bit test
    std::uint32_t variable = 0;
    std::int64_t low = 0;
    std::uint32_t bits = 0;  ///< first word in bits_
  };

  bool slot(const std::int32_t* state, Slot& out) const noexcept {
    switch (form_) {
      case Form::kConstant:
        out = constant_;
        return true;
      case Form::kTable:
        out = table_[static_cast<std::size_t>(state[variable_] - low_)];
        return true;
      case Form::kConjunction:
      case Form::kDisjunction: {
        bool b = false;
        if (!boolean(state, b)) return false;
        out.i = b ? 1 : 0;
        return true;
      }
      case Form::kProgram:
        break;
    }
    return program_.run(state, out);
  }
  // Conjuncts [begin, end): a bit test or a program each, in order, stopping at the first false one.
  bool clause(std::size_t begin, std::size_t end, const std::int32_t* state, bool& out) const noexcept {
    for (std::size_t k = begin; k < end; ++k) {
      const Conjunct& c = conjuncts_[k];
      bool holds = false;
      if (c.program < 0) {
        const auto v = static_cast<std::uint64_t>(state[c.variable] - c.low);
        holds = ((bits_[c.bits + (v >> 6)] >> (v & 63)) & 1u) != 0;
      } else {
        Slot s;
        if (!programs_[static_cast<std::size_t>(c.program)].run(state, s)) return false;
        holds = s.i != 0;
      }
      if (!holds) {
        out = false;
        return true;
      }
    }
    out = true;
    return true;
  }
  // Clauses (runs of conjuncts, clause_start_), in order, stopping at the first true one.
  bool disjunction(const std::int32_t* state, bool& out) const noexcept {
    for (std::size_t k = 0; k + 1 < clause_start_.size(); ++k) {
      bool holds = false;
      if (!clause(clause_start_[k], clause_start_[k + 1], state, holds)) return false;
      if (holds) {
        out = true;
        return true;
      }
    }
    out = false;
    return true;
  }

  Expression expression_;
  Form form_ = Form::kConstant;
  Slot constant_{0};
  std::uint32_t variable_ = 0;
  std::int64_t low_ = 0;
  std::vector<Slot> table_;
  std::vector<Conjunct> conjuncts_;
  std::vector<std::uint32_t> clause_start_;  // kDisjunction: the clauses' first conjuncts, and the end
  std::vector<std::uint64_t> bits_;
  std::vector<Program> programs_;
  Program program_;
};

}  // namespace carepath::mdp::prism::detail
