#include "lang/number_program.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "lang/interner.h"

namespace lancer::lang {
namespace {

constexpr int kMaxDepth = NumberProgram::kMaxDepth;
// How far the Value and Local forms of an operation are from its stack form (NumberOp).
constexpr int kValueForm =
    static_cast<int>(NumberOp::kAddFloatValue) - static_cast<int>(NumberOp::kAddFloat);
constexpr int kLocalForm =
    static_cast<int>(NumberOp::kAddFloatLocal) - static_cast<int>(NumberOp::kAddFloat);
static_assert(kValueForm == 7 && kLocalForm == 14);
static_assert(static_cast<int>(NumberOp::kMultiplyIntLocal) ==
              static_cast<int>(NumberOp::kMultiplyInt) + kLocalForm);

class Compiler {
 public:
  // Appends the steps that make expr's value (of expr's type) the running value, the one
  // before it pushed on the stack.
  bool Emit(const Expr& expr) {
    if (expr.type != Type::kInt && expr.type != Type::kFloat) return false;
    const bool integer = expr.type == Type::kInt;
    if (expr.constant)
      return Push(ConstantStep(integer ? NumberOp::kInt : NumberOp::kFloat, expr, integer));
    switch (expr.kind) {
      case ExprKind::kName:
        return Push({integer ? NumberOp::kLocalInt : NumberOp::kLocalNumber,
                     static_cast<const NameExpr&>(expr).slot.index});
      case ExprKind::kUnary: {
        const auto& unary = static_cast<const UnaryExpr&>(expr);
        if (unary.op != Operator::kNegate || unary.operand->type != expr.type) return false;
        if (!Emit(*unary.operand)) return false;
        steps_.push_back({integer ? NumberOp::kNegateInt : NumberOp::kNegateFloat});
        ++operations_;
        return true;
      }
      case ExprKind::kBinary: {
        const auto& binary = static_cast<const BinaryExpr&>(expr);
        int op;  // the stack form; + 7: the Value form, + 14: the Local form
        switch (binary.op) {
          case Operator::kAdd:
            op = static_cast<int>(integer ? NumberOp::kAddInt : NumberOp::kAddFloat);
            break;
          case Operator::kSubtract:
            op = static_cast<int>(integer ? NumberOp::kSubtractInt : NumberOp::kSubtractFloat);
            break;
          case Operator::kMultiply:
            op = static_cast<int>(integer ? NumberOp::kMultiplyInt : NumberOp::kMultiplyFloat);
            break;
          case Operator::kDivide:
            if (integer) return false;  // '/' gives a 'flottant'
            op = static_cast<int>(NumberOp::kDivideFloat);
            break;
          default:
            return false;
        }
        // An 'entier' operation has two 'entier' operands; a 'flottant' one takes either.
        const Expr& right = *binary.right;
        if (!Operand(*binary.left, integer)) return false;
        ++operations_;
        if (integer && right.type != Type::kInt) return false;
        if (right.type != Type::kInt && right.type != Type::kFloat) return false;
        if (right.constant) {
          steps_.push_back(ConstantStep(static_cast<NumberOp>(op + kValueForm), right, integer));
          return true;
        }
        if (right.kind == ExprKind::kName) {
          steps_.push_back({static_cast<NumberOp>(op + kLocalForm),
                            static_cast<const NameExpr&>(right).slot.index});
          return true;
        }
        if (!Operand(right, integer)) return false;
        steps_.push_back({static_cast<NumberOp>(op)});
        --depth_;
        return true;
      }
      case ExprKind::kCall: {
        const auto& call = static_cast<const CallExpr&>(expr);
        const bool rounding =
            call.name == kSymFloor || call.name == kSymCeil || call.name == kSymRound;
        if (!integer || call.procedure || call.arguments.size != 1 || !rounding) return false;
        const Expr& argument = *call.arguments[0];
        if (!Emit(argument)) return false;
        if (argument.type == Type::kInt) return true;  // rounding an 'entier' keeps it
        ++operations_;
        steps_.push_back({call.name == kSymFloor  ? NumberOp::kFloor
                          : call.name == kSymCeil ? NumberOp::kCeil
                                                  : NumberOp::kRound});
        return true;
      }
      default:
        return false;
    }
  }

