#include "lang/csg_values.h"

#include <limits>
#include <type_traits>
#include <utility>

#include "scene/transform.h"

namespace lancer::lang {
namespace {

using shapes::CsgOperation;
using shapes::ShapeKind;
using shapes::ShapeRef;

// "a disc", "an open cylinder": what a non-solid operand is, for the message.
std::string NotSolidName(const Object& object) {
  return std::visit(
      [](const auto& shape) -> std::string {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, scene::Light>) return "a light";
        if constexpr (std::is_same_v<T, scene::Disc>) return "a disc";
        if constexpr (std::is_same_v<T, scene::Triangle>) return "a triangle";
        if constexpr (std::is_same_v<T, scene::Cylinder>) return "an open cylinder";
        if constexpr (std::is_same_v<T, scene::Cone>) return "an open cone";
        if constexpr (std::is_same_v<T, CsgObject>)
          return "a union of shapes that are not all solid";
        if constexpr (std::is_same_v<T, MeshObject>)
          return "an open mesh (not every edge of it is shared by two triangles)";
        return "a shape that is not a solid";
      },
      object.shape);
}

template <class Shape>
ShapeRef Append(shapes::ShapeSet& set, Shape shape, scene::MaterialId material) {
  shape.material = material;
  const auto push = [&](auto& shapes, ShapeKind kind) {
    shapes.push_back(shape);
    return ShapeRef{kind, static_cast<std::uint32_t>(shapes.size() - 1)};
  };
  if constexpr (std::is_same_v<Shape, scene::Sphere>) return push(set.spheres, ShapeKind::kSphere);
  if constexpr (std::is_same_v<Shape, scene::Plane>) return push(set.planes, ShapeKind::kPlane);
  if constexpr (std::is_same_v<Shape, scene::Box>) return push(set.boxes, ShapeKind::kBox);
  if constexpr (std::is_same_v<Shape, scene::Cylinder>)
    return push(set.cylinders, ShapeKind::kCylinder);
  if constexpr (std::is_same_v<Shape, scene::Cone>) return push(set.cones, ShapeKind::kCone);
  if constexpr (std::is_same_v<Shape, scene::Disc>) return push(set.discs, ShapeKind::kDisc);
  if constexpr (std::is_same_v<Shape, scene::Torus>) return push(set.tori, ShapeKind::kTorus);
  if constexpr (std::is_same_v<Shape, scene::Triangle>)
    return push(set.triangles, ShapeKind::kTriangle);
}

// Whether operand `index` of an `operation` node merges into it: a union in a union, an
// intersection in an intersection, a difference as the first operand of a difference.
bool Merges(CsgOperation operation, std::size_t index, const Object& operand) {
  const auto* inner = std::get_if<CsgObject>(&operand.shape);
  if (!inner || inner->operation != operation) return false;
  return operation != CsgOperation::kDifference || index == 0;
}

class Placer {
 public:
  Placer(scene::Scene& scene,
         const std::function<scene::MaterialId(const scene::Material&)>& intern)
      : scene_(scene), intern_(intern) {}

  void Place(const Object& object) {
    if (const auto* csg = std::get_if<CsgObject>(&object.shape)) {
      if (csg->operation == CsgOperation::kUnion) {
        for (const auto& operand : csg->operands) Place(*operand);
      } else {
        scene_.csgs.push_back(Node(*csg));
      }
      return;
    }
    if (const auto* light = std::get_if<scene::Light>(&object.shape)) {
      scene_.lights.push_back(*light);
      return;
    }
    AddShape(scene_, object);
  }

 private:
  std::optional<ShapeRef> AddShape(shapes::ShapeSet& set, const Object& object) {
    return std::visit(
        [&](const auto& shape) -> std::optional<ShapeRef> {
          using T = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<T, scene::Light>) {
            scene_.lights.push_back(shape);
            return std::nullopt;
          } else if constexpr (std::is_same_v<T, MeshObject>) {
            shapes::Instance instance = shape.instance;
            instance.material = intern_(object.material);
            set.instances.push_back(instance);
            // An operand's mesh is looked up in the parts' own list (the scene's ids).
            auto& meshes = scene_.csg_parts.meshes;
            if (&set == &scene_.csg_parts.shapes && meshes.size() <= instance.mesh) {
              meshes.resize(scene_.meshes.size());
              std::copy(scene_.meshes.begin(), scene_.meshes.end(), meshes.begin());
            }
            return ShapeRef{ShapeKind::kInstance,
                            static_cast<std::uint32_t>(set.instances.size() - 1)};
          } else if constexpr (std::is_same_v<T, CsgObject>) {
            shapes::Csg node = Node(shape);
            set.csgs.push_back(node);
            return ShapeRef{ShapeKind::kCsg, static_cast<std::uint32_t>(set.csgs.size() - 1)};
          } else {
            return Append(set, shape, intern_(object.material));
          }
        },
        object.shape);
  }

