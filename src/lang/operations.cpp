#include "lang/operations.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "geometry/rotation.h"
#include "lang/csg_values.h"
#include "scene/transform.h"

namespace lancer::lang {
namespace {

constexpr double kPi = 3.14159265358979323846;
// POV-Ray's spotlight defaults: radius 30 degrees, falloff 45 degrees.
constexpr double kDefaultSpotAngle = kPi / 6;
constexpr double kDefaultSpotFalloff = kPi / 4;
constexpr int kDefaultAreaSamples = 16;

EvalError NotFinite(const std::string& what) {
  return {DiagnosticKind::NotFinite, "the result of " + what + " is not a finite number"};
}

EvalError Overflow(const std::string& what) {
  return {DiagnosticKind::IntegerOverflow,
          "integer overflow in " + what + ": the result does not fit in 64 bits"};
}

bool ToInteger(double value, std::int64_t& out) {
  // 2^63 is exactly representable; anything at or past it does not fit.
  if (!(value >= -9223372036854775808.0 && value < 9223372036854775808.0)) return false;
  out = static_cast<std::int64_t>(value);
  return true;
}

}  // namespace

const char* TypeName(Type type) {
  switch (type) {
    case Type::kError:
      return "<error>";
    case Type::kInt:
      return "entier";
    case Type::kFloat:
      return "flottant";
    case Type::kBool:
      return "booleen";
    case Type::kObject:
      return "objet";
    case Type::kVoid:
      return "nothing";
    case Type::kString:
      return "chaine";
    case Type::kVector:
      return "vecteur";
  }
  return "?";
}

std::string FormatNumber(const Value& value) {
  if (value.type == Type::kInt) return std::to_string(value.integer);
  // The shortest text that reads back to the same double: 'kd 1.0000001' is never "found 1".
  char text[64];
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value.number);
  return std::string(text, end.ptr);
}

std::string OperatorSpelling(Operator op) {
  switch (op) {
    case Operator::kNegate:
      return "'-'";
    case Operator::kNot:
      return "'not'";
    case Operator::kAdd:
      return "'+'";
    case Operator::kSubtract:
      return "'-'";
    case Operator::kMultiply:
      return "'*'";
    case Operator::kDivide:
      return "'/'";
    case Operator::kEqual:
      return "'=='";
    case Operator::kNotEqual:
      return "'!='";
    case Operator::kLess:
      return "'<'";
    case Operator::kLessEqual:
      return "'<='";
    case Operator::kGreater:
      return "'>'";
    case Operator::kGreaterEqual:
      return "'>='";
    case Operator::kAnd:
      return "'and'";
    case Operator::kOr:
      return "'or'";
  }
  return "?";
}

bool IsBuiltinFunction(Symbol name) {
  return (name >= kFirstFunction && name < kEndFunctions) || name == kSymLength;
}

int BuiltinArity(Symbol name) {
  switch (name) {
    case kSymAtan2:
    case kSymPow:
    case kSymMin:
    case kSymMax:
    case kSymDot:
    case kSymCross:
      return 2;
    case kSymNoise:
      return 3;
    default:
      return 1;
  }
}

Type BuiltinResultType(Symbol name, std::span<const Type> arguments) {
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    if (!Accepts(BuiltinParameterType(name, static_cast<int>(i)), arguments[i]))
      return Type::kError;
  }
  switch (name) {
    case kSymCross:
    case kSymNormalize:
      return Type::kVector;
    case kSymFloor:
    case kSymCeil:
    case kSymRound:
      return Type::kInt;
    case kSymAbs:
      return arguments[0] == Type::kInt ? Type::kInt : Type::kFloat;
    case kSymMin:
    case kSymMax:
      return arguments[0] == Type::kInt && arguments[1] == Type::kInt ? Type::kInt : Type::kFloat;
    default:
      return Type::kFloat;
  }
}

std::optional<EvalError> ApplyUnary(Operator op, const Value& operand, Value& result) {
  if (op == Operator::kNot) {
    result = Value::Bool(!operand.boolean);
    return std::nullopt;
  }
  if (operand.type == Type::kVector) {
    result = Value::Vector(-operand.vector[0], -operand.vector[1], -operand.vector[2]);
    return std::nullopt;
  }
  if (operand.type == Type::kInt) {
    if (operand.integer == std::numeric_limits<std::int64_t>::min()) return Overflow("'-'");
    result = Value::Int(-operand.integer);
  } else {
    result = Value::Float(-operand.number);
  }
  return std::nullopt;
}

