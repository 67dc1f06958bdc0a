// Numbers evaluated without a Value on the way: the arithmetic of a scene's positions and
// colours (a `for` loop's, a recursion's) stays in registers. The static type of every
// expression is known (the checker's), so an 'entier' expression is evaluated as one and a
// 'flottant' one as a double; what these paths do not know goes through Evaluate.
#include <cmath>

#include "lang/interpreter.h"
#include "lang/number_program.h"
#include "lang/operations.h"

namespace lancer::lang {
namespace {

bool IsArithmetic(Operator op) {
  return op == Operator::kAdd || op == Operator::kSubtract || op == Operator::kMultiply ||
         op == Operator::kDivide;
}

bool IsRounding(const CallExpr& call) {
  return !call.procedure && call.arguments.size == 1 &&
         (call.name == kSymFloor || call.name == kSymCeil || call.name == kSymRound);
}

// The arithmetic of ApplyFloatArithmetic and ApplyIntegerArithmetic where it succeeds, inline;
// false sends the caller to them for the error.
inline bool TryFloat(Operator op, double a, double b, double& answer) {
  answer = op == Operator::kAdd        ? a + b
           : op == Operator::kSubtract ? a - b
           : op == Operator::kMultiply ? a * b
                                       : a / b;
  return std::isfinite(answer) && !(op == Operator::kDivide && b == 0);
}
inline bool TryInteger(Operator op, std::int64_t a, std::int64_t b, std::int64_t& answer) {
  return !(op == Operator::kAdd        ? __builtin_add_overflow(a, b, &answer)
           : op == Operator::kSubtract ? __builtin_sub_overflow(a, b, &answer)
                                       : __builtin_mul_overflow(a, b, &answer));
}
inline bool TryRound(Symbol name, double x, std::int64_t& answer) {
  const double rounded = name == kSymFloor  ? std::floor(x)
                         : name == kSymCeil ? std::ceil(x)
                                            : std::round(x);
  if (!(std::fabs(rounded) < 9.0e18)) return false;  // RoundToInteger has the exact limit
  answer = static_cast<std::int64_t>(rounded);
  return true;
}

}  // namespace

// The errors, out of the way of the arithmetic (small frames for the recursion above).
void Interpreter::FailArithmetic(Operator op, double a, double b, Span span) {
  double answer;
  if (auto error = ApplyFloatArithmetic(op, a, b, answer)) Fail(error->kind, span, error->message);
}
void Interpreter::FailArithmetic(Operator op, std::int64_t a, std::int64_t b, Span span) {
  std::int64_t answer;
  if (auto error = ApplyIntegerArithmetic(op, a, b, answer)) {
    Fail(error->kind, span, error->message);
  }
}
void Interpreter::FailRounding(const CallExpr& call, double x) {
  std::int64_t answer;
  if (auto error = RoundToInteger(call.name, interner_, x, answer)) {
    Fail(error->kind, call.span, error->message);
  }
}

// The leaves of arithmetic (a constant, a local), read in place: half the nodes of a scene's
// arithmetic, each a call otherwise. They cannot fail. As EvaluateNumber and EvaluateInteger
// read them.
inline bool Interpreter::LeafNumber(const Expr& expr, double& value) const {
  if (expr.constant) {
    value = expr.constant->AsNumber();
    return true;
  }
  if (expr.kind != ExprKind::kName) return false;
  const Value& local = stack_[frame_base_ + static_cast<const NameExpr&>(expr).slot.index];
  if (expr.type == Type::kInt) {
    value = static_cast<double>(local.integer);
    return true;
  }
  if (expr.type != Type::kFloat) return false;
  value = local.AsNumber();
  return true;
}

inline bool Interpreter::LeafInteger(const Expr& expr, std::int64_t& value) const {
  if (expr.constant) {
    value = expr.constant->integer;
    return true;
  }
  if (expr.kind != ExprKind::kName) return false;
  value = stack_[frame_base_ + static_cast<const NameExpr&>(expr).slot.index].integer;
  return true;
}

double Interpreter::EvaluateNumber(const Expr& expr) {
  if (expr.constant) return expr.constant->AsNumber();
  // Its program, where it has one; where that fails, the walk below reports the error.
  Number answer;
  if (expr.program && RunNumber(*expr.program, stack_.data() + frame_base_, &answer))
    return expr.type == Type::kInt ? static_cast<double>(answer.integer) : answer.number;
  if (expr.type == Type::kInt) return static_cast<double>(EvaluateInteger(expr));
  if (expr.type != Type::kFloat) return Evaluate(expr).AsNumber();
  switch (expr.kind) {
    case ExprKind::kName:
      // AsNumber: a 'flottant' parameter may hold the 'entier' it was called with.
      return stack_[frame_base_ + static_cast<const NameExpr&>(expr).slot.index].AsNumber();
    case ExprKind::kUnary:
      // The only unary operator of a 'flottant' is '-', which cannot fail.
      return -EvaluateNumber(*static_cast<const UnaryExpr&>(expr).operand);
    case ExprKind::kBinary: {
      const auto& binary = static_cast<const BinaryExpr&>(expr);
      if (!IsArithmetic(binary.op)) break;
      double a, b;
      if (!LeafNumber(*binary.left, a)) {
        a = EvaluateNumber(*binary.left);
        if (failure_) return 0;
      }
      if (!LeafNumber(*binary.right, b)) {
        b = EvaluateNumber(*binary.right);
        if (failure_) return 0;
      }
      double answer = 0;
      if (TryFloat(binary.op, a, b, answer)) return answer;
      FailArithmetic(binary.op, a, b, expr.span);
      return 0;
    }
    default:
      break;
  }
  return Evaluate(expr).AsNumber();
}

std::int64_t Interpreter::EvaluateInteger(const Expr& expr) {
  if (expr.constant) return expr.constant->integer;
  Number answer;
  if (expr.program && RunNumber(*expr.program, stack_.data() + frame_base_, &answer))
    return answer.integer;
  switch (expr.kind) {
    case ExprKind::kName:
      return stack_[frame_base_ + static_cast<const NameExpr&>(expr).slot.index].integer;
    case ExprKind::kBinary: {
      // An 'entier' operation has two 'entier' operands ('/' gives a 'flottant').
      const auto& binary = static_cast<const BinaryExpr&>(expr);
      if (!IsArithmetic(binary.op)) break;
      std::int64_t a, b;
      if (!LeafInteger(*binary.left, a)) {
        a = EvaluateInteger(*binary.left);
        if (failure_) return 0;
      }
      if (!LeafInteger(*binary.right, b)) {
        b = EvaluateInteger(*binary.right);
        if (failure_) return 0;
      }
      std::int64_t answer = 0;
      if (TryInteger(binary.op, a, b, answer)) return answer;
      FailArithmetic(binary.op, a, b, expr.span);
      return 0;
    }
    case ExprKind::kCall: {
      const auto& call = static_cast<const CallExpr&>(expr);
      if (!IsRounding(call)) break;
      const Expr& argument = *call.arguments[0];
      if (argument.type == Type::kInt) return EvaluateInteger(argument);
      double x;
      if (!LeafNumber(argument, x)) {
        x = EvaluateNumber(argument);
        if (failure_) return 0;
      }
      std::int64_t answer = 0;
      if (TryRound(call.name, x, answer)) return answer;
      FailRounding(call, x);
      return 0;
    }
    default:
      break;
  }
  return Evaluate(expr).integer;
}

}  // namespace lancer::lang
