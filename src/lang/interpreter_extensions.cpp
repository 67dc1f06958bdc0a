// Running the extensions: 'for' loops, calls of user functions, vectors.
#include <cmath>

#include "base/big_stack.h"
#include "lang/interpreter.h"
#include "lang/operations.h"

namespace lancer::lang {
namespace {

// Stack kept free below the deepest call, as for procedure calls.
constexpr std::size_t kStackReserve = 256 * 1024;

}  // namespace

void Interpreter::FailZeroStep(const ForStmt& loop) {
  Fail(DiagnosticKind::LoopStepZero, loop.step->span,
       "the step of 'for' is 0: the loop would never end");
}

ForValues ValuesOf(Type type, const Value& from, const Value& to, const Value& step) {
  ForValues values;
  if (type == Type::kInt) {
    const std::int64_t first = from.integer, last = to.integer, stride = step.integer;
    values.integer = true;
    values.first_integer = first;
    values.stride_integer = stride;
    const auto magnitude = [](std::int64_t x) {
      return x < 0 ? 0 - static_cast<std::uint64_t>(x) : static_cast<std::uint64_t>(x);
    };
    if (stride > 0 ? first <= last : first >= last) {
      const std::uint64_t span =
          stride > 0 ? static_cast<std::uint64_t>(last) - static_cast<std::uint64_t>(first)
                     : static_cast<std::uint64_t>(first) - static_cast<std::uint64_t>(last);
      const std::uint64_t steps = span / magnitude(stride);
      // Every entier from the least to the greatest: one more than a 64-bit count holds, and
      // far more than any step limit lets run.
      values.count = steps == ~std::uint64_t{0} ? steps : steps + 1;
    }
    return values;
  }
  values.first = from.AsNumber();
  values.stride = step.AsNumber();
  const double last_k = std::floor((to.AsNumber() - values.first) / values.stride + 1e-9);
  if (last_k >= 0) {
    values.count = last_k < 0x1p64 ? static_cast<std::uint64_t>(last_k) : ~std::uint64_t{0};
    if (values.count != ~std::uint64_t{0}) ++values.count;
  }
  return values;
}

void Interpreter::ExecuteFor(const ForStmt& loop) {
  // At the top level, the loop's variables live in a frame of their own at the stack's base.
  // A loop whose header the parser could not read (reported there) ends its statement quietly.
  if (!loop.from || !loop.to) return Abandon();
  if (calls_.empty() && stack_.size() < loop.frame_size) stack_.resize(loop.frame_size);
  const Value from = Evaluate(*loop.from);
  if (failure_) return;
  const Value to = Evaluate(*loop.to);
  if (failure_) return;
  const Value step = loop.step ? Evaluate(*loop.step) : Value::Int(1);
  if (failure_) return;
  if (loop.type == Type::kInt ? step.integer == 0 : step.AsNumber() == 0) return FailZeroStep(loop);
  ForValues values = ValuesOf(loop.type, from, to, step);
  values.slot = frame_base_ + loop.slot.index;
  if (RunLoopInParallel(loop, values)) return;
  RunIterations(loop, values, 0, values.count);
}

void Interpreter::RunIterations(const ForStmt& loop, const ForValues& values, std::uint64_t begin,
                                std::uint64_t end) {
  for (std::uint64_t k = begin; k < end; ++k) {
    if (!Step(loop.span)) return;
    stack_[values.slot] = values.At(k);
    ExecuteBlock(loop.body);
    if (failure_ || returning_) return;
  }
}

Value Interpreter::CallFunction(const CallExpr& call) {
  const ProcDecl& function = *call.procedure;
  if (StackLeft() < kStackReserve) {
    FailTooDeep(call, /*out_of_stack=*/true);
    return {};
  }
  if (calls_.size() >= limits_.max_recursion_depth) {
    FailTooDeep(call, /*out_of_stack=*/false);
    return {};
  }
  const std::size_t base = stack_.size();
  stack_.resize(base + function.frame_size);
  for (std::uint32_t i = 0; i < call.arguments.size; ++i) {
    Value argument = Evaluate(*call.arguments[i]);
    if (failure_) {
      stack_.resize(base);
      return {};
    }
    if (function.parameters[i].type == Type::kFloat && argument.type == Type::kInt) {
      argument = Value::Float(static_cast<double>(argument.integer));
    }
    stack_[base + i] = std::move(argument);
  }
  const std::size_t saved_base = frame_base_;
  frame_base_ = base;
  calls_.push_back(&call);
  ExecuteBlock(function.body);
  calls_.pop_back();
  frame_base_ = saved_base;
  stack_.resize(base);
  if (failure_) return {};
  returning_ = false;
  Value result = std::move(return_value_);
  return_value_ = Value();
  if (function.result == Type::kFloat && result.type == Type::kInt) {
    result = Value::Float(static_cast<double>(result.integer));
  }
  return result;
}

std::optional<Diagnostic> Interpreter::EvaluateConstantCall(const CallExpr& call, Value& result) {
  result = CallFunction(call);
  return TakeConstantFailure();
}

std::optional<Diagnostic> Interpreter::EvaluateConstantBlock(const ObjectExpr& block,
                                                             Value& result) {
  result = EvaluateObject(block);
  return TakeConstantFailure();
}

std::optional<Diagnostic> Interpreter::TakeConstantFailure() {
  if (!failure_) return std::nullopt;
  std::optional<Diagnostic> failure = std::move(failure_);
  failure_.reset();
  abandoned_ = false;
  calls_.clear();
  stack_.clear();
  frame_base_ = 0;
  returning_ = false;
  return failure;
}

Value Interpreter::EvaluateBuiltin(const CallExpr& call) {
  Value arguments[3];
  for (std::uint32_t i = 0; i < call.arguments.size; ++i) {
    arguments[i] = Evaluate(*call.arguments[i]);
    if (failure_) return {};
  }
  Value result;
  if (auto error = CallBuiltin(call.name, interner_, {arguments, call.arguments.size}, result)) {
    Fail(error->kind, call.span, error->message);
  }
  return result;
}

Value Interpreter::EvaluateVector(const VectorExpr& vector) {
  double components[3];
  for (int i = 0; i < 3; ++i) {
    components[i] = EvaluateNumber(*vector.components[i]);
    if (failure_) return {};
  }
  return Value::Vector(components[0], components[1], components[2]);
}

bool Interpreter::EvaluateVectorInto(const Expr& expr, double* out) {
  const Value value = Evaluate(expr);
  if (failure_) return false;
  for (int k = 0; k < 3; ++k) out[k] = value.vector[k];
  return true;
}

}  // namespace lancer::lang