std::optional<EvalError> ApplyBinary(Operator op, const Value& left, const Value& right,
                                     Value& result) {
  switch (op) {
    case Operator::kAnd:
      result = Value::Bool(left.boolean && right.boolean);
      return std::nullopt;
    case Operator::kOr:
      result = Value::Bool(left.boolean || right.boolean);
      return std::nullopt;
    case Operator::kEqual:
    case Operator::kNotEqual: {
      bool equal;
      if (left.type == Type::kBool) {
        equal = left.boolean == right.boolean;
      } else if (left.type == Type::kInt && right.type == Type::kInt) {
        equal = left.integer == right.integer;
      } else {
        equal = left.AsNumber() == right.AsNumber();
      }
      result = Value::Bool(op == Operator::kEqual ? equal : !equal);
      return std::nullopt;
    }
    default:
      break;
  }
  if (left.type == Type::kVector || right.type == Type::kVector)
    return ApplyVectorBinary(op, left, right, result);
  const bool integers = left.type == Type::kInt && right.type == Type::kInt;
  if (op >= Operator::kLess && op <= Operator::kGreaterEqual) {
    bool answer;
    if (integers) {
      const std::int64_t a = left.integer, b = right.integer;
      answer = op == Operator::kLess        ? a < b
               : op == Operator::kLessEqual ? a <= b
               : op == Operator::kGreater   ? a > b
                                            : a >= b;
    } else {
      const double a = left.AsNumber(), b = right.AsNumber();
      answer = op == Operator::kLess        ? a < b
               : op == Operator::kLessEqual ? a <= b
               : op == Operator::kGreater   ? a > b
                                            : a >= b;
    }
    result = Value::Bool(answer);
    return std::nullopt;
  }
  // '/' is always the true quotient, a 'flottant' (7 / 2 is 3.5); floor() gives an 'entier'.
  if (integers && op != Operator::kDivide) {
    std::int64_t answer;
    if (auto error = ApplyIntegerArithmetic(op, left.integer, right.integer, answer)) return error;
    result = Value::Int(answer);
    return std::nullopt;
  }
  double answer;
  if (auto error = ApplyFloatArithmetic(op, left.AsNumber(), right.AsNumber(), answer)) {
    return error;
  }
  result = Value::Float(answer);
  return std::nullopt;
}

std::optional<EvalError> ApplyFloatArithmetic(Operator op, double a, double b, double& answer) {
  if (op == Operator::kDivide) {
    if (b == 0) return EvalError{DiagnosticKind::DivisionByZero, "division by zero"};
    answer = a / b;
  } else {
    answer = op == Operator::kAdd ? a + b : op == Operator::kSubtract ? a - b : a * b;
  }
  if (!std::isfinite(answer)) return NotFinite(OperatorSpelling(op));
  return std::nullopt;
}

std::optional<EvalError> ApplyIntegerArithmetic(Operator op, std::int64_t a, std::int64_t b,
                                                std::int64_t& answer) {
  bool overflow;
  switch (op) {
    case Operator::kAdd:
      overflow = __builtin_add_overflow(a, b, &answer);
      break;
    case Operator::kSubtract:
      overflow = __builtin_sub_overflow(a, b, &answer);
      break;
    default:
      overflow = __builtin_mul_overflow(a, b, &answer);
      break;
  }
  if (overflow) return Overflow(OperatorSpelling(op));
  return std::nullopt;
}

std::optional<EvalError> RoundToInteger(Symbol name, const Interner& interner, double x,
                                        std::int64_t& answer) {
  const double rounded = name == kSymFloor  ? std::floor(x)
                         : name == kSymCeil ? std::ceil(x)
                                            : std::round(x);
  if (ToInteger(rounded, answer)) return std::nullopt;
  return Overflow("'" + std::string(interner.Name(name)) + "'");
}

