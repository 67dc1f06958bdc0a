#pragma once

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "shapes/shape_set.h"

namespace lancer::shapes {

// Where a ray meets a CSG node: the primitive part it meets there, and whether that part's
// normal must be turned around (a cutter's surface in a difference faces into the cutter).
struct CsgHit {
  double t = kNoHit;
  ShapeRef part;
  bool flipped = false;
  std::uint32_t triangle = 0;  // a mesh part: the triangle, and where on it (barycentric)
  double u = 0, v = 0;
};

// The closest surface of the node with t in (t_min, t_max), as POV-Ray finds it: each
// operand's successive surface points, kept when the others' inside tests say the point is
// on the result's boundary. A union node drops the surfaces inside its other operands (as
// POV-Ray's merge); a union put on its own is flattened by the scene (POV-Ray's union).
bool IntersectCsg(const CsgParts& parts, const Csg& node, const Ray& ray, double t_min,
                  double t_max, CsgHit* hit);
// Whether a point is strictly inside the node's solid.
bool InsideCsg(const CsgParts& parts, const Csg& node, const Vec3& point);
// The outward unit normal of a hit (its part's normal, turned when flipped).
Vec3 CsgNormal(const CsgParts& parts, const CsgHit& hit, const Vec3& point);
// The material of the part hit.
std::uint32_t CsgMaterial(const CsgParts& parts, const CsgHit& hit);
// The bounds of a node: the union's, the intersection's overlap, the first operand's for a
// difference (infinite where planes leave it open).
Bounds CsgBounds(const CsgParts& parts, CsgOperation operation, std::uint32_t first,
                 std::uint32_t count);

}  // namespace lancer::shapes
