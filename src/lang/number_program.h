#pragma once

// Arithmetic compiled once, run many times: the checker turns each numeric expression whose
// every node is arithmetic on numbers ('+', '-', '*', '/', unary '-', floor, ceil, round, the
// constants and the locals of the frame) into a short program of steps on a stack, and the
// interpreter runs that program in one loop instead of walking the tree (a `for` loop's
// positions and colours: the same nodes, evaluated once per iteration). The program computes
// exactly what the tree walk computes (interpreter_numbers.cpp), operation for operation, in
// the same order and the same types. It does not report errors: where an operation would fail
// (an 'entier' overflow, a division by zero, a result that is not finite, a rounding out of
// range) the run says so, and the interpreter evaluates the expression by walking its tree,
// which reports the error as it always has.

#include <cstdint>

#include "base/arena.h"
#include "lang/ast.h"
#include "lang/value.h"

namespace lancer::lang {

// The running value is held apart from the stack (an accumulator): a step that pushes puts
// the running value on the stack and takes its own; an operation takes its left operand from
// the stack and its right one from the running value, or from the step itself ("Value": a
// constant, of the operation's type) or from a local ("Local": the most common operands, one
// step each, the stack untouched).
enum class NumberOp : std::uint8_t {
  kFloat,        // push the step's 'flottant'
  kInt,          // push the step's 'entier'
  kLocalNumber,  // push local `slot` as a 'flottant' (a 'flottant' parameter may hold an 'entier')
  kLocalInt,     // push local `slot`, an 'entier'
  kToFloat,      // the running 'entier', as a 'flottant'
  kAddFloat,
  kSubtractFloat,
  kMultiplyFloat,
  kDivideFloat,
  kAddInt,
  kSubtractInt,
  kMultiplyInt,
  kAddFloatValue,
  kSubtractFloatValue,
  kMultiplyFloatValue,
  kDivideFloatValue,
  kAddIntValue,
  kSubtractIntValue,
  kMultiplyIntValue,
  kAddFloatLocal,  // the local read as kLocalNumber reads it
  kSubtractFloatLocal,
  kMultiplyFloatLocal,
  kDivideFloatLocal,
  kAddIntLocal,
  kSubtractIntLocal,
  kMultiplyIntLocal,
  kNegateFloat,
  kNegateInt,
  kFloor,  // the running 'flottant', rounded to an 'entier'
  kCeil,
  kRound,
};

union Number {
  double number;
  std::int64_t integer;
};

struct NumberStep {
  NumberOp op;
  std::uint32_t slot = 0;  // the Local steps
  Number value{};          // kFloat, kInt and the Value steps
};

struct NumberProgram {
  const NumberStep* steps = nullptr;
  std::uint32_t size = 0;
  // The most values the stack holds at once (the running value apart).
  static constexpr int kMaxDepth = 16;
};

// The program of `expr` (checked), in `arena`; null when some node under it is not arithmetic
// on numbers, or its stack would pass kMaxDepth, or it makes fewer than two operations (one is
// as fast walked). Its answer has expr's type.
const NumberProgram* CompileNumber(const Expr& expr, Arena& arena);

// Runs the program on the locals of a frame: its answer in *answer ('entier' or 'flottant', as
// the expression's type), or false where one of its operations would fail (then *answer means
// nothing).
bool RunNumber(const NumberProgram& program, const Value* frame, Number* answer);

}  // namespace lancer::lang
