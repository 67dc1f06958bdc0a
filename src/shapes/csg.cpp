#include "shapes/csg.h"

#include <type_traits>

namespace lancer::shapes {
namespace {

// Each operand's surface points along one ray are visited at most this many times: more
// than any operand kind can have (a torus has four), so only a broken input would reach it.
constexpr int kMaxCrossings = 64;

template <class T>
constexpr bool kIsPrimitive = !std::is_same_v<T, Csg> && !std::is_same_v<T, Instance>;

// The first triangle of a mesh instance the ray crosses with t in (t_min, t_max), by trying
// every one: CSG operands are small models (the accelerator's trees are for the scene).
bool IntersectMesh(const CsgParts& parts, const Instance& instance, ShapeRef ref, const Ray& ray,
                   double t_min, double t_max, CsgHit* hit) {
  const Mesh& mesh = *parts.meshes[instance.mesh];
  const Ray local = instance.to_world.InverseRay(ray);
  bool found = false;
  for (std::size_t i = 0; i < mesh.TriangleCount(); ++i) {
    Vec3 a, b, c;
    mesh.Corners(i, &a, &b, &c);
    double u = 0, v = 0;
    const double t = IntersectTriangle(a, b, c, local, t_min, t_max, &u, &v);
    if (t == kNoHit) continue;
    *hit = {t, ref, false, static_cast<std::uint32_t>(i), u, v};
    t_max = t;
    found = true;
  }
  return found;
}

// Whether a point is inside a closed mesh: an odd number of its triangles cross a ray from
// the point (in a direction no axis-aligned model lines up with).
bool InsideMesh(const CsgParts& parts, const Instance& instance, const Vec3& point) {
  const Mesh& mesh = *parts.meshes[instance.mesh];
  if (!mesh.closed) return false;
  const Ray ray{instance.to_world.InversePoint(point), {0.5773502691896258, 0.5780275, 0.5766727}};
  int crossings = 0;
  for (std::size_t i = 0; i < mesh.TriangleCount(); ++i) {
    Vec3 a, b, c;
    mesh.Corners(i, &a, &b, &c);
    crossings += IntersectTriangle(a, b, c, ray, 0, kNoHit) != kNoHit;
  }
  return crossings % 2 == 1;
}

bool IntersectPart(const CsgParts& parts, ShapeRef ref, const Ray& ray, double t_min, double t_max,
                   CsgHit* hit) {
  return Visit(parts.shapes, ref, [&](const auto& shape) {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (std::is_same_v<T, Csg>) {
      return IntersectCsg(parts, shape, ray, t_min, t_max, hit);
    } else if constexpr (std::is_same_v<T, Instance>) {
      return IntersectMesh(parts, shape, ref, ray, t_min, t_max, hit);
    } else {
      const double t = Intersect(shape, ray, t_min, t_max);
      if (t == kNoHit) return false;
      *hit = {t, ref, false};
      return true;
    }
  });
}

bool InsidePart(const CsgParts& parts, ShapeRef ref, const Vec3& point) {
  return Visit(parts.shapes, ref, [&](const auto& shape) {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (std::is_same_v<T, Csg>) {
      return InsideCsg(parts, shape, point);
    } else if constexpr (std::is_same_v<T, Instance>) {
      return InsideMesh(parts, shape, point);
    } else {
      return Inside(shape, point);
    }
  });
}

// Whether a surface point of operand `i` is on the boundary of the node's result.
bool Keeps(const CsgParts& parts, const Csg& node, std::uint32_t i, const Vec3& point) {
  const ShapeRef* operands = parts.operands.data() + node.first;
  switch (node.operation) {
    case CsgOperation::kUnion:
      // As POV-Ray's merge: the surfaces inside another operand are not the result's. (A union
      // put on its own is only grouping, like POV-Ray's union: the scene flattens it.)
      for (std::uint32_t j = 0; j < node.count; ++j)
        if (j != i && InsidePart(parts, operands[j], point)) return false;
      return true;
    case CsgOperation::kIntersection:
      for (std::uint32_t j = 0; j < node.count; ++j)
        if (j != i && !InsidePart(parts, operands[j], point)) return false;
      return true;
    case CsgOperation::kDifference:
      if (i != 0 && !InsidePart(parts, operands[0], point)) return false;
      for (std::uint32_t j = 1; j < node.count; ++j)
        if (j != i && InsidePart(parts, operands[j], point)) return false;
      return true;
  }
  return false;
}

}  // namespace

bool IntersectCsg(const CsgParts& parts, const Csg& node, const Ray& ray, double t_min,
                  double t_max, CsgHit* hit) {
  bool found = false;
  double closest = t_max;
  for (std::uint32_t i = 0; i < node.count; ++i) {
    const ShapeRef operand = parts.operands[node.first + i];
    // Successive surface points of this operand: each intersection routine gives the same
    // roots for the same ray, so starting past the last one finds the next.
    double from = t_min;
    for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
      CsgHit candidate;
      if (!IntersectPart(parts, operand, ray, from, closest, &candidate)) break;
      if (Keeps(parts, node, i, ray.At(candidate.t))) {
        if (node.operation == CsgOperation::kDifference && i > 0)
          candidate.flipped = !candidate.flipped;
        *hit = candidate;
        closest = candidate.t;
        found = true;
        break;
      }
      from = candidate.t;
    }
  }
  return found;
}

