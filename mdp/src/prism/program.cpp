// The expression compiler and its interpreter: typed instructions (PRISM's int/double promotion decided at
// compile time), short-circuit & | => and ? :, and a fused "variable compared with a constant" instruction.
#include "program.hpp"

#include "expression.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace carepath::mdp::prism::detail {
namespace {

constexpr std::int64_t kIntMin = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kIntMax = std::numeric_limits<std::int32_t>::max();
constexpr std::uint32_t kInlineStack = 128;

Opcode compare_op(Operator op, bool doubles) {
  switch (op) {
    case Operator::kEq:
      return doubles ? Opcode::kEqD : Opcode::kEqI;
    case Operator::kNe:
      return doubles ? Opcode::kNeD : Opcode::kNeI;
    case Operator::kLt:
      return doubles ? Opcode::kLtD : Opcode::kLtI;
    case Operator::kLe:
      return doubles ? Opcode::kLeD : Opcode::kLeI;
    case Operator::kGt:
      return doubles ? Opcode::kGtD : Opcode::kGtI;
    default:
      return doubles ? Opcode::kGeD : Opcode::kGeI;
  }
}

Opcode fused_compare(Operator op, bool swapped) {
  // var OP imm, or imm OP var (swapped: the relation mirrored)
  switch (op) {
    case Operator::kEq:
      return Opcode::kVarEqImm;
    case Operator::kNe:
      return Opcode::kVarNeImm;
    case Operator::kLt:
      return swapped ? Opcode::kVarGtImm : Opcode::kVarLtImm;
    case Operator::kLe:
      return swapped ? Opcode::kVarGeImm : Opcode::kVarLeImm;
    case Operator::kGt:
      return swapped ? Opcode::kVarLtImm : Opcode::kVarGtImm;
    default:
      return swapped ? Opcode::kVarLeImm : Opcode::kVarGeImm;
  }
}

bool is_comparison(Operator op) {
  return op == Operator::kEq || op == Operator::kNe || op == Operator::kLt || op == Operator::kLe ||
         op == Operator::kGt || op == Operator::kGe;
}

}  // namespace

Program::Program(const Expression& e, std::span<const VariableRange> ranges) : ranges_(ranges), type_(e.type) {
  if (e.is_literal()) {
    constant_ = true;
    if (e.type == ValueType::kDouble)
      constant_value_.d = e.value.real;
    else
      constant_value_.i = e.value.integer;
    ranges_ = {};
    return;
  }
  emit(e, e.type);
  ranges_ = {};
}

void Program::DepthTracker::add(int n) noexcept {
  depth = static_cast<std::uint32_t>(static_cast<int>(depth) + n);
  if (depth > max) max = depth;
}

void Program::emit(const Expression& e, ValueType as) {
  emit_value(e);
  if (as == ValueType::kDouble && e.type == ValueType::kInt) push(Opcode::kToDouble);
}

