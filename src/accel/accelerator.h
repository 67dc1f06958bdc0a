#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "accel/bvh.h"
#include "accel/parallel_shadows.h"
#include "accel/sphere_block.h"
#include "accel/triangles.h"
#include "geometry/ray.h"
#include "geometry/vec3.h"
#include "shapes/csg.h"
#include "shapes/shape_set.h"

namespace lancer::accel {

using shapes::ShapeKind;

inline constexpr std::uint32_t kNoSurface = 0xffffffff;

// The closest surface a ray meets.
struct Hit {
  double t = kNoHit;
  Vec3 normal;  // outward unit normal (planes: their own; smooth meshes: interpolated)
  std::uint32_t material = 0;           // the material id of the surface hit
  ShapeKind kind = ShapeKind::kSphere;  // the top-level shape hit, in the ShapeSet given
  std::uint32_t index = 0;              // to the constructor: its position in that kind's vector
  // Where the accelerator keeps a sphere (its block slot) or a plane (its index) hit, for
  // Leaving; kNoSurface for the other kinds.
  std::uint32_t surface = kNoSurface;
};

// The surface a secondary ray starts from, when the ray cannot meet it again: a plane, left
// on either side, or a sphere left from its outer side (a ray leaving a convex solid outward
// does not come back). The queries given one do not test that surface: its test could only
// reject it, since the ray starts off the surface on the side it goes to (the tracer moves
// the origin along the normal on that side), so every answer is the same. Leaving{} skips
// nothing.
struct Leaving {
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t surface = kNoSurface;

  // The plane index, the sphere block slot not to test (kNoSurface for none). Without a
  // branch (kNoSurface is all ones), as LeavingSurface: the kind a ray leaves is data.
  static_assert(kNoSurface == ~std::uint32_t{0}, "Plane, SphereSlot, LeavingSurface OR it in");
  std::uint32_t Plane() const { return surface | (0u - (kind != ShapeKind::kPlane)); }
  std::uint32_t SphereSlot() const { return surface | (0u - (kind != ShapeKind::kSphere)); }
};

// The Leaving of a ray that starts at `hit` and goes to the side of its outward normal
// (outer_side) or to the other side; Leaving{} where the surface could be met again.
inline Leaving LeavingSurface(const Hit& hit, bool outer_side) {
  const bool kept =
      (hit.kind == ShapeKind::kPlane) | ((hit.kind == ShapeKind::kSphere) & outer_side);
  Leaving leaving;
  leaving.kind = kept ? hit.kind : ShapeKind::kSphere;
  leaving.surface = hit.surface | (0u - !kept);
  return leaving;
}

// All the shapes of a scene, ready for ray queries. The kinds with a fast path have their own
// tree: spheres in 4-wide SSE blocks, triangles in 4-wide blocks too (TriangleBvh); every
// other bounded shape (boxes, cylinders, cones, discs, tori, CSG nodes, mesh instances) is a
// leaf of one BVH with tagged dispatch; planes and unbounded CSG nodes are tested aside (the
// planes two rays at a time where a query has several rays).
// Each mesh has one bottom-level TriangleBvh, shared by all its instances. The accelerator
// reads the shape set, CSG parts and meshes it was built from: they must outlive it.
class Accelerator {
 public:
  Accelerator() = default;
  // Spheres are stored in float: the accelerator's spheres are the given ones rounded to float
  // (centre and radius), and every query answers for those. So are triangles' corners.
  Accelerator(const shapes::ShapeSet& shapes, const BuildOptions& options);
  Accelerator(const shapes::ShapeSet& shapes, const shapes::CsgParts& parts,
              std::span<const std::shared_ptr<const shapes::Mesh>> meshes,
              const BuildOptions& options);
  Accelerator(const Accelerator&) = delete;
  Accelerator& operator=(const Accelerator&) = delete;
  Accelerator(Accelerator&&) = default;
  Accelerator& operator=(Accelerator&&) = default;

