#pragma once

#include <optional>
#include <span>
#include <string>

#include "lang/ast.h"
#include "lang/diagnostic.h"
#include "lang/interner.h"
#include "lang/value.h"
#include "scene/scene.h"

// The language's operations on values, shared by the checker (to fold constants) and the
// interpreter (to run), so that both agree to the bit and report the same errors.
namespace lancer::lang {

struct EvalError {
  DiagnosticKind kind;
  std::string message;
};

// Built-in function signatures: argument count and result type for given argument types
// (kError when the argument types do not fit).
bool IsBuiltinFunction(Symbol name);
int BuiltinArity(Symbol name);
Type BuiltinResultType(Symbol name, std::span<const Type> arguments);

std::optional<EvalError> ApplyUnary(Operator op, const Value& operand, Value& result);
std::optional<EvalError> ApplyBinary(Operator op, const Value& left, const Value& right,
                                     Value& result);
// The arithmetic of ApplyBinary on plain numbers ('+', '-', '*', '/'; '/' on doubles only),
// with its errors: for the interpreter's paths that keep numbers out of Values.
std::optional<EvalError> ApplyFloatArithmetic(Operator op, double a, double b, double& answer);
std::optional<EvalError> ApplyIntegerArithmetic(Operator op, std::int64_t a, std::int64_t b,
                                                std::int64_t& answer);
// floor, ceil or round (`name`) of a 'flottant', as an 'entier'; an error past 64 bits.
std::optional<EvalError> RoundToInteger(Symbol name, const Interner& interner, double x,
                                        std::int64_t& answer);
std::optional<EvalError> CallBuiltin(Symbol name, const Interner& interner,
                                     std::span<const Value> arguments, Value& result);
// Vectors and the built-ins added after the seed's (operations_vector.cpp).
// The type of `left op right` when one side is a 'vecteur' (kError when it has none).
Type VectorBinaryType(Operator op, Type left, Type right);
std::optional<EvalError> ApplyVectorBinary(Operator op, const Value& left, const Value& right,
                                           Value& result);
// The type the argument `index` of a built-in function must have: kFloat (a number) or kVector.
Type BuiltinParameterType(Symbol name, int index);
std::optional<EvalError> CallVectorBuiltin(Symbol name, std::span<const Value> arguments,
                                           Value& result);
// Uniform in [0, 1), a function of the seed's value only (random(3) == random(3.0)).
double RandomOf(const Value& seed);

// The spelling of an operator in messages: "'+'", "'and'".
std::string OperatorSpelling(Operator op);

// The allowed range of one value of a property; nullopt when `value` fits.
std::optional<EvalError> CheckPropertyValue(ObjectKind kind, Symbol property,
                                            const Interner& interner, double value);
std::optional<EvalError> CheckAmbientValue(double value);
std::optional<EvalError> CheckScaleFactor(double value);

// One property with its values already evaluated and checked.
struct PropertyValues {
  Symbol name;
  std::uint8_t count;
  double values[3];
};

// An error about how a block's properties go together, at the property it names.
struct PropertyError {
  EvalError error;
  Symbol property;
};
// The rules between properties of one block (a spot light's 'falloff' at least its 'angle', a
// camera whose 'look_at' is not its 'position', …); nullopt when they hold.
std::optional<PropertyError> CheckCombination(ObjectKind kind,
                                              std::span<const PropertyValues> properties);

// The span of the values of property `name` of the block (its keyword when not given).
Span PropertySpan(const ObjectExpr& object, Symbol name);

// Builds a shape or light from checked property values (texture defaults apply).
Object BuildObject(ObjectKind kind, std::span<const PropertyValues> properties);
// A colour that reads as POV-Ray's 0..1 scale: every component within 0..1, and some
// fractional or the largest exactly 1 (black, 0, 0, 0, is meant as it is).
bool LooksLikeUnitColour(const double rgb[3]);
// True when every point of the shape is behind the camera's eye (a plane or a light never is;
// neither is anything for a camera that sees all around, angle >= pi).
struct ViewPlane {
  Vec3 eye;
  Vec3 forward;  // unit
  bool sees_all_around;
};
ViewPlane ViewPlaneOf(const scene::Camera& camera);
bool BehindCamera(const Object& object, const ViewPlane& view);
scene::Camera BuildCamera(std::span<const PropertyValues> properties);
// Applies a transformation to an object into `result`; `by` holds 3 values (1 for scale),
// checked. An error when the transformed shape leaves the range of stored geometry (a
// coordinate or a size that float cannot hold, or an infinity).
std::optional<EvalError> ApplyTransform(TransformKind kind, const Object& object,
                                        std::span<const double> by, Object& result);

}  // namespace lancer::lang
