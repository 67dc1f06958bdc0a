#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lang/operations.h"
#include "lang/value.h"

// The language's CSG objects: which objects may be operands, building them, and laying them
// out in the scene (a union put on its own flattened, the other operations as CSG nodes).
namespace lancer::lang {

// CSG nested deeper than this (counting each operation inside another) is an error: the
// renderer walks the tree recursively.
inline constexpr std::uint32_t kMaxCsgDepth = 1000;

// 'union', 'intersection', 'difference'.
const char* CsgOperationName(shapes::CsgOperation operation);
// Whether the object encloses a volume: a sphere, box, plane (its half-space), capped cylinder
// or cone, torus, or a CSG object of those (a union's lights aside).
bool IsSolidObject(const Object& object);
// Null when `operand` may be an operand of `operation`; else a not-solid error.
std::optional<EvalError> CheckCsgOperand(shapes::CsgOperation operation, const Object& operand);
// The CSG object of `operation` over `operands` (each already accepted by CheckCsgOperand);
// an error when it nests deeper than kMaxCsgDepth or holds more than `max_leaves` shapes.
std::optional<EvalError> MakeCsg(shapes::CsgOperation operation,
                                 std::vector<std::shared_ptr<const Object>> operands,
                                 std::uint64_t max_leaves, Object& result);
// The shapes and lights an object puts (1 for a shape or a light).
std::uint64_t LeafCount(const Object& object);

// Puts `object` into `scene`: a shape into its kind's vector, a light into the lights, a
// union's operands one by one (POV-Ray's union), an intersection or difference as a CSG node
// whose operands go to scene.csg_parts (nested operations of the same kind merged into one
// node). `intern` gives a material's id.
void PlaceObject(const Object& object, scene::Scene& scene,
                 const std::function<scene::MaterialId(const scene::Material&)>& intern);

// Applies a transformation to every operand of a CSG object.
std::optional<EvalError> TransformCsg(TransformKind kind, const CsgObject& csg,
                                      std::span<const double> by, CsgObject& result);

}  // namespace lancer::lang