void Program::emit_value(const Expression& e) {
  DepthTracker& depth = depth_;
  // A subexpression of one small-range variable (other than the variable itself): its values, tabulated.
  if (!ranges_.empty() && e.kind != ExprKind::kLiteral && e.kind != ExprKind::kVariable) {
    if (const std::int32_t v = single_variable(e); v >= 0) {
      const VariableRange& r = ranges_[static_cast<std::size_t>(v)];
      std::vector<Slot> values;
      if (r.high - r.low + 1 <= kMaxTable && tabulate(e, v, r.low, r.high, ranges_.size(), values)) {
        Slot at{0};
        at.i = static_cast<std::int64_t>(tables_.size());
        Slot low{0};
        low.i = r.low;
        tables_.push_back(low);
        tables_.insert(tables_.end(), values.begin(), values.end());
        push(Opcode::kTable, static_cast<std::uint32_t>(v), at);
        depth.add(1);
        return;
      }
    }
  }
  switch (e.kind) {
    case ExprKind::kLiteral: {
      Slot s{0};
      if (e.type == ValueType::kDouble) {
        s.d = e.value.real;
        push(Opcode::kPushDouble, 0, s);
      } else {
        s.i = e.value.integer;
        push(Opcode::kPushInt, 0, s);
      }
      depth.add(1);
      return;
    }
    case ExprKind::kVariable:
      push(Opcode::kLoad, static_cast<std::uint32_t>(e.variable));
      depth.add(1);
      return;
    case ExprKind::kUnary:
      if (e.op == Operator::kNot) {
        emit(e.operands[0], ValueType::kBool);
        push(Opcode::kNot);
      } else {
        emit(e.operands[0], e.type);
        push(e.type == ValueType::kDouble ? Opcode::kNegD : Opcode::kNegI);
      }
      return;
    case ExprKind::kAnd:
    case ExprKind::kOr: {
      std::vector<std::uint32_t> jumps;
      for (std::size_t i = 0; i < e.operands.size(); ++i) {
        emit(e.operands[i], ValueType::kBool);
        if (i + 1 < e.operands.size()) {
          jumps.push_back(here());
          push(e.kind == ExprKind::kAnd ? Opcode::kJumpIfFalseKeep : Opcode::kJumpIfTrueKeep);
          depth.add(-1);
        }
      }
      for (const std::uint32_t j : jumps) code_[j].a = here();
      return;
    }
    case ExprKind::kIte: {
      emit(e.operands[0], ValueType::kBool);
      const std::uint32_t to_else = here();
      push(Opcode::kJumpIfFalse);
      depth.add(-1);
      const std::uint32_t before = depth.depth;
      emit(e.operands[1], e.type);
      const std::uint32_t to_end = here();
      push(Opcode::kJump);
      code_[to_else].a = here();
      depth.depth = before;
      emit(e.operands[2], e.type);
      code_[to_end].a = here();
      return;
    }
    case ExprKind::kBinary: {
      const Expression& a = e.operands[0];
      const Expression& b = e.operands[1];
      if (e.op == Operator::kImplies) {
        // a => b  is  !a | b, short-circuited.
        emit(a, ValueType::kBool);
        push(Opcode::kNot);
        const std::uint32_t j = here();
        push(Opcode::kJumpIfTrueKeep);
        depth.add(-1);
        emit(b, ValueType::kBool);
        code_[j].a = here();
        return;
      }
      if (e.op == Operator::kIff) {
        emit(a, ValueType::kBool);
        emit(b, ValueType::kBool);
        push(Opcode::kEqI);
        depth.add(-1);
        return;
      }
      if (is_comparison(e.op)) {
        const bool doubles = a.type == ValueType::kDouble || b.type == ValueType::kDouble;
        // Fused: an integer (or boolean) variable against an integer literal.
        if (!doubles && a.kind == ExprKind::kVariable && b.is_literal()) {
          Slot s{0};
          s.i = b.value.integer;
          push(fused_compare(e.op, false), static_cast<std::uint32_t>(a.variable), s);
          depth.add(1);
          return;
        }
        if (!doubles && b.kind == ExprKind::kVariable && a.is_literal()) {
          Slot s{0};
          s.i = a.value.integer;
          push(fused_compare(e.op, true), static_cast<std::uint32_t>(b.variable), s);
          depth.add(1);
          return;
        }
        const ValueType as =
            doubles ? ValueType::kDouble : (a.type == ValueType::kBool ? ValueType::kBool : ValueType::kInt);
        emit(a, as);
        emit(b, as);
        push(compare_op(e.op, doubles));
        depth.add(-1);
        return;
      }
      const bool doubles = e.type == ValueType::kDouble;
      const ValueType as = e.op == Operator::kDiv ? ValueType::kDouble : e.type;
      emit(a, as);
      emit(b, as);
      switch (e.op) {
        case Operator::kAdd:
          push(doubles ? Opcode::kAddD : Opcode::kAddI);
          break;
        case Operator::kSub:
          push(doubles ? Opcode::kSubD : Opcode::kSubI);
          break;
        case Operator::kMul:
          push(doubles ? Opcode::kMulD : Opcode::kMulI);
          break;
        case Operator::kDiv:
          push(Opcode::kDivD);
          break;
        default:
          push(doubles ? Opcode::kPowD : Opcode::kPowI);
          break;
      }
      depth.add(-1);
      return;
    }
    case ExprKind::kFunction: {
      switch (e.function) {
        case Function::kMin:
        case Function::kMax: {
          const bool doubles = e.type == ValueType::kDouble;
          const Opcode op = e.function == Function::kMin ? (doubles ? Opcode::kMinD : Opcode::kMinI)
                                                         : (doubles ? Opcode::kMaxD : Opcode::kMaxI);
          emit(e.operands[0], e.type);
          for (std::size_t i = 1; i < e.operands.size(); ++i) {
            emit(e.operands[i], e.type);
            push(op);
            depth.add(-1);
          }
          return;
        }
        case Function::kFloor:
        case Function::kCeil:
        case Function::kRound:
          emit(e.operands[0], ValueType::kDouble);
          push(e.function == Function::kFloor  ? Opcode::kFloor
               : e.function == Function::kCeil ? Opcode::kCeil
                                               : Opcode::kRound);
          return;
        case Function::kPow: {
          const ValueType as = e.type;
          emit(e.operands[0], as);
          emit(e.operands[1], as);
          push(as == ValueType::kDouble ? Opcode::kPowD : Opcode::kPowI);
          depth.add(-1);
          return;
        }
        case Function::kMod:
          emit(e.operands[0], ValueType::kInt);
          emit(e.operands[1], ValueType::kInt);
          push(Opcode::kModI);
          depth.add(-1);
          return;
        case Function::kLog:
          emit(e.operands[0], ValueType::kDouble);
          emit(e.operands[1], ValueType::kDouble);
          push(Opcode::kLogD);
          depth.add(-1);
          return;
      }
      return;
    }
    default:
      // Constants, identifiers and labels are gone after folding; a leftover would be a bug of the caller.
      push(Opcode::kPushInt);
      depth.add(1);
      return;
  }
}

