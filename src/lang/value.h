#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "scene/scene.h"

namespace lancer::lang {

// The static types of the language. kError marks an expression whose type is unknown
// because of an earlier error (it is compatible with everything, so one mistake gives one
// message). kVoid marks a procedure-call statement and the camera block,
// which are not expressions.
enum class Type : std::uint8_t { kError, kInt, kFloat, kBool, kObject, kVoid, kString, kVector };

// The language's name of a type: 'entier', 'flottant', 'booleen', 'objet', 'chaine', 'vecteur'.
const char* TypeName(Type type);
// An 'entier' is accepted wherever a 'flottant' is expected, never the reverse.
inline bool IsNumeric(Type t) { return t == Type::kInt || t == Type::kFloat || t == Type::kError; }
inline bool Accepts(Type expected, Type found) {
  return found == Type::kError || expected == Type::kError || found == expected ||
         (expected == Type::kFloat && found == Type::kInt);
}

struct Object;

// A CSG object: its operation and its operands (each with its own texture); a union may hold
// lights (put with it), the others only solids.
struct CsgObject {
  shapes::CsgOperation operation = shapes::CsgOperation::kUnion;
  std::vector<std::shared_ptr<const Object>> operands;
  std::uint64_t leaves = 0;  // the shapes and lights it holds, at any depth (saturating)
  std::uint32_t depth = 1;   // operations nested, itself included
};

// A mesh block: an instance of Scene::meshes[instance.mesh] (read once per file), with what
// the checks need of that mesh: its bounds in its own frame and whether it is closed.
struct MeshObject {
  shapes::Instance instance;
  Bounds bounds;
  bool closed = false;  // every edge shared by two triangles: a solid
};
inline bool IsSolid(const MeshObject& mesh) { return mesh.closed; }

// An object value: a shape with its texture, a light, a mesh, or a CSG object (whose material
// is unused). Immutable once built.
struct Object {
  std::variant<scene::Sphere, scene::Plane, scene::Box, scene::Light, scene::Cylinder, scene::Cone,
               scene::Disc, scene::Torus, scene::Triangle, CsgObject, MeshObject>
      shape;
  scene::Material material;
};

// A run-time (or constant) value.
struct Value {
  Type type = Type::kError;
  union {
    std::int64_t integer;
    double number;
    bool boolean;
    std::uint32_t text;  // a 'chaine': its interned symbol (lang/interner.h)
    double vector[3];    // a 'vecteur'
  };
  std::shared_ptr<const Object> object;

  Value() : integer(0) {}
  static Value Int(std::int64_t v) {
    Value r;
    r.type = Type::kInt;
    r.integer = v;
    return r;
  }
  static Value Float(double v) {
    Value r;
    r.type = Type::kFloat;
    r.number = v;
    return r;
  }
  static Value Bool(bool v) {
    Value r;
    r.type = Type::kBool;
    r.boolean = v;
    return r;
  }
  static Value String(std::uint32_t symbol) {
    Value r;
    r.type = Type::kString;
    r.text = symbol;
    return r;
  }
  static Value Vector(double x, double y, double z) {
    Value r;
    r.type = Type::kVector;
    r.vector[0] = x;
    r.vector[1] = y;
    r.vector[2] = z;
    return r;
  }
  static Value Obj(std::shared_ptr<const Object> o) {
    Value r;
    r.type = Type::kObject;
    r.object = std::move(o);
    return r;
  }
  // The numeric value as a double (entier or flottant).
  double AsNumber() const { return type == Type::kInt ? static_cast<double>(integer) : number; }
};

// How a number reads in a message: integers as written, others with up to 6 significant digits.
std::string FormatNumber(const Value& value);

}  // namespace lancer::lang