  // The closest hit with t in (t_min, t_max), or false. With normal false, a sphere's or a
  // mesh instance's hit normal is not computed (hit->normal is left as it was): for shading
  // that does not use it.
  // `leaving`: the surface the ray starts from (Leaving), not tested.
  bool Intersect(const Ray& ray, double t_min, double t_max, Hit* hit, bool normal = true,
                 Leaving leaving = {}) const;
  // Intersect for each of up to kPacket rays (more are an error): bit i of the result is
  // Intersect(rays[i], t_min, t_max, &hits[i], normal), the same hits to the last bit. Where
  // packets() and the rays share their float origin and the signs of their directions (a
  // pinhole camera's primary rays), the sphere tree is walked once for the packet, and so are
  // the loose triangles' tree and, where the generic BVH holds one mesh instance, its mesh's
  // (in the instance's frame, where the rays share their origin too). The sphere packets are
  // of all 16 rays on the AVX-512 path (packet_avx512.h), the rest 8 rays at a time.
  unsigned IntersectPacket(std::span<const Ray> rays, double t_min, double t_max, Hit* hits,
                           bool normal = true) const;
  static constexpr int kPacket = 16;
  // Intersect for each of up to kPacket rays with t in (0, infinity), each with its own
  // Leaving (more rays are an error): bit i of the result is Intersect(rays[i], 0, kNoHit,
  // &hits[i], normal, leaving[i]), the same hits to the last bit. The rays need share
  // nothing (the mirror rays of neighbouring points): where packets() and the AVX2 trees
  // run, the sphere tree is walked by groups of eight rays (avx2::ClosestSpheres), each node
  // once for the rays of the group that reach it; the rest ray by ray.
  unsigned IntersectGroup(std::span<const Ray> rays, const Leaving* leaving, Hit* hits,
                          bool normal = true) const;
  // The same answers for rays that share nothing and are walked one by one (the mirror rays
  // of scattered points): only the planes are tested two rays at a time, and where few_spheres()
  // and packets(), every sphere for eight rays at once (FewSpheres).
  unsigned IntersectEach(std::span<const Ray> rays, const Leaving* leaving, Hit* hits,
                         bool normal = true) const;
  // Whether IntersectPacket walks packets: BuildOptions::packets, at least the AVX2 path (the
  // processor has it and the options or LANCER_SIMD do not ask for SSE2), PacketsEnabled().
  bool packets() const { return packets_; }
  // Whether its sphere packets are of 16 rays: packets() on the AVX-512 path.
  bool packets16() const { return packet16_; }
  // Whether any shape is hit with t in (t_min, t_max).
  bool Occluded(const Ray& ray, double t_min, double t_max, Leaving leaving = {}) const;
  // Occluded for each of up to kPacket rays (more are an error): bit i of the result is
  // Occluded(rays[i], t_min, t_max). Where packets() and the rays share their direction (the
  // shadow rays of neighbouring points toward a light at infinity), the sphere tree is walked
  // once for each eight of them. leaving: null, or each ray's Leaving.
  unsigned OccludedPacket(std::span<const Ray> rays, double t_min, double t_max,
                          const Leaving* leaving = nullptr) const;
  // The same answers for rays that share nothing (the shadow rays of scattered points), each
  // ray alone but for the planes, tested two rays at a time.
  unsigned OccludedEach(std::span<const Ray> rays, double t_min, double t_max,
                        const Leaving* leaving = nullptr) const;
  // Prepares Occluded for the rays of exactly this direction (the shadow rays toward a light
  // at infinity): their spheres are then found in a grid across it (ParallelShadows), not by
  // a walk of the sphere tree; the answers are the same. Not while queries run.
  void PrepareDirection(const Vec3& direction);
  // The directions prepared, with a grid (a grid is not kept where it would not pay); those
  // of BuildOptions::shadow_directions too.
  std::size_t prepared_directions() const;
  // From this many spheres (and more than one build thread), BuildOptions::shadow_directions'
  // grids are built on a thread of their own beside the sphere tree.
  static constexpr std::size_t kGridThreadFrom = 4096;

  // Bytes held by the BVHs and shape arrays (meshes' own arrays excluded).
  std::size_t MemoryBytes() const;
  // The walks this accelerator runs (BuildOptions::simd, or kSse2 where the processor lacks
  // AVX2): kSse2 walks sphere_nodes(), kAvx2 and kAvx512 sphere_nodes8().
  SimdPath simd() const { return simd_; }
  // The path the sphere tree is built for: the one `options` asks for; else 4 wide for at
  // most kFourWideSpheres spheres (unless LANCER_SIMD forces a path), else DefaultSimd().
  static SimdPath SpherePath(const BuildOptions& options, std::size_t spheres);
  static constexpr std::size_t kFourWideSpheres = 16;
  // Up to this many sphere blocks (the 4-wide tree's one node), and unless a path is asked
  // for (BuildOptions::simd, LANCER_SIMD), a ray's sphere tests are every block's leaf test in
  // block order, not a walk: no node test, and no TraversalRay made for it. The packets still
  // walk the tree.
  static constexpr std::size_t kFewSphereBlocks = 4;
  bool few_spheres() const { return few_spheres_; }
  // The sphere BVH, 4 wide; its leaf children are positions in the block array.
  const LargeVector<Bvh4Node>& sphere_nodes() const { return sphere_nodes_; }
  // The same spheres' BVH 8 wide (the same leaves).
  const LargeVector<Bvh8Node>& sphere_nodes8() const { return sphere_nodes8_; }
  // The blocks of spheres the leaves point at.
  const LargeVector<SphereBlock>& sphere_blocks() const { return blocks_; }
  // The input sphere index of each lane of each block (4 per block).
  const LargeVector<std::uint32_t>& sphere_block_ids() const { return block_ids_; }

