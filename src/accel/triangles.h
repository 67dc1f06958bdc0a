#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "accel/bvh.h"
#include "geometry/ray.h"
#include "geometry/vec3.h"

namespace lancer::accel {

// The triangles of one BVH leaf (up to 4) in SoA layout: corner k's coordinate c of lane i
// is corner[k][c][i]; id[i] is lane i's input index (in the cache line padding: no other
// array to read when a lane is hit). Unused lanes hold NaN, which no test accepts.
struct alignas(64) TriangleBlock {
  float corner[3][3][4];
  std::uint32_t id[4];
};

// The same for the leaves of the AVX2 trees: up to 8 triangles, tested 8 wide (five cache
// lines, one leaf test where the 4-wide layout needs two).
struct alignas(64) TriangleBlock8 {
  float corner[3][3][8];
  std::uint32_t id[8];
};

// Where a ray meets a triangle set: the triangle's id, the barycentric weights (u of the
// second corner, v of the third) and the geometric normal (b - a) x (c - a) of the float
// corners, not normalised: taken from the leaf just tested, so that a flat hit needs no
// look-up in the mesh's arrays (a cache miss per ray on a large mesh).
struct TriangleHit {
  double t = kNoHit;
  std::uint32_t id = 0;
  double u = 0, v = 0;
  Vec3 normal;
};

// A BVH over triangles stored in float (a bottom-level tree: a mesh's, or the scene's loose
// triangles): 4 wide with 4-triangle leaves (TriangleBlock) on the SSE2 path, 8 wide with
// 8-triangle leaves (TriangleBlock8) on the AVX2 one. Each leaf is tested in float, all its
// lanes at once, on triangles widened by 1e-4 of their size; the candidates are decided in
// double on the same float corners, so hit points are as exact as for the other shapes,
// neighbours sharing corners leave no cracks, and both paths give the same answers.
class TriangleBvh {
 public:
  TriangleBvh() = default;
  // corners(i, xyz) writes triangle i's corners (a, b, c: nine coordinates).
  TriangleBvh(std::size_t count, const std::function<void(std::size_t, float*)>& corners,
              const BuildOptions& options);

  // The closest hit with t in (t_min, t_max), or false.
  bool Intersect(const Ray& ray, double t_min, double t_max, TriangleHit* hit) const;
  // Intersect for the rays of `active` among up to 8 (more are an error), walked as one
  // packet (mesh_packet_avx2.h): bit r of *found and hits[r] are Intersect(rays[r], t_min,
  // t_max[r], &hits[r]), the same hits to the last bit. Returns false, having done nothing,
  // where the tree is not the AVX2 one with 8-triangle leaves or the rays cannot be one frustum
  // (their origins differ, or the signs of their directions).
  bool IntersectPacket(std::span<const Ray> rays, unsigned active, double t_min,
                       const double* t_max, TriangleHit* hits, unsigned* found) const;
  // Whether any triangle is hit with t in (t_min, t_max).
  bool Occluded(const Ray& ray, double t_min, double t_max) const;
  bool empty() const { return blocks_.empty() && blocks8_.empty(); }
  SimdPath simd() const { return simd_; }
  // Triangles per leaf: 8 (TriangleBlock8) or 4 (TriangleBlock); 0 when empty.
  int leaf_width() const { return !blocks8_.empty() ? 8 : !blocks_.empty() ? 4 : 0; }
  std::size_t MemoryBytes() const;

 private:
  bool IntersectEight(const Ray& ray, double t_min, double t_max, TriangleHit* hit) const;

  // kAvx2 and up: nodes8_ is the tree, else nodes_; its leaves are blocks8_ (8 wide, AVX2 only) or
  // blocks_ (4 wide), the other one is empty.
  SimdPath simd_ = SimdPath::kSse2;
  LargeVector<Bvh4Node> nodes_;
  LargeVector<Bvh8Node> nodes8_;
  LargeVector<TriangleBlock> blocks_;
  LargeVector<TriangleBlock8> blocks8_;
};

}  // namespace lancer::accel
