// Internal: a PRISM expression compiled once per model into a small stack program over a state's variable
// values (no names, no tree walks while exploring). Faults (integer overflow, ...) only return false: the
// caller re-evaluates the expression tree for the message, which is rare.
#pragma once

#include "ast.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace carepath::mdp::prism::detail {

union Slot {
  std::int64_t i;
  double d;
};

struct VariableRange {
  std::int64_t low = 0, high = 0;
};

enum class Opcode : std::uint8_t {
  kPushInt,
  kPushDouble,
  kLoad,
  kToDouble,
  kPop,
  kNot,
  kNegI,
  kNegD,
  kAddI,
  kSubI,
  kMulI,
  kAddD,
  kSubD,
  kMulD,
  kDivD,
  kEqI,
  kNeI,
  kLtI,
  kLeI,
  kGtI,
  kGeI,
  kEqD,
  kNeD,
  kLtD,
  kLeD,
  kGtD,
  kGeD,
  // var (a) compared with an immediate integer: the common guard shape s=3
  kVarEqImm,
  kVarNeImm,
  kVarLtImm,
  kVarLeImm,
  kVarGtImm,
  kVarGeImm,
  kJump,
  kJumpIfFalse,
  kJumpIfFalseKeep,
  kJumpIfTrueKeep,
  kMinI,
  kMaxI,
  kMinD,
  kMaxD,
  kFloor,
  kCeil,
  kRound,
  kPowI,
  kPowD,
  kModI,
  kLogD,
  kTable,  // the value of a subexpression that reads only variable a, looked up: tables_[imm.i] holds its low
};

struct Instruction {
  Opcode op = Opcode::kPushInt;
  std::uint32_t a = 0;  ///< variable index or jump target
  Slot imm{0};
};

class Program {
 public:
  /// A subexpression reading one variable of at most this many values is compiled to a table lookup.
  static constexpr std::int64_t kMaxTable = 4096;

  /// Compiles a folded, type-checked expression (no constants, labels or identifiers left in it). With the
  /// variables' ranges, subexpressions that read one variable become table lookups.
  explicit Program(const Expression& e, std::span<const VariableRange> ranges = {});
  Program() = default;

  [[nodiscard]] ValueType type() const noexcept { return type_; }
  [[nodiscard]] bool is_constant() const noexcept { return constant_; }
  /// The value when is_constant().
  [[nodiscard]] Slot constant_value() const noexcept { return constant_value_; }

  /// Runs the program on a state; false on a fault.
  bool run(const std::int32_t* state, Slot& out) const noexcept;

  /// Convenience accessors for the three result types (state, and whether it ran without fault).
  bool boolean(const std::int32_t* state, bool& out) const noexcept {
    if (constant_) {
      out = constant_value_.i != 0;
      return true;
    }
    Slot s;
    if (!run(state, s)) return false;
    out = s.i != 0;
    return true;
  }
  bool real(const std::int32_t* state, double& out) const noexcept {
    if (constant_) {
      out = type_ == ValueType::kDouble ? constant_value_.d : static_cast<double>(constant_value_.i);
      return true;
    }
    Slot s;
    if (!run(state, s)) return false;
    out = type_ == ValueType::kDouble ? s.d : static_cast<double>(s.i);
    return true;
  }
  bool integer(const std::int32_t* state, std::int64_t& out) const noexcept {
    if (constant_) {
      out = constant_value_.i;
      return true;
    }
    Slot s;
    if (!run(state, s)) return false;
    out = s.i;
    return true;
  }

 private:
  void emit(const Expression& e, ValueType as);
  void emit_value(const Expression& e);
  std::uint32_t here() const noexcept { return static_cast<std::uint32_t>(code_.size()); }
  void push(Opcode op, std::uint32_t a = 0, Slot imm = Slot{0}) { code_.push_back(Instruction{op, a, imm}); }

  std::vector<Instruction> code_;
  std::vector<Slot> tables_;
  std::span<const VariableRange> ranges_;  // only while compiling
  ValueType type_ = ValueType::kInt;
  bool constant_ = false;
  Slot constant_value_{0};
  // The stack depth along the fall-through path while compiling (both arms of ? : leave one value); its
  // maximum sizes the interpreter's stack.
  struct DepthTracker {
    std::uint32_t depth = 0, max = 0;
    void add(int n) noexcept;
  } depth_;
};

}  // namespace carepath::mdp::prism::detail