bool InsideCsg(const CsgParts& parts, const Csg& node, const Vec3& point) {
  const ShapeRef* operands = parts.operands.data() + node.first;
  switch (node.operation) {
    case CsgOperation::kUnion:
      for (std::uint32_t j = 0; j < node.count; ++j)
        if (InsidePart(parts, operands[j], point)) return true;
      return false;
    case CsgOperation::kIntersection:
      for (std::uint32_t j = 0; j < node.count; ++j)
        if (!InsidePart(parts, operands[j], point)) return false;
      return node.count > 0;
    case CsgOperation::kDifference:
      if (node.count == 0 || !InsidePart(parts, operands[0], point)) return false;
      for (std::uint32_t j = 1; j < node.count; ++j)
        if (InsidePart(parts, operands[j], point)) return false;
      return true;
  }
  return false;
}

Vec3 CsgNormal(const CsgParts& parts, const CsgHit& hit, const Vec3& point) {
  const Vec3 normal = Visit(parts.shapes, hit.part, [&](const auto& shape) {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (kIsPrimitive<T>) {
      return NormalAt(shape, point);
    } else if constexpr (std::is_same_v<T, Instance>) {
      const Mesh& mesh = *parts.meshes[shape.mesh];
      if (shape.smooth)
        return shape.to_world.Direction(mesh.ShadingNormal(hit.triangle, hit.u, hit.v));
      Vec3 a, b, c;
      mesh.Corners(hit.triangle, &a, &b, &c);
      return shape.to_world.Direction(Normalize(Cross(b - a, c - a)));
    } else {
      return Vec3{0, 1, 0};  // a hit's part is a primitive or a mesh
    }
  });
  return hit.flipped ? -normal : normal;
}

std::uint32_t CsgMaterial(const CsgParts& parts, const CsgHit& hit) {
  return Visit(parts.shapes, hit.part, [&](const auto& shape) -> std::uint32_t {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (kIsPrimitive<T> || std::is_same_v<T, Instance>) {
      return shape.material;
    } else {
      return 0;
    }
  });
}

Bounds CsgBounds(const CsgParts& parts, CsgOperation operation, std::uint32_t first,
                 std::uint32_t count) {
  const auto bounds_of = [&](ShapeRef ref) {
    return Visit(parts.shapes, ref, [&](const auto& shape) {
      using T = std::decay_t<decltype(shape)>;
      if constexpr (std::is_same_v<T, Instance>) {
        return BoundsOf(shape, *parts.meshes[shape.mesh]);
      } else {
        return BoundsOf(shape);
      }
    });
  };
  if (count == 0) return {};
  if (operation == CsgOperation::kDifference) return bounds_of(parts.operands[first]);
  Bounds result = bounds_of(parts.operands[first]);
  for (std::uint32_t i = 1; i < count; ++i) {
    const Bounds b = bounds_of(parts.operands[first + i]);
    if (operation == CsgOperation::kUnion) {
      result.Grow(b);
    } else {
      result = Intersection(result, b);
    }
  }
  return result;
}

}  // namespace lancer::shapes