bool Program::run(const std::int32_t* state, Slot& out) const noexcept {
  Slot inline_stack[kInlineStack];
  std::vector<Slot> heap_stack;
  Slot* stack = inline_stack;
  if (depth_.max > kInlineStack) {
    try {
      heap_stack.resize(depth_.max);
    } catch (...) {
      return false;
    }
    stack = heap_stack.data();
  }
  std::uint32_t top = 0;  // number of values on the stack
  const Instruction* code = code_.data();
  const auto n = static_cast<std::uint32_t>(code_.size());
  for (std::uint32_t pc = 0; pc < n; ++pc) {
    const Instruction& in = code[pc];
    switch (in.op) {
      case Opcode::kPushInt:
      case Opcode::kPushDouble:
        stack[top++] = in.imm;
        break;
      case Opcode::kTable: {
        const Slot* table = tables_.data() + in.imm.i;
        stack[top++] = table[1 + (state[in.a] - table[0].i)];
        break;
      }
      case Opcode::kLoad:
        stack[top++].i = state[in.a];
        break;
      case Opcode::kToDouble:
        stack[top - 1].d = static_cast<double>(stack[top - 1].i);
        break;
      case Opcode::kPop:
        --top;
        break;
      case Opcode::kNot:
        stack[top - 1].i = stack[top - 1].i == 0 ? 1 : 0;
        break;
      case Opcode::kNegI: {
        const std::int64_t v = -stack[top - 1].i;
        if (v > kIntMax) return false;
        stack[top - 1].i = v;
        break;
      }
      case Opcode::kNegD:
        stack[top - 1].d = -stack[top - 1].d;
        break;
      case Opcode::kAddI:
      case Opcode::kSubI:
      case Opcode::kMulI: {
        const std::int64_t x = stack[top - 2].i, y = stack[top - 1].i;
        const std::int64_t v = in.op == Opcode::kAddI ? x + y : in.op == Opcode::kSubI ? x - y : x * y;
        if (v < kIntMin || v > kIntMax) return false;
        stack[--top - 1].i = v;
        break;
      }
      case Opcode::kAddD:
        stack[top - 2].d += stack[top - 1].d;
        --top;
        break;
      case Opcode::kSubD:
        stack[top - 2].d -= stack[top - 1].d;
        --top;
        break;
      case Opcode::kMulD:
        stack[top - 2].d *= stack[top - 1].d;
        --top;
        break;
      case Opcode::kDivD:
        stack[top - 2].d /= stack[top - 1].d;
        --top;
        break;
      case Opcode::kEqI:
        stack[top - 2].i = stack[top - 2].i == stack[top - 1].i;
        --top;
        break;
      case Opcode::kNeI:
        stack[top - 2].i = stack[top - 2].i != stack[top - 1].i;
        --top;
        break;
      case Opcode::kLtI:
        stack[top - 2].i = stack[top - 2].i < stack[top - 1].i;
        --top;
        break;
      case Opcode::kLeI:
        stack[top - 2].i = stack[top - 2].i <= stack[top - 1].i;
        --top;
        break;
      case Opcode::kGtI:
        stack[top - 2].i = stack[top - 2].i > stack[top - 1].i;
        --top;
        break;
      case Opcode::kGeI:
        stack[top - 2].i = stack[top - 2].i >= stack[top - 1].i;
        --top;
        break;
      case Opcode::kEqD:
        stack[top - 2].i = stack[top - 2].d == stack[top - 1].d;
        --top;
        break;
      case Opcode::kNeD:
        stack[top - 2].i = stack[top - 2].d != stack[top - 1].d;
        --top;
        break;
      case Opcode::kLtD:
        stack[top - 2].i = stack[top - 2].d < stack[top - 1].d;
        --top;
        break;
      case Opcode::kLeD:
        stack[top - 2].i = stack[top - 2].d <= stack[top - 1].d;
        --top;
        break;
      case Opcode::kGtD:
        stack[top - 2].i = stack[top - 2].d > stack[top - 1].d;
        --top;
        break;
      case Opcode::kGeD:
        stack[top - 2].i = stack[top - 2].d >= stack[top - 1].d;
        --top;
        break;
      case Opcode::kVarEqImm:
        stack[top++].i = state[in.a] == in.imm.i;
        break;
      case Opcode::kVarNeImm:
        stack[top++].i = state[in.a] != in.imm.i;
        break;
      case Opcode::kVarLtImm:
        stack[top++].i = state[in.a] < in.imm.i;
        break;
      case Opcode::kVarLeImm:
        stack[top++].i = state[in.a] <= in.imm.i;
        break;
      case Opcode::kVarGtImm:
        stack[top++].i = state[in.a] > in.imm.i;
        break;
      case Opcode::kVarGeImm:
        stack[top++].i = state[in.a] >= in.imm.i;
        break;
      case Opcode::kJump:
        pc = in.a - 1;
        break;
      case Opcode::kJumpIfFalse:
        if (stack[--top].i == 0) pc = in.a - 1;
        break;
      case Opcode::kJumpIfFalseKeep:
        if (stack[top - 1].i == 0)
          pc = in.a - 1;
        else
          --top;
        break;
      case Opcode::kJumpIfTrueKeep:
        if (stack[top - 1].i != 0)
          pc = in.a - 1;
        else
          --top;
        break;
      case Opcode::kMinI:
        stack[top - 2].i = stack[top - 1].i < stack[top - 2].i ? stack[top - 1].i : stack[top - 2].i;
        --top;
        break;
      case Opcode::kMaxI:
        stack[top - 2].i = stack[top - 1].i > stack[top - 2].i ? stack[top - 1].i : stack[top - 2].i;
        --top;
        break;
      case Opcode::kMinD:
      case Opcode::kMaxD: {
        const double x = stack[top - 2].d, y = stack[top - 1].d;
        double r;
        if (std::isnan(x) || std::isnan(y))
          r = std::numeric_limits<double>::quiet_NaN();
        else if (in.op == Opcode::kMinD)
          r = (y < x || (y == x && std::signbit(y))) ? y : x;
        else
          r = (y > x || (y == x && !std::signbit(y))) ? y : x;
        stack[--top - 1].d = r;
        break;
      }
      case Opcode::kFloor:
      case Opcode::kCeil:
      case Opcode::kRound: {
        const double x = stack[top - 1].d;
        double r;
        if (in.op == Opcode::kFloor)
          r = std::floor(x);
        else if (in.op == Opcode::kCeil)
          r = std::ceil(x);
        else {
          const double f = std::floor(x);
          r = x - f >= 0.5 ? f + 1.0 : f;
        }
        if (!(r >= static_cast<double>(kIntMin) && r <= static_cast<double>(kIntMax))) return false;
        stack[top - 1].i = static_cast<std::int64_t>(r);
        break;
      }
      case Opcode::kPowI: {
        const std::int64_t base = stack[top - 2].i, exponent = stack[top - 1].i;
        if (exponent < 0) return false;
        const double p = std::pow(static_cast<double>(base), static_cast<double>(exponent));
        if (!(p >= static_cast<double>(kIntMin) && p <= static_cast<double>(kIntMax))) return false;
        stack[--top - 1].i = static_cast<std::int64_t>(p);
        break;
      }
      case Opcode::kPowD:
        stack[top - 2].d = std::pow(stack[top - 2].d, stack[top - 1].d);
        --top;
        break;
      case Opcode::kModI: {
        const std::int64_t x = stack[top - 2].i, y = stack[top - 1].i;
        if (y <= 0) return false;
        const std::int64_t r = x % y;
        stack[--top - 1].i = r < 0 ? r + y : r;
        break;
      }
      case Opcode::kLogD: {
        const double x = stack[top - 2].d, b = stack[top - 1].d;
        stack[--top - 1].d = (b <= 0.0 || b == 1.0 || std::isinf(b) || std::isnan(b))
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::log(x) / std::log(b);
        break;
      }
    }
  }
  out = stack[0];
  return true;
}

}  // namespace carepath::mdp::prism::detail