  int operations() const { return operations_; }

  const NumberProgram* Finish(Arena& arena) const {
    auto* steps = arena.MakeArray<NumberStep>(steps_.size());
    std::copy(steps_.begin(), steps_.end(), steps);
    auto* program = arena.Make<NumberProgram>();
    program->steps = steps;
    program->size = static_cast<std::uint32_t>(steps_.size());
    return program;
  }

 private:
  // A step of `op` carrying a constant's value, as an 'entier' (integer) or a 'flottant'.
  static NumberStep ConstantStep(NumberOp op, const Expr& constant, bool integer) {
    NumberStep step{op};
    if (integer) {
      step.value.integer = constant.constant->integer;
    } else {
      step.value.number = constant.constant->AsNumber();
    }
    return step;
  }
  bool Push(NumberStep step) {
    steps_.push_back(step);
    return ++depth_ <= kMaxDepth;
  }
  // An operand of an operation of 'entier's (integer) or of 'flottant's.
  bool Operand(const Expr& operand, bool integer) {
    if (!integer && operand.constant && operand.type == Type::kInt) {
      NumberStep step{NumberOp::kFloat};
      step.value.number = operand.constant->AsNumber();  // kInt then kToFloat, in one step
      return Push(step);
    }
    if (!Emit(operand)) return false;
    if (integer) return operand.type == Type::kInt;
    if (operand.type == Type::kInt) steps_.push_back({NumberOp::kToFloat});
    return true;
  }

