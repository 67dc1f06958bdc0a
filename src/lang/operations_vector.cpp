// The operations on vectors, and the built-in functions added after the seed's: dot, cross,
// length, normalize, random and noise.
#include <cmath>
#include <cstring>

#include "geometry/noise.h"
#include "lang/operations.h"

namespace lancer::lang {
namespace {

EvalError NotFiniteVector(const std::string& what) {
  return {DiagnosticKind::NotFinite, "the result of " + what + " is not a finite vector"};
}

bool Finite(const Value& v) {
  return std::isfinite(v.vector[0]) && std::isfinite(v.vector[1]) && std::isfinite(v.vector[2]);
}

std::uint64_t Mix(std::uint64_t x) {
  // splitmix64: every input bit moves every output bit.
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

double RandomOf(const Value& seed) {
  std::uint64_t bits;
  // An integral flottant is the same seed as the entier: random(3.0) == random(3).
  if (seed.type == Type::kInt) {
    bits = static_cast<std::uint64_t>(seed.integer);
  } else if (std::floor(seed.number) == seed.number && std::fabs(seed.number) < 9.2e18) {
    bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(seed.number));
  } else {
    std::memcpy(&bits, &seed.number, sizeof bits);
  }
  return static_cast<double>(Mix(Mix(bits)) >> 11) * 0x1.0p-53;
}

Type VectorBinaryType(Operator op, Type left, Type right) {
  const bool lv = left == Type::kVector, rv = right == Type::kVector;
  switch (op) {
    case Operator::kAdd:
    case Operator::kSubtract:
      return lv && rv ? Type::kVector : Type::kError;
    case Operator::kMultiply:
      return (lv && IsNumeric(right)) || (rv && IsNumeric(left)) ? Type::kVector : Type::kError;
    case Operator::kDivide:
      return lv && IsNumeric(right) ? Type::kVector : Type::kError;
    default:
      return Type::kError;
  }
}

std::optional<EvalError> ApplyVectorBinary(Operator op, const Value& left, const Value& right,
                                           Value& result) {
  result = Value::Vector(0, 0, 0);
  const bool lv = left.type == Type::kVector;
  for (int i = 0; i < 3; ++i) {
    const double a = lv ? left.vector[i] : left.AsNumber();
    const double b = right.type == Type::kVector ? right.vector[i] : right.AsNumber();
    switch (op) {
      case Operator::kAdd:
        result.vector[i] = a + b;
        break;
      case Operator::kSubtract:
        result.vector[i] = a - b;
        break;
      case Operator::kMultiply:
        result.vector[i] = a * b;
        break;
      default:
        if (b == 0) return EvalError{DiagnosticKind::DivisionByZero, "division by zero"};
        result.vector[i] = a / b;
        break;
    }
  }
  if (!Finite(result)) return NotFiniteVector(OperatorSpelling(op));
  return std::nullopt;
}

Type BuiltinParameterType(Symbol name, int) {
  switch (name) {
    case kSymDot:
    case kSymCross:
    case kSymLength:
    case kSymNormalize:
      return Type::kVector;
    default:
      return Type::kFloat;
  }
}

std::optional<EvalError> CallVectorBuiltin(Symbol name, std::span<const Value> arguments,
                                           Value& result) {
  const auto component = [&](int argument, int i) { return arguments[argument].vector[i]; };
  switch (name) {
    case kSymDot:
      result = Value::Float(component(0, 0) * component(1, 0) + component(0, 1) * component(1, 1) +
                            component(0, 2) * component(1, 2));
      break;
    case kSymCross:
      result = Value::Vector(component(0, 1) * component(1, 2) - component(0, 2) * component(1, 1),
                             component(0, 2) * component(1, 0) - component(0, 0) * component(1, 2),
                             component(0, 0) * component(1, 1) - component(0, 1) * component(1, 0));
      if (!Finite(result)) return NotFiniteVector("'cross'");
      return std::nullopt;
    case kSymLength:
      result = Value::Float(std::hypot(component(0, 0), component(0, 1), component(0, 2)));
      break;
    case kSymNormalize: {
      const double length = std::hypot(component(0, 0), component(0, 1), component(0, 2));
      if (length == 0) {
        return EvalError{DiagnosticKind::NotFinite,
                         "'normalize' needs a vector that is not zero, found [0, 0, 0]"};
      }
      result = Value::Vector(component(0, 0) / length, component(0, 1) / length,
                             component(0, 2) / length);
      return std::nullopt;
    }
    case kSymRandom:
      result = Value::Float(RandomOf(arguments[0]));
      return std::nullopt;
    case kSymNoise:
      result = Value::Float(
          PerlinNoise({arguments[0].AsNumber(), arguments[1].AsNumber(), arguments[2].AsNumber()}));
      return std::nullopt;
    default:
      return EvalError{DiagnosticKind::NotFinite, "internal error: unknown function"};
  }
  if (!std::isfinite(result.number)) {
    return EvalError{DiagnosticKind::NotFinite, "the result is not a finite number"};
  }
  return std::nullopt;
}

}  // namespace lancer::lang