std::optional<EvalError> CallBuiltin(Symbol name, const Interner& interner,
                                     std::span<const Value> arguments, Value& result) {
  if ((name >= kSymDot && name < kEndFunctions) || name == kSymLength)
    return CallVectorBuiltin(name, arguments, result);
  // The function's name, for messages only.
  const auto what = [&] { return "'" + std::string(interner.Name(name)) + "'"; };
  const double x = arguments[0].AsNumber();
  const double y = arguments.size() > 1 ? arguments[1].AsNumber() : 0;
  const auto domain = [&](const char* requirement) {
    return EvalError{DiagnosticKind::NotFinite,
                     what() + " needs " + requirement + ", found " + FormatNumber(arguments[0])};
  };
  double answer = 0;
  switch (name) {
    case kSymSin:
      answer = std::sin(x);
      break;
    case kSymCos:
      answer = std::cos(x);
      break;
    case kSymTan:
      answer = std::tan(x);
      break;
    case kSymAsin:
      if (x < -1 || x > 1) return domain("a number in -1..1");
      answer = std::asin(x);
      break;
    case kSymAcos:
      if (x < -1 || x > 1) return domain("a number in -1..1");
      answer = std::acos(x);
      break;
    case kSymAtan:
      answer = std::atan(x);
      break;
    case kSymAtan2:
      answer = std::atan2(x, y);
      break;
    case kSymSqrt:
      if (x < 0) return domain("a number >= 0");
      answer = std::sqrt(x);
      break;
    case kSymExp:
      answer = std::exp(x);
      break;
    case kSymLog:
      if (x <= 0) return domain("a number > 0");
      answer = std::log(x);
      break;
    case kSymPow:
      answer = std::pow(x, y);
      break;
    case kSymAbs:
      if (arguments[0].type == Type::kInt) {
        if (arguments[0].integer == std::numeric_limits<std::int64_t>::min())
          return Overflow(what());
        result =
            Value::Int(arguments[0].integer < 0 ? -arguments[0].integer : arguments[0].integer);
        return std::nullopt;
      }
      answer = std::fabs(x);
      break;
    case kSymMin:
    case kSymMax:
      if (arguments[0].type == Type::kInt && arguments[1].type == Type::kInt) {
        const std::int64_t a = arguments[0].integer, b = arguments[1].integer;
        result = Value::Int(name == kSymMin ? std::min(a, b) : std::max(a, b));
        return std::nullopt;
      }
      answer = name == kSymMin ? std::fmin(x, y) : std::fmax(x, y);
      break;
    case kSymFloor:
    case kSymCeil:
    case kSymRound: {
      if (arguments[0].type == Type::kInt) {
        result = arguments[0];
        return std::nullopt;
      }
      std::int64_t integer;
      if (auto error = RoundToInteger(name, interner, x, integer)) return error;
      result = Value::Int(integer);
      return std::nullopt;
    }
    default:
      break;
  }
  if (!std::isfinite(answer)) return NotFinite(what());
  result = Value::Float(answer);
  return std::nullopt;
}

namespace {

// Stored geometry must fit in float, where the accelerator keeps spheres and the bounds of
// every shape: coordinates within ±FLT_MAX, sizes within FLT_MIN..FLT_MAX (a smaller one
// would be 0 or a subnormal there).
constexpr double kLargestStored = std::numeric_limits<float>::max();
constexpr double kSmallestSize = std::numeric_limits<float>::min();

std::string StoredRange(bool size) {
  const std::string largest = FormatNumber(Value::Float(kLargestStored));
  return size ? FormatNumber(Value::Float(kSmallestSize)) + ".." + largest
              : "-" + largest + ".." + largest;
}

bool FitsStorage(double value, bool size) {
  return size ? value >= kSmallestSize && value <= kLargestStored
              : value >= -kLargestStored && value <= kLargestStored;
}

[[gnu::cold]] EvalError StoredNumberError(Symbol property, const Interner& interner, double value,
                                          bool size) {
  return EvalError{DiagnosticKind::GeometryOutOfRange,
                   "'" + std::string(interner.Name(property)) + "' must be in " +
                       StoredRange(size) + " (the range of stored geometry), found " +
                       FormatNumber(Value::Float(value))};
}

inline std::optional<EvalError> CheckStoredNumber(Symbol property, const Interner& interner,
                                                  double value, bool size) {
  if (FitsStorage(value, size)) return std::nullopt;
  return StoredNumberError(property, interner, value, size);
}

}  // namespace