  std::vector<NumberStep> steps_;
  int depth_ = 0;
  int operations_ = 0;  // arithmetic operations (not pushes, nor kToFloat)
};

}  // namespace

const NumberProgram* CompileNumber(const Expr& expr, Arena& arena) {
  Compiler compiler;
  // One operation on constants and locals: the tree walk reads its operands in place
  // (Interpreter::LeafNumber), and the call to a program would cost more than it saves.
  if (!compiler.Emit(expr) || compiler.operations() < 2) return nullptr;
  return compiler.Finish(arena);
}

bool RunNumber(const NumberProgram& program, const Value* frame, Number* answer) {
  Number stack[kMaxDepth + 1];  // the first push stores the initial running value
  int top = -1;
  Number running{};
  bool fine = true;
  const auto push = [&](Number value) {
    stack[++top] = running;
    running = value;
  };
  // The tree walk's operations (interpreter_numbers.cpp: TryFloat, TryInteger, TryRound), a
  // failure noted and the run carried on to its end (its answer is then not used).
  const auto floats = [&](double a, double b, auto operation, bool divide) {
    const double result = operation(a, b);
    fine &= std::isfinite(result) && !(divide && b == 0);
    running.number = result;
  };
  const auto integers = [&](std::int64_t a, std::int64_t b, auto operation) {
    std::int64_t result;
    fine &= !operation(a, b, &result);
    running.integer = result;
  };
  const auto round = [&](double rounded) {
    const bool fits = std::fabs(rounded) < 9.0e18;  // RoundToInteger has the exact limit
    fine &= fits;
    running.integer = fits ? static_cast<std::int64_t>(rounded) : 0;
  };
  const auto add = [](double a, double b) { return a + b; };
  const auto subtract = [](double a, double b) { return a - b; };
  const auto multiply = [](double a, double b) { return a * b; };
  const auto divide = [](double a, double b) { return a / b; };
  const auto add_int = [](std::int64_t a, std::int64_t b, std::int64_t* r) {
    return __builtin_add_overflow(a, b, r);
  };
  const auto subtract_int = [](std::int64_t a, std::int64_t b, std::int64_t* r) {
    return __builtin_sub_overflow(a, b, r);
  };
  const auto multiply_int = [](std::int64_t a, std::int64_t b, std::int64_t* r) {
    return __builtin_mul_overflow(a, b, r);
  };
  for (const NumberStep *step = program.steps, *end = step + program.size; step != end; ++step) {
    // The left operand and the right one of each form of an operation.
    const double x = running.number;
    const std::int64_t n = running.integer;
    switch (step->op) {
      case NumberOp::kFloat:
      case NumberOp::kInt:
        push(step->value);
        break;
      case NumberOp::kLocalNumber:
        push({.number = frame[step->slot].AsNumber()});
        break;
      case NumberOp::kLocalInt:
        push({.integer = frame[step->slot].integer});
        break;
      case NumberOp::kToFloat:
        running.number = static_cast<double>(n);
        break;
      case NumberOp::kAddFloat:
        floats(stack[top--].number, x, add, false);
        break;
      case NumberOp::kSubtractFloat:
        floats(stack[top--].number, x, subtract, false);
        break;
      case NumberOp::kMultiplyFloat:
        floats(stack[top--].number, x, multiply, false);
        break;
      case NumberOp::kDivideFloat:
        floats(stack[top--].number, x, divide, true);
        break;
      case NumberOp::kAddInt:
        integers(stack[top--].integer, n, add_int);
        break;
      case NumberOp::kSubtractInt:
        integers(stack[top--].integer, n, subtract_int);
        break;
      case NumberOp::kMultiplyInt:
        integers(stack[top--].integer, n, multiply_int);
        break;
      case NumberOp::kAddFloatValue:
        floats(x, step->value.number, add, false);
        break;
      case NumberOp::kSubtractFloatValue:
        floats(x, step->value.number, subtract, false);
        break;
      case NumberOp::kMultiplyFloatValue:
        floats(x, step->value.number, multiply, false);
        break;
      case NumberOp::kDivideFloatValue:
        floats(x, step->value.number, divide, true);
        break;
      case NumberOp::kAddIntValue:
        integers(n, step->value.integer, add_int);
        break;
      case NumberOp::kSubtractIntValue:
        integers(n, step->value.integer, subtract_int);
        break;
      case NumberOp::kMultiplyIntValue:
        integers(n, step->value.integer, multiply_int);
        break;
      case NumberOp::kAddFloatLocal:
        floats(x, frame[step->slot].AsNumber(), add, false);
        break;
      case NumberOp::kSubtractFloatLocal:
        floats(x, frame[step->slot].AsNumber(), subtract, false);
        break;
      case NumberOp::kMultiplyFloatLocal:
        floats(x, frame[step->slot].AsNumber(), multiply, false);
        break;
      case NumberOp::kDivideFloatLocal:
        floats(x, frame[step->slot].AsNumber(), divide, true);
        break;
      case NumberOp::kAddIntLocal:
        integers(n, frame[step->slot].integer, add_int);
        break;
      case NumberOp::kSubtractIntLocal:
        integers(n, frame[step->slot].integer, subtract_int);
        break;
      case NumberOp::kMultiplyIntLocal:
        integers(n, frame[step->slot].integer, multiply_int);
        break;
      case NumberOp::kNegateFloat:
        running.number = -x;
        break;
      case NumberOp::kNegateInt: {
        const bool fits = n != std::numeric_limits<std::int64_t>::min();
        fine &= fits;
        running.integer = fits ? -n : 0;
        break;
      }
      case NumberOp::kFloor:
        round(std::floor(x));
        break;
      case NumberOp::kCeil:
        round(std::ceil(x));
        break;
      case NumberOp::kRound:
        round(std::round(x));
        break;
    }
  }
  *answer = running;
  return fine;
}

}  // namespace lancer::lang