  // Adds the operands of `csg` (and those of the operations merged into it) to `refs`.
  void Collect(const CsgObject& csg, std::vector<ShapeRef>& refs) {
    for (std::size_t i = 0; i < csg.operands.size(); ++i) {
      const Object& operand = *csg.operands[i];
      if (Merges(csg.operation, i, operand)) {
        // union (union a, b), c is union a, b, c; difference (difference a, b), c is
        // difference a, b, c.
        Collect(std::get<CsgObject>(operand.shape), refs);
        continue;
      }
      if (auto ref = AddShape(scene_.csg_parts.shapes, operand)) refs.push_back(*ref);
    }
  }

  shapes::Csg Node(const CsgObject& csg) {
    std::vector<ShapeRef> refs;
    Collect(csg, refs);
    shapes::CsgParts& parts = scene_.csg_parts;
    const auto first = static_cast<std::uint32_t>(parts.operands.size());
    const auto count = static_cast<std::uint32_t>(refs.size());
    parts.operands.insert(parts.operands.end(), refs.begin(), refs.end());
    return {csg.operation, first, count, shapes::CsgBounds(parts, csg.operation, first, count)};
  }

  scene::Scene& scene_;
  const std::function<scene::MaterialId(const scene::Material&)>& intern_;
};

}  // namespace

const char* CsgOperationName(CsgOperation operation) {
  switch (operation) {
    case CsgOperation::kUnion:
      return "union";
    case CsgOperation::kIntersection:
      return "intersection";
    case CsgOperation::kDifference:
      break;
  }
  return "difference";
}

bool IsSolidObject(const Object& object) {
  return std::visit(
      [](const auto& shape) {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, scene::Light>) {
          return false;
        } else if constexpr (std::is_same_v<T, CsgObject>) {
          // Only a union can hold lights (or shapes that are not solid).
          bool any = false;
          for (const auto& operand : shape.operands) {
            if (std::holds_alternative<scene::Light>(operand->shape)) continue;
            if (!IsSolidObject(*operand)) return false;
            any = true;
          }
          return any;
        } else {
          using shapes::IsSolid;
          return IsSolid(shape);
        }
      },
      object.shape);
}

std::optional<EvalError> CheckCsgOperand(CsgOperation operation, const Object& operand) {
  if (operation == CsgOperation::kUnion || IsSolidObject(operand)) return std::nullopt;
  return EvalError{DiagnosticKind::NotSolid,
                   std::string("an operand of '") + CsgOperationName(operation) +
                       "' must be a solid (sphere, box, plane, capped cylinder or cone, torus, "
                       "closed mesh, or CSG of them), found " +
                       NotSolidName(operand)};
}

std::uint64_t LeafCount(const Object& object) {
  const auto* csg = std::get_if<CsgObject>(&object.shape);
  return csg ? csg->leaves : 1;
}

std::optional<EvalError> MakeCsg(CsgOperation operation,
                                 std::vector<std::shared_ptr<const Object>> operands,
                                 std::uint64_t max_leaves, Object& result) {
  CsgObject csg{operation, {}, 0, 1};
  for (std::size_t i = 0; i < operands.size(); ++i) {
    const Object& operand = *operands[i];
    const std::uint64_t leaves = LeafCount(operand);
    csg.leaves = leaves > std::numeric_limits<std::uint64_t>::max() - csg.leaves
                     ? std::numeric_limits<std::uint64_t>::max()
                     : csg.leaves + leaves;
    if (const auto* inner = std::get_if<CsgObject>(&operand.shape))
      csg.depth = std::max(csg.depth, inner->depth + 1);
  }
  if (csg.depth > kMaxCsgDepth) {
    return EvalError{DiagnosticKind::NestingTooDeep, "CSG operations are nested more than " +
                                                         std::to_string(kMaxCsgDepth) +
                                                         " deep (the renderer walks the tree)"};
  }
  if (csg.leaves > max_leaves) {
    return EvalError{DiagnosticKind::TooManyObjects,
                     "this '" + std::string(CsgOperationName(operation)) + "' holds more than " +
                         std::to_string(max_leaves) +
                         " shapes and lights (raise the limit with --max-objects)"};
  }
  csg.operands = std::move(operands);
  result.shape = std::move(csg);
  result.material = {};
  return std::nullopt;
}

void PlaceObject(const Object& object, scene::Scene& scene,
                 const std::function<scene::MaterialId(const scene::Material&)>& intern) {
  Placer(scene, intern).Place(object);
}

std::optional<EvalError> TransformCsg(TransformKind kind, const CsgObject& csg,
                                      std::span<const double> by, CsgObject& result) {
  result = csg;
  for (auto& operand : result.operands) {
    Object moved;
    if (auto error = ApplyTransform(kind, *operand, by, moved)) return error;
    operand = std::make_shared<const Object>(std::move(moved));
  }
  return std::nullopt;
}

}  // namespace lancer::lang