 private:
  struct Candidate;
  void BuildSpheres(const BuildOptions& options);
  void BuildGeneric(const BuildOptions& options);
  bool IntersectLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min, double t_max,
                     Candidate* candidate) const;
  // Whether the shape is hit with t in (t_min, t_max): a mesh instance by its tree's any-hit
  // walk, which stops at the first triangle, every other shape as IntersectLeaf.
  bool OccludedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min, double t_max) const;
  // The two for an unbounded shape other than a plane, never inlined.
  [[gnu::noinline]] bool IntersectUnboundedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min,
                                                double t_max, Candidate* candidate) const;
  [[gnu::noinline]] bool OccludedUnboundedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min,
                                               double t_max) const;
  void Complete(const Candidate& candidate, const Ray& ray, bool normal, Hit* hit) const;
  // The parts of Occluded, in its order: planes and unbounded CSG nodes; triangles and the
  // generic BVH (after the spheres).
  bool OccludedUnbounded(const Ray& ray, double t_min, double t_max,
                         std::uint32_t skip_plane = kNoSurface) const;
  // traversal: the ray's TraversalRay, or null where walks_ is false (few_spheres_).
  bool OccludedSpheres(const Ray& ray, const TraversalRay* traversal, double t_min, double t_max,
                       std::uint32_t skip_slot = kNoSurface) const;
  bool OccludedOthers(const Ray& ray, const TraversalRay& traversal, double t_min,
                      double t_max) const;
  // OccludedSpheres for a ray whose TraversalRay nothing else needs: made only where the
  // spheres are walked (not with few_spheres_).
  bool OccludedSpheresAlone(const Ray& ray, double t_min, double t_max,
                            std::uint32_t skip_slot) const;
  // A prepared direction's answer for the spheres (ParallelShadows::Occluded), or -1 where
  // no grid can say.
  int ParallelOccluded(const Ray& ray, double t_min, double t_max, std::uint32_t skip_slot) const;
  // The grid of exactly this direction, or null.
  const ParallelShadows* GridFor(const Vec3& direction) const;
  // Whether a grid can be made for the direction (spheres, a finite non-zero direction); a
  // grid kept unless empty (each direction is built once).
  bool Preparable(const Vec3& direction) const;
  void Keep(ParallelShadows grid);
  // OccludedPacket for up to eight rays of one direction, their spheres walked in packets of
  // near origins (ShadowCluster: the pending rays within leaf_extent_ of the first one).
  unsigned OccludedGroup(const Ray* rays, const Leaving* leaving, int n, double t_min,
                         double t_max) const;
  unsigned ShadowCluster(const Ray* rays, unsigned pending) const;
  // The parts of Intersect, in its order; each lowers *closest and fills *best on a hit.
  // skip_plane, skip_slot: the plane index, the sphere block slot not tested (Leaving).
  bool IntersectUnbounded(const Ray& ray, double t_min, double* closest, Candidate* best,
                          std::uint32_t skip_plane = kNoSurface) const;
  // IntersectUnbounded for each of rays[0, count) (count <= kPacket): ray r starts from
  // closest[r] and skips leaving[r]'s plane (leaving may be null); returns the rays hit. Where
  // every unbounded shape is a plane (planes_only_), two rays at a time in SSE2 doubles:
  // shapes::Intersect's operations lane by lane, so the same answers to the last bit.
  unsigned IntersectUnboundedEach(const Ray* rays, int count, double t_min, const Leaving* leaving,
                                  double* closest, Candidate* best) const;
  // OccludedUnbounded for each of rays[0, count) likewise: the rays an unbounded shape blocks.
  unsigned OccludedUnboundedEach(const Ray* rays, int count, double t_min, double t_max,
                                 const Leaving* leaving) const;
  // Intersect after its unbounded part, which left closest, best and found.
  bool IntersectBounded(const Ray& ray, double t_min, double closest, Candidate& best, bool found,
                        std::uint32_t skip_slot, bool normal, Hit* hit) const;
  // Intersect after its spheres too: the other shapes (traversal: the ray's TraversalRay, or
  // null where walks_ is false), then the hit completed.
  bool IntersectRest(const Ray& ray, const TraversalRay* traversal, double t_min, double closest,
                     Candidate& best, bool found, bool normal, Hit* hit) const;
  // Occluded after its unbounded part.
  bool OccludedBounded(const Ray& ray, double t_min, double t_max, std::uint32_t skip_slot) const;
  // traversal (IntersectSpheres, IntersectOthers): the ray's TraversalRay, or null where
  // walks_ is false.
  bool IntersectSpheres(const Ray& ray, const TraversalRay* traversal, double t_min,
                        double* closest, Candidate* best,
                        std::uint32_t skip_slot = kNoSurface) const;
  bool IntersectOthers(const Ray& ray, const TraversalRay* traversal, double t_min, double* closest,
                       Candidate* best) const;
  // With few_spheres_ and packets_: each sphere tested for rays[0, count), eight at a time
  // (avx2::ClosestFewSpheres), each ray from closest[r] with leaving[r]'s sphere skipped
  // (leaving may be null); lowers closest, fills best and sets the bits of *found of the hits.
  void FewSpheres(const Ray* rays, int count, double t_min, const Leaving* leaving, double* closest,
                  Candidate* best, unsigned* found) const;
  // The sphere walk of a packet (packet_avx512.cpp where packets16(), else packet_avx2.cpp, up
  // to 8 rays); false when it cannot be one packet. (FewSpheres does not pay there: the
  // packet's frustum, from one origin, passes the sky's blocks by at once.)
  bool PacketSpheres(std::span<const Ray> rays, double t_min, double* closest, Candidate* best,
                     unsigned* found) const;
  // The generic BVH's part of IntersectOthers: its walk, or where it holds one mesh instance,
  // that instance's leaf test alone (the walk of a one-leaf tree is a box test of that leaf,
  // conservative, which the mesh tree's own root test makes again).
  bool IntersectGeneric(const Ray& ray, const TraversalRay* traversal, double t_min,
                        double* closest, Candidate* best) const;
  // IntersectOthers for a packet: the loose triangles walked as one packet, then the generic
  // BVH, as one packet through the mesh's tree where it is one mesh instance, else ray by ray;
  // false, having done nothing, when the loose triangles cannot be one packet.
  bool PacketOthers(std::span<const Ray> rays, double t_min, double* closest, Candidate* best,
                    unsigned* found) const;
  // The generic BVH's part of a packet when it holds one mesh instance (mesh_packet_avx2.cpp);
  // false, having done nothing, when it does not or the rays cannot be one packet there.
  bool PacketInstance(std::span<const Ray> rays, double t_min, double* closest, Candidate* best,
                      unsigned* found) const;

  const shapes::ShapeSet* shapes_ = nullptr;
  const shapes::CsgParts* parts_ = nullptr;
  SimdPath simd_ = SimdPath::kSse2;
  bool packets_ = false;
  bool packet16_ = false;
  bool one_instance_ = false;  // the generic BVH holds one shape, a mesh instance
  bool few_spheres_ = false;   // kFewSphereBlocks: single rays test every block, no walk
  bool walks_ = false;         // a walk needs the ray's TraversalRay (spheres, generic BVH)
  bool others_ = false;        // loose triangles or a generic BVH
  LargeVector<Bvh4Node> sphere_nodes_;
  LargeVector<Bvh8Node> sphere_nodes8_;
  LargeVector<SphereBlock> blocks_;
  double leaf_extent_ = 0;                // the mean largest side of the sphere leaves' boxes
  LargeVector<std::uint32_t> block_ids_;  // 4 per block: indices of the input spheres
  // With few_spheres_, the same spheres packed full into blocks for the single rays' tests:
  // each packed slot's block slot (and back, kNoSurface for an empty slot), its input index.
  std::vector<SphereBlock> few_blocks_;
  std::vector<std::uint32_t> few_slot_of_dense_, few_dense_of_slot_, few_ids_;
  std::uint32_t FewDense(std::uint32_t slot) const {
    return slot == kNoSurface ? kNoSurface : few_dense_of_slot_[slot];
  }
  TriangleBvh triangles_;  // the loose triangles
  std::vector<const shapes::Mesh*> meshes_;
  std::vector<TriangleBvh> mesh_trees_;  // one per mesh
  Bvh generic_bvh_;
  std::vector<shapes::ShapeRef> generic_;    // leaf order
  std::vector<shapes::ShapeRef> unbounded_;  // planes, unbounded CSG nodes
  // The unbounded shapes when they are all planes (planes_only_), in unbounded_'s order.
  struct UnboundedPlane {
    double normal[3];
    double shift;
    std::uint32_t index;  // in the shape set's planes
  };
  std::vector<UnboundedPlane> planes_;
  bool planes_only_ = false;
  std::vector<ParallelShadows> parallel_;  // the shadow directions' grids
};

// The sphere rounded to float, as the accelerator stores it (radius made non-negative).
inline PackedSphere Pack(const shapes::Sphere& sphere) {
  return {static_cast<float>(sphere.center.x), static_cast<float>(sphere.center.y),
          static_cast<float>(sphere.center.z), static_cast<float>(std::abs(sphere.radius))};
}
inline shapes::Sphere Unpack(const PackedSphere& s) { return {{s.x, s.y, s.z}, s.radius}; }

}  // namespace lancer::accel
