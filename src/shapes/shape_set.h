#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "base/huge_pages.h"
#include "geometry/bounds.h"
#include "geometry/similarity.h"
#include "shapes/box.h"
#include "shapes/cone.h"
#include "shapes/cylinder.h"
#include "shapes/disc.h"
#include "shapes/mesh.h"
#include "shapes/plane.h"
#include "shapes/sphere.h"
#include "shapes/torus.h"
#include "shapes/triangle.h"

namespace lancer::shapes {

// Every kind of shape. Adding one: its file in shapes/, a vector in ShapeSet, a case in Visit.
enum class ShapeKind : std::uint8_t {
  kSphere,
  kBox,
  kCylinder,
  kCone,
  kDisc,
  kTorus,
  kTriangle,
  kPlane,
  kCsg,
  kInstance,
};

// One shape of a ShapeSet: its kind and its position in that kind's vector.
struct ShapeRef {
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t index = 0;
  friend bool operator==(const ShapeRef&, const ShapeRef&) = default;
};

enum class CsgOperation : std::uint8_t { kUnion, kIntersection, kDifference };

// A constructive solid geometry node: its operands are CsgParts::operands[first, first+count),
// each a shape of CsgParts::shapes (itself possibly a node).
struct Csg {
  CsgOperation operation = CsgOperation::kUnion;
  std::uint32_t first = 0;
  std::uint32_t count = 0;
  Bounds bounds;  // infinite along an axis when an unbounded plane leaves it open
};

// A mesh put into the scene: Scene::meshes[mesh] moved into place by `to_world`.
struct Instance {
  std::uint32_t mesh = 0;
  Similarity to_world;
  bool smooth = false;         // shade with the mesh's vertex normals
  std::uint32_t material = 0;  // the scene's material id
};

// Shapes by kind, each with its material id: what the scene stores and the accelerator indexes.
struct ShapeSet {
  // Huge pages from 1 MiB (base/huge_pages.h): a scene of 10^5 spheres is put one by one.
  LargeVector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Cone> cones;
  std::vector<Disc> discs;
  std::vector<Torus> tori;
  std::vector<Triangle> triangles;
  std::vector<Csg> csgs;
  std::vector<Instance> instances;

  // Shapes in the set (each CSG node and each mesh instance counts once).
  std::size_t ShapeCount() const {
    return spheres.size() + planes.size() + boxes.size() + cylinders.size() + cones.size() +
           discs.size() + tori.size() + triangles.size() + csgs.size() + instances.size();
  }
};

// The shapes that only exist as operands of CSG nodes, and the nodes' operand lists. An
// operand that is a mesh instance indexes `meshes` (the scene's list: the same ids).
struct CsgParts {
  ShapeSet shapes;
  std::vector<ShapeRef> operands;
  std::vector<std::shared_ptr<const Mesh>> meshes;
};

// Calls visit(shape) with the shape `ref` names (a Csg or Instance for those kinds).
template <class Visitor>
decltype(auto) Visit(const ShapeSet& set, ShapeRef ref, Visitor&& visit) {
  switch (ref.kind) {
    case ShapeKind::kSphere:
      return visit(set.spheres[ref.index]);
    case ShapeKind::kBox:
      return visit(set.boxes[ref.index]);
    case ShapeKind::kCylinder:
      return visit(set.cylinders[ref.index]);
    case ShapeKind::kCone:
      return visit(set.cones[ref.index]);
    case ShapeKind::kDisc:
      return visit(set.discs[ref.index]);
    case ShapeKind::kTorus:
      return visit(set.tori[ref.index]);
    case ShapeKind::kTriangle:
      return visit(set.triangles[ref.index]);
    case ShapeKind::kPlane:
      return visit(set.planes[ref.index]);
    case ShapeKind::kCsg:
      return visit(set.csgs[ref.index]);
    case ShapeKind::kInstance:
      break;
  }
  return visit(set.instances[ref.index]);
}

// Bounds of a plane: all of space.
inline Bounds BoundsOf(const Plane&) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  return {{-kInfinity, -kInfinity, -kInfinity}, {kInfinity, kInfinity, kInfinity}};
}
inline Bounds BoundsOf(const Csg& csg) { return csg.bounds; }
// The world bounds of an instance of `mesh`.
inline Bounds BoundsOf(const Instance& instance, const Mesh& mesh) {
  return Transformed(mesh.bounds, instance.to_world);
}

}  // namespace lancer::shapes