std::optional<EvalError> CheckPropertyValue(ObjectKind kind, Symbol property,
                                            const Interner& interner, double value) {
  // Built only for a message (a Value costs its shared pointer on every call).
  const auto shown = [&] { return Value::Float(value); };
  const auto outside = [&](const char* range) {
    return EvalError{DiagnosticKind::ValueOutOfRange, "'" + std::string(interner.Name(property)) +
                                                          "' must be " + range + ", found " +
                                                          FormatNumber(shown())};
  };
  switch (property) {
    case kSymColor:
    case kSymColour:
    case kSymColor2:
      if (!(value >= 0 && value <= 255)) {
        return EvalError{DiagnosticKind::ColourOutOfRange,
                         "colour component " + FormatNumber(shown()) + " is outside 0..255"};
      }
      return std::nullopt;
    case kSymKd:
    case kSymKs:
    case kSymReflect:
    case kSymIntensity:
    case kSymTransparency:
      if (!(value >= 0 && value <= 1)) return outside("in 0..1");
      return std::nullopt;
    case kSymRadius:
      if (kind == ObjectKind::kLight) {
        if (!(value >= 0)) return outside("at least 0");
        return std::nullopt;
      }
      if (!(value > 0)) return outside("greater than 0");
      return CheckStoredNumber(property, interner, value, /*size=*/true);
    case kSymLength:
      if (!(value > 0)) return outside("greater than 0");
      return CheckStoredNumber(property, interner, value, /*size=*/true);
    case kSymMajor:
    case kSymMinor:
      if (!(value > 0)) return outside("greater than 0");
      return CheckStoredNumber(property, interner, value, /*size=*/true);
    case kSymBaseRadius:
    case kSymApexRadius:
    case kSymHole:
      if (!(value >= 0)) return outside("at least 0");
      if (value == 0) return std::nullopt;
      return CheckStoredNumber(property, interner, value, /*size=*/true);
    case kSymCenter:
    case kSymShift:
    case kSymBase:
    case kSymApex:
    case kSymA:
    case kSymB:
    case kSymC:
      return CheckStoredNumber(property, interner, value, /*size=*/false);
    case kSymPhong:
    case kSymIor:
    case kSymPatternScale:
    case kSymFadeDistance:
    case kSymFadePower:
      if (!(value > 0)) return outside("greater than 0");
      return std::nullopt;
    case kSymAperture:
    case kSymDistance:
    case kSymTurbulence:
      if (!(value >= 0)) return outside("at least 0");
      return std::nullopt;
    case kSymSamples:
      if (!(value >= 1 && value <= 1024 && value == std::floor(value))) {
        return outside("a whole number in 1..1024");
      }
      return std::nullopt;
    case kSymAngle:
      if (kind == ObjectKind::kCamera && !(value > 0 && value <= 2 * kPi)) {
        return outside("greater than 0 and at most 2 pi radians");
      }
      if (kind == ObjectKind::kLight && !(value >= 0 && value < kPi)) {
        return outside("at least 0 and less than pi radians");
      }
      return std::nullopt;
    case kSymFalloff:
      if (!(value > 0 && value < kPi)) return outside("greater than 0 and less than pi radians");
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

std::optional<EvalError> CheckAmbientValue(double value) {
  if (value >= 0 && value <= 1) return std::nullopt;
  return EvalError{DiagnosticKind::ValueOutOfRange,
                   "'ambient' must be in 0..1, found " + FormatNumber(Value::Float(value))};
}

std::optional<EvalError> CheckScaleFactor(double value) {
  if (value != 0) return std::nullopt;
  return EvalError{DiagnosticKind::ValueOutOfRange,
                   "the factor of 'scale' must not be 0 (a negative factor is a point "
                   "reflection)"};
}

namespace {

Vec3 ToVec3(const PropertyValues& p) {
  return p.count == 3 ? Vec3{p.values[0], p.values[1], p.values[2]}
                      : Vec3{p.values[0], p.values[0], p.values[0]};
}

const PropertyValues* Find(std::span<const PropertyValues> properties, Symbol name) {
  for (const PropertyValues& p : properties) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

PropertyError Conflict(Symbol property, std::string message) {
  return {{DiagnosticKind::PropertyConflict, std::move(message)}, property};
}

PropertyError Degenerate(Symbol property, std::string message) {
  return {{DiagnosticKind::DegenerateDirection, std::move(message)}, property};
}

// True when a and b are parallel (or one is zero), relative to their lengths.
bool Parallel(const Vec3& a, const Vec3& b) {
  return Length(Cross(a, b)) <= 1e-12 * Length(a) * Length(b);
}

std::optional<PropertyError> CheckLight(std::span<const PropertyValues> properties) {
  const bool positioned = Find(properties, kSymPosition) != nullptr;
  const PropertyValues* look_at = Find(properties, kSymLookAt);
  if (positioned && Find(properties, kSymRotation)) {
    return Conflict(kSymRotation,
                    "'rotation' aims a light at infinity; a light with a 'position' is aimed "
                    "with 'look_at'");
  }
  static constexpr std::pair<Symbol, const char*> kNeedPosition[] = {
      {kSymLookAt, "look_at"},
      {kSymFadeDistance, "fade_distance"},
      {kSymFadePower, "fade_power"},
      {kSymRadius, "radius"},
      {kSymSamples, "samples"}};
  for (const auto& [name, spelling] : kNeedPosition) {
    if (!positioned && Find(properties, name)) {
      return Conflict(
          name, std::string("'") + spelling + "' needs a 'position': a light at infinity has none");
    }
  }
  for (Symbol cone : {kSymAngle, kSymFalloff}) {
    if (!look_at && Find(properties, cone)) {
      return Conflict(cone, std::string("'") + (cone == kSymAngle ? "angle" : "falloff") +
                                "' is the cone of a spot light: give its 'look_at' too");
    }
  }
  if (Find(properties, kSymFadePower) && !Find(properties, kSymFadeDistance)) {
    return Conflict(kSymFadePower, "'fade_power' needs a 'fade_distance'");
  }
  if (look_at && ToVec3(*look_at) == ToVec3(*Find(properties, kSymPosition))) {
    return Degenerate(kSymLookAt, "'look_at' is the light's own 'position': it gives no direction");
  }
  const PropertyValues* angle = Find(properties, kSymAngle);
  const PropertyValues* falloff = Find(properties, kSymFalloff);
  const double full = angle ? angle->values[0] : kDefaultSpotAngle;
  if (falloff && falloff->values[0] < full) {
    return PropertyError{
        {DiagnosticKind::ValueOutOfRange, "'falloff' must be at least the 'angle' (" +
                                              FormatNumber(Value::Float(full)) + "), found " +
                                              FormatNumber(Value::Float(falloff->values[0]))},
        kSymFalloff};
  }
  if (angle && !falloff && angle->values[0] > kDefaultSpotFalloff) {
    return Conflict(kSymAngle, "an 'angle' wider than the default 'falloff' (" +
                                   FormatNumber(Value::Float(kDefaultSpotFalloff)) +
                                   ") needs a 'falloff' of its own");
  }
  return std::nullopt;
}

std::optional<PropertyError> CheckCamera(std::span<const PropertyValues> properties) {
  const scene::Camera camera = BuildCamera(properties);
  const Vec3 forward = camera.look_at - camera.position;
  if (forward == Vec3{0, 0, 0}) {
    return Degenerate(kSymLookAt, "'look_at' is the camera's 'position': it gives no direction");
  }
  if (camera.up == Vec3{0, 0, 0}) return Degenerate(kSymUp, "'up' is the zero vector");
  if (Parallel(camera.up, forward)) {
    return Degenerate(kSymUp,
                      "'up' is parallel to the view direction (from 'position' to 'look_at'): "
                      "it cannot say which way is up");
  }
  if (camera.aperture > 0 && camera.distance == 0) {
    return PropertyError{{DiagnosticKind::ValueOutOfRange,
                          "a thin lens ('aperture' greater than 0) needs a focus 'distance' "
                          "greater than 0"},
                         kSymDistance};
  }
  return std::nullopt;
}

// The texture properties of a block, over the defaults.
scene::Material BuildMaterial(std::span<const PropertyValues> properties) {
  scene::Material material;
  bool reflect_given = false;
  for (const PropertyValues& p : properties) {
    switch (p.name) {
      case kSymKd:
        material.kd = p.values[0];
        break;
      case kSymKs:
        material.ks = p.values[0];
        break;
      case kSymPhong:
        material.phong = p.values[0];
        break;
      case kSymReflect:
        material.reflect = p.values[0];
        reflect_given = true;
        break;
      case kSymColor:
      case kSymColour:
        material.color = ToVec3(p) / 255.0;
        break;
      case kSymTransparency:
        material.transparency = p.values[0];
        break;
      case kSymIor:
        material.ior = p.values[0];
        break;
      case kSymFresnel:
        material.fresnel = true;
        break;
      case kSymPattern:
        material.pattern.kind = static_cast<scene::PatternKind>(1 + p.values[0]);
        break;
      case kSymColor2:
        material.pattern.color2 = ToVec3(p) / 255.0;
        break;
      case kSymPatternScale:
        material.pattern.scale = p.values[0];
        break;
      case kSymTurbulence:
        material.pattern.turbulence = p.values[0];
        break;
      case kSymImage:
        material.pattern.kind = scene::PatternKind::kImage;
        material.pattern.image = static_cast<std::uint32_t>(p.values[0]);
        break;
      case kSymMapping:
        material.pattern.mapping = static_cast<scene::Mapping>(p.values[0]);
        break;
      default:
        break;
    }
  }
  // The seed's model has one specular coefficient for the highlight and the mirror.
  if (!reflect_given) material.reflect = material.ks;
  return material;
}

scene::Light BuildLight(std::span<const PropertyValues> properties) {
  scene::Light light;
  Vec3 rotation;
  const PropertyValues* look_at = Find(properties, kSymLookAt);
  for (const PropertyValues& p : properties) {
    switch (p.name) {
      case kSymRotation:
        rotation = ToVec3(p);
        break;
      case kSymIntensity:
        light.intensity = ToVec3(p);
        break;
      case kSymPosition:
        light.kind = look_at ? scene::LightKind::kSpot : scene::LightKind::kPoint;
        light.position = ToVec3(p);
        break;
      case kSymFadeDistance:
        light.fade_distance = p.values[0];
        break;
      case kSymFadePower:
        light.fade_power = p.values[0];
        break;
      case kSymRadius:
        light.radius = p.values[0];
        break;
      case kSymSamples:
        light.samples = static_cast<int>(p.values[0]);
        break;
      default:
        break;
    }
  }
  light.direction = RotationXYZ(rotation) * Vec3{0, -1, 0};
  if (light.kind == scene::LightKind::kSpot) {
    light.direction = Normalize(ToVec3(*look_at) - light.position);
    const PropertyValues* angle = Find(properties, kSymAngle);
    const PropertyValues* falloff = Find(properties, kSymFalloff);
    light.angle = angle ? angle->values[0] : kDefaultSpotAngle;
    light.falloff = falloff ? falloff->values[0] : kDefaultSpotFalloff;
  }
  if (light.radius > 0 && !Find(properties, kSymSamples)) light.samples = kDefaultAreaSamples;
  return light;
}

}  // namespace

namespace {

// A cylinder's or cone's axis, a disc's normal and hole, a triangle's corners, and a cone
// with some width.
std::optional<PropertyError> CheckShape(ObjectKind kind,
                                        std::span<const PropertyValues> properties) {
  // The seed's shapes have nothing of this kind to check (and are built once, not twice).
  if (kind != ObjectKind::kCylinder && kind != ObjectKind::kCone && kind != ObjectKind::kDisc &&
      kind != ObjectKind::kTriangle) {
    return std::nullopt;
  }
  const Object object = BuildObject(kind, properties);
  if (const auto* c = std::get_if<scene::Cylinder>(&object.shape)) {
    if (c->base == c->apex)
      return Degenerate(kSymApex, "the cylinder's 'apex' is its 'base': it has no axis");
  } else if (const auto* c = std::get_if<scene::Cone>(&object.shape)) {
    if (c->base == c->apex)
      return Degenerate(kSymApex, "the cone's 'apex' is its 'base': it has no axis");
    if (c->base_radius == 0 && c->apex_radius == 0) {
      return PropertyError{{DiagnosticKind::ValueOutOfRange,
                            "a cone needs 'base_radius' or 'apex_radius' greater than 0"},
                           kSymBaseRadius};
    }
  } else if (const auto* d = std::get_if<scene::Disc>(&object.shape)) {
    if (!(Length(d->normal) > 0)) return Degenerate(kSymNormal, "'normal' is the zero vector");
    if (!(d->hole < d->radius)) {
      return PropertyError{
          {DiagnosticKind::ValueOutOfRange, "the disc's 'hole' must be smaller than its 'radius'"},
          kSymHole};
    }
  } else if (const auto* t = std::get_if<scene::Triangle>(&object.shape)) {
    if (Parallel(t->b - t->a, t->c - t->a)) {
      return PropertyError{{DiagnosticKind::DegenerateShape,
                            "the triangle's corners are on one line (or two are the same): it "
                            "has no area"},
                           kSymC};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<PropertyError> CheckCombination(ObjectKind kind,
                                              std::span<const PropertyValues> properties) {
  if (kind == ObjectKind::kLight) return CheckLight(properties);
  if (kind == ObjectKind::kCamera) return CheckCamera(properties);
  if (Find(properties, kSymImage) && Find(properties, kSymPattern)) {
    return Conflict(kSymPattern, "a texture has either a 'pattern' or an 'image', not both");
  }
  if (Find(properties, kSymMapping) && !Find(properties, kSymImage)) {
    return Conflict(kSymMapping, "'mapping' says how an 'image' wraps: give the 'image' too");
  }
  return CheckShape(kind, properties);
}

Span PropertySpan(const ObjectExpr& object, Symbol name) {
  for (const Property& property : object.properties) {
    if (property.name != name) continue;
    if (property.values.size == 0) return property.name_span;
    return {property.values[0]->span.begin, property.values[property.values.size - 1]->span.end};
  }
  return object.keyword_span;
}

namespace {

bool IsNewShape(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kCylinder:
    case ObjectKind::kCone:
    case ObjectKind::kDisc:
    case ObjectKind::kTorus:
    case ObjectKind::kTriangle:
      return true;
    default:
      return false;
  }
}

// The shapes added after the seed's, from their properties (checked), with their defaults.
decltype(Object::shape) BuildNewShape(ObjectKind kind, std::span<const PropertyValues> properties) {
  Vec3 center, rotation, base, apex{0, 1, 0}, normal{0, 1, 0};
  Vec3 corners[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  double radius = 1, base_radius = 1, apex_radius = 0, hole = 0, major = 1, minor = 0.25;
  bool open = false;
  for (const PropertyValues& p : properties) {
    if (p.name == kSymCenter) center = ToVec3(p);
    if (p.name == kSymRotation) rotation = ToVec3(p);
    if (p.name == kSymRadius) radius = p.values[0];
    if (p.name == kSymBase) base = ToVec3(p);
    if (p.name == kSymApex) apex = ToVec3(p);
    if (p.name == kSymNormal) normal = ToVec3(p);
    if (p.name == kSymBaseRadius) base_radius = p.values[0];
    if (p.name == kSymApexRadius) apex_radius = p.values[0];
    if (p.name == kSymHole) hole = p.values[0];
    if (p.name == kSymMajor) major = p.values[0];
    if (p.name == kSymMinor) minor = p.values[0];
    if (p.name == kSymOpen) open = true;
    if (p.name == kSymA) corners[0] = ToVec3(p);
    if (p.name == kSymB) corners[1] = ToVec3(p);
    if (p.name == kSymC) corners[2] = ToVec3(p);
  }
  switch (kind) {
    case ObjectKind::kCylinder:
      return scene::Cylinder{base, apex, radius, open, 0};
    case ObjectKind::kCone:
      return scene::Cone{base, base_radius, apex, apex_radius, open, 0};
    case ObjectKind::kDisc: {
      const double length = Length(normal);
      return scene::Disc{center, length > 0 ? normal / length : normal, radius, hole, 0};
    }
    case ObjectKind::kTorus:
      return scene::Torus{center, RotationXYZ(rotation), major, minor, 0};
    default:
      return scene::Triangle{corners[0], corners[1], corners[2], 0};
  }
}

}  // namespace

Object BuildObject(ObjectKind kind, std::span<const PropertyValues> properties) {
  // Each object is built at once, shape and material in place (not defaulted, then
  // overwritten): a loop of a million puts builds a million.
  if (kind == ObjectKind::kLight) return Object{BuildLight(properties), scene::Material()};
  if (IsNewShape(kind)) return Object{BuildNewShape(kind, properties), BuildMaterial(properties)};
  if (kind == ObjectKind::kMesh) {
    // The interpreter reads the file and fills in the instance's mesh.
    MeshObject mesh;
    for (const PropertyValues& p : properties) mesh.instance.smooth |= p.name == kSymSmooth;
    return Object{mesh, BuildMaterial(properties)};
  }
  Vec3 center, rotation, lengths{1, 1, 1};
  double radius = 1, shift = 0;
  for (const PropertyValues& p : properties) {
    if (p.name == kSymCenter) center = ToVec3(p);
    if (p.name == kSymRotation) rotation = ToVec3(p);
    if (p.name == kSymLength) lengths = ToVec3(p);
    if (p.name == kSymRadius) radius = p.values[0];
    if (p.name == kSymShift) shift = p.values[0];
  }
  switch (kind) {
    case ObjectKind::kSphere:
      return Object{scene::Sphere{center, radius, 0}, BuildMaterial(properties)};
    case ObjectKind::kPlane:
      return Object{scene::Plane{RotationXYZ(rotation) * Vec3{0, 1, 0}, shift, 0},
                    BuildMaterial(properties)};
    default:
      return Object{scene::Box{center, lengths, RotationXYZ(rotation), 0},
                    BuildMaterial(properties)};
  }
}

scene::Camera BuildCamera(std::span<const PropertyValues> properties) {
  scene::Camera camera;
  bool look_at_given = false;
  for (const PropertyValues& p : properties) {
    if (p.name == kSymDistance) camera.distance = p.values[0];
    if (p.name == kSymAngle) camera.angle = p.values[0];
    if (p.name == kSymAperture) camera.aperture = p.values[0];
    if (p.name == kSymPosition) camera.position = ToVec3(p);
    if (p.name == kSymUp) camera.up = ToVec3(p);
    if (p.name == kSymLookAt) {
      camera.look_at = ToVec3(p);
      look_at_given = true;
    }
  }
  if (!look_at_given) camera.look_at = camera.position + Vec3{0, 0, 1};
  return camera;
}

namespace {

const char* TransformName(TransformKind kind) {
  switch (kind) {
    case TransformKind::kTranslate:
      return "'translate'";
    case TransformKind::kRotate:
      return "'rotate'";
    default:
      return "'scale'";
  }
}

// The first stored number of `shape` out of its range, as "the radius of the sphere" and its
// value; false when every number fits.
bool OutOfStorage(const Object& object, std::string& what, double& value, bool& size) {
  const auto test = [&](double v, bool is_size, const char* name) {
    if (!what.empty() || FitsStorage(v, is_size)) return;
    what = name;
    value = v;
    size = is_size;
  };
  if (const auto* s = std::get_if<scene::Sphere>(&object.shape)) {
    for (int k = 0; k < 3; ++k) test(s->center[k], false, "the centre of the sphere");
    test(s->radius, true, "the radius of the sphere");
  } else if (const auto* p = std::get_if<scene::Plane>(&object.shape)) {
    test(p->shift, false, "the shift of the plane");
  } else if (const auto* b = std::get_if<scene::Box>(&object.shape)) {
    for (int k = 0; k < 3; ++k) test(b->center[k], false, "the centre of the box");
    for (int k = 0; k < 3; ++k) test(b->lengths[k], true, "the length of the box");
  } else if (!std::holds_alternative<scene::Light>(object.shape)) {
    // The newer shapes: the corners of their bounds, and their sizes.
    std::visit(
        [&](const auto& shape) {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (!std::is_same_v<T, scene::Light> && !std::is_same_v<T, CsgObject>) {
            Bounds bounds;
            if constexpr (std::is_same_v<T, MeshObject>) {
              bounds = Transformed(shape.bounds, shape.instance.to_world);
            } else {
              bounds = shapes::BoundsOf(shape);
            }
            for (int k = 0; k < 3; ++k) test(bounds.lo[k], false, "a corner of its bounds");
            for (int k = 0; k < 3; ++k) test(bounds.hi[k], false, "a corner of its bounds");
          }
          if constexpr (std::is_same_v<T, scene::Cylinder>) test(shape.radius, true, "its radius");
          if constexpr (std::is_same_v<T, scene::Torus>)
            test(shape.minor, true, "its minor radius");
        },
        object.shape);
  }
  return !what.empty();
}

// The similarity of one transformation, as a mesh instance composes it.
Similarity MeshMove(TransformKind kind, std::span<const double> by) {
  switch (kind) {
    case TransformKind::kTranslate:
      return Similarity::Translation({by[0], by[1], by[2]});
    case TransformKind::kRotate:
      return Similarity::Rotation(RotationXYZ({by[0], by[1], by[2]}));
    default:
      return Similarity::Scaling(by[0]);
  }
}

}  // namespace

std::optional<EvalError> ApplyTransform(TransformKind kind, const Object& object,
                                        std::span<const double> by, Object& result) {
  if (const auto* csg = std::get_if<CsgObject>(&object.shape)) {
    CsgObject moved;
    if (auto error = TransformCsg(kind, *csg, by, moved)) return error;
    result.shape = std::move(moved);
    return std::nullopt;
  }
  result = object;
  std::visit(
      [&](auto& shape) {
        if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, CsgObject>)
          return;
        else if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, MeshObject>)
          shape.instance.to_world = MeshMove(kind, by).After(shape.instance.to_world);
        else
          switch (kind) {
            case TransformKind::kTranslate:
              shape = scene::Translated(shape, Vec3{by[0], by[1], by[2]});
              break;
            case TransformKind::kRotate:
              shape = scene::Rotated(shape, RotationXYZ({by[0], by[1], by[2]}));
              break;
            case TransformKind::kScale:
              shape = scene::Scaled(shape, by[0]);
              break;
          }
      },
      result.shape);
  switch (kind) {
    case TransformKind::kTranslate:
      result.material = scene::Translated(object.material, Vec3{by[0], by[1], by[2]});
      break;
    case TransformKind::kRotate:
      result.material = scene::Rotated(object.material, RotationXYZ({by[0], by[1], by[2]}));
      break;
    case TransformKind::kScale:
      result.material = scene::Scaled(object.material, by[0]);
      break;
  }
  std::string what;
  double value = 0;
  bool size = false;
  if (!OutOfStorage(result, what, value, size)) return std::nullopt;
  const std::string name = TransformName(kind);
  if (!std::isfinite(value)) {
    return EvalError{DiagnosticKind::GeometryOutOfRange,
                     name + " makes " + what + " infinite (the range of stored geometry is " +
                         StoredRange(size) + ")"};
  }
  return EvalError{DiagnosticKind::GeometryOutOfRange,
                   name + " makes " + what + " " + FormatNumber(Value::Float(value)) +
                       ", outside " + StoredRange(size) + " (the range of stored geometry)"};
}

bool LooksLikeUnitColour(const double rgb[3]) {
  double largest = 0;
  bool fractional = false;
  for (int i = 0; i < 3; ++i) {
    if (rgb[i] < 0 || rgb[i] > 1) return false;
    largest = std::max(largest, rgb[i]);
    fractional = fractional || (rgb[i] > 0 && rgb[i] < 1);
  }
  return fractional || largest == 1;
}

ViewPlane ViewPlaneOf(const scene::Camera& camera) {
  return {camera.position, Normalize(camera.look_at - camera.position), camera.angle >= kPi};
}

bool BehindCamera(const Object& object, const ViewPlane& view) {
  if (view.sees_all_around) return false;
  // Behind means on the far side of the plane through the eye across its view direction F.
  const Vec3& forward = view.forward;
  if (const auto* sphere = std::get_if<scene::Sphere>(&object.shape)) {
    return Dot(sphere->center - view.eye, forward) + sphere->radius <= 0;
  }
  if (const auto* box = std::get_if<scene::Box>(&object.shape)) {
    double reach = 0;  // half the box's extent along F
    for (int axis = 0; axis < 3; ++axis) {
      reach += std::abs(Dot(box->orientation.Column(axis), forward)) * box->lengths[axis] / 2;
    }
    return Dot(box->center - view.eye, forward) + reach <= 0;
  }
  if (const auto* mesh = std::get_if<MeshObject>(&object.shape)) {
    const Bounds world = Transformed(mesh->bounds, mesh->instance.to_world);
    for (int i = 0; i < 8; ++i) {
      const Vec3 corner{i & 1 ? world.hi.x : world.lo.x, i & 2 ? world.hi.y : world.lo.y,
                        i & 4 ? world.hi.z : world.lo.z};
      if (Dot(corner - view.eye, forward) > 0) return false;
    }
    return true;
  }
  return false;
}

}  // namespace lancer::lang
