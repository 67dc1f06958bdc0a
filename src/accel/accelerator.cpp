#include "accel/accelerator.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <thread>
#include <type_traits>

#include "accel/leaf_tests.h"
#include "accel/packet_avx2.h"
#include "accel/packet_avx512.h"
#include "accel/rounding.h"
#include "accel/shadow_avx2.h"
#include "accel/wide_avx2.h"
#include "base/parallel.h"

namespace lancer::accel {
namespace {

constexpr int kBlock = leaf::kBlock;
using leaf::BlockSphere;

const shapes::CsgParts kNoParts;

// The sphere leaf block that answered this thread's last any-hit query on an accelerator,
// tested first by the next one there: the shadow rays of neighbouring points mostly meet the
// same occluder, and then no walk is needed. It changes no answer (any hit is any hit). The
// same hint for closest hits did not pay (simd_bench): the near-first walk reaches the hit's
// leaf first anyway, and testing it twice cost more than the tighter bound saved.
struct LeafHint {
  const void* tree = nullptr;
  std::uint32_t block = 0;
};
thread_local LeafHint any_hint;

}  // namespace

// What the walks remember of the closest hit until its normal and material are looked up.
// Made for every ray: the fields of the rarer kinds are set only by those (no ~100 bytes
// cleared per ray).
struct Accelerator::Candidate {
  double t = kNoHit;
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t index = 0;  // the top-level shape (spheres: the block slot)
  std::uint32_t triangle;   // mesh instances: the triangle, where on it (u, v), its
  double u, v;              // geometric normal (unnormalised)
  Vec3 normal;
  std::optional<shapes::CsgHit> csg;  // CSG nodes
};

Accelerator::Accelerator(const shapes::ShapeSet& shapes, const BuildOptions& options)
    : Accelerator(shapes, kNoParts, {}, options) {}

SimdPath Accelerator::SpherePath(const BuildOptions& options, std::size_t spheres) {
  if (options.simd) return std::min(*options.simd, DetectedSimd());
  // Up to 16 spheres are four leaves, one 4-wide node: an 8-wide walk then tests empty lanes
  // for nothing (Annex A's 6 spheres rendered 7 % slower, on one core, pinned).
  if (spheres <= kFourWideSpheres && !SimdForced()) return SimdPath::kSse2;
  return DefaultSimd();
}

Accelerator::Accelerator(const shapes::ShapeSet& shapes, const shapes::CsgParts& parts,
                         std::span<const std::shared_ptr<const shapes::Mesh>> meshes,
                         const BuildOptions& options)
    : shapes_(&shapes), parts_(&parts), simd_(SpherePath(options, shapes.spheres.size())) {
  const SimdPath path = std::min(options.simd.value_or(DefaultSimd()), DetectedSimd());
  packets_ = options.packets && PacketsEnabled() && path >= SimdPath::kAvx2;
  packet16_ = packets_ && path == SimdPath::kAvx512;
  // The grids of the shadow directions read the spheres alone: on a thread of their own
  // beside the sphere tree's build where that pays (a thread costs ~0.2 ms to start).
  // A direction given twice is built once.
  const std::vector<Vec3>& directions = options.shadow_directions;
  std::vector<ParallelShadows> grids(directions.size());
  const auto build_grids = [&] {
    for (std::size_t i = 0; i < grids.size(); ++i)
      if (Preparable(directions[i]) && std::find(directions.begin(), directions.begin() + i,
                                                 directions[i]) == directions.begin() + i)
        grids[i] = ParallelShadows(shapes.spheres, directions[i]);
  };
  std::thread grid_thread;
  const int threads = options.threads > 0 ? options.threads : HardwareThreads();
  if (!grids.empty() && threads > 1 && shapes.spheres.size() >= kGridThreadFrom)
    grid_thread = std::thread(build_grids);
  BuildSpheres(options);
  if (grid_thread.joinable()) {
    grid_thread.join();
  } else {
    build_grids();
  }
  for (std::size_t i = 0; i < grids.size(); ++i) Keep(std::move(grids[i]));
  const auto& triangles = shapes.triangles;
  triangles_ = TriangleBvh(
      triangles.size(),
      [&triangles](std::size_t i, float* xyz) {
        const shapes::Triangle& t = triangles[i];
        for (int k = 0; k < 3; ++k) {
          xyz[k] = static_cast<float>(t.a[k]);
          xyz[3 + k] = static_cast<float>(t.b[k]);
          xyz[6 + k] = static_cast<float>(t.c[k]);
        }
      },
      options);
  // One bottom-level tree per mesh, however many instances it has.
  for (const auto& mesh : meshes) {
    meshes_.push_back(mesh.get());
    const shapes::Mesh& m = *mesh;
    mesh_trees_.emplace_back(
        m.TriangleCount(),
        [&m](std::size_t i, float* xyz) {
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * i + k];
            xyz[3 * k] = m.positions[3 * v];
            xyz[3 * k + 1] = m.positions[3 * v + 1];
            xyz[3 * k + 2] = m.positions[3 * v + 2];
          }
        },
        options);
  }
  BuildGeneric(options);
}

void Accelerator::BuildSpheres(const BuildOptions& options) {
  const LargeVector<shapes::Sphere>& spheres = shapes_->spheres;
  if (spheres.empty()) return;
  Bvh bvh;
  {
    BuildOptions sphere_options = options;
    sphere_options.max_leaf_size = std::clamp(options.max_leaf_size, 1, kBlock);
    sphere_options.leaf_block = kBlock;
    bvh = Bvh::Build(
        spheres.size(),
        [&spheres](std::size_t i) { return ToAabb(shapes::BoundsOf(Unpack(Pack(spheres[i])))); },
        sphere_options);
  }
  // One SIMD block per leaf; leaves are renumbered to point at their block.
  std::size_t leaves = 0;
  for (const BvhNode& node : bvh.nodes) leaves += node.count > 0;
  blocks_.resize(leaves);
  block_ids_.assign(leaves * kBlock, 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t next = 0;
  for (BvhNode& node : bvh.nodes) {
    if (node.count == 0) continue;
    SphereBlock& block = blocks_[next];
    for (int lane = 0; lane < kBlock; ++lane) {
      if (lane < node.count) {
        const std::uint32_t id = bvh.order[node.index + lane];
        const PackedSphere s = Pack(spheres[id]);
        block.x[lane] = s.x;
        block.y[lane] = s.y;
        block.z[lane] = s.z;
        block.radius[lane] = s.radius;
        block_ids_[next * kBlock + lane] = id;
      } else {
        block.x[lane] = block.y[lane] = block.z[lane] = block.radius[lane] = nan;
      }
    }
    node.index = next++;
  }
  double extents = 0;
  for (const BvhNode& node : bvh.nodes) {
    if (node.count == 0) continue;
    extents +=
        std::max({node.hi[0] - node.lo[0], node.hi[1] - node.lo[1], node.hi[2] - node.lo[2]});
  }
  leaf_extent_ = extents / static_cast<double>(leaves);
  few_spheres_ = !options.simd && !SimdForced() && blocks_.size() <= kFewSphereBlocks;
  if (few_spheres_) {
    // The leaves' blocks hold what the tree grouped (the 6 spheres of Annex A in 3 blocks);
    // the single rays' tests go through blocks packed full, in slot order.
    few_slot_of_dense_.clear();
    few_dense_of_slot_.assign(blocks_.size() * kBlock, kNoSurface);
    for (std::uint32_t slot = 0; slot < blocks_.size() * kBlock; ++slot) {
      if (std::isnan(blocks_[slot / kBlock].radius[slot % kBlock])) continue;
      few_dense_of_slot_[slot] = static_cast<std::uint32_t>(few_slot_of_dense_.size());
      few_slot_of_dense_.push_back(slot);
    }
    const std::size_t dense = few_slot_of_dense_.size();
    SphereBlock empty;
    for (int lane = 0; lane < kBlock; ++lane)
      empty.x[lane] = empty.y[lane] = empty.z[lane] = empty.radius[lane] = nan;
    few_blocks_.assign((dense + kBlock - 1) / kBlock, empty);
    few_ids_.assign(few_blocks_.size() * kBlock, 0);
    for (std::size_t d = 0; d < dense; ++d) {
      const std::uint32_t slot = few_slot_of_dense_[d];
      SphereBlock& block = few_blocks_[d / kBlock];
      const SphereBlock& from = blocks_[slot / kBlock];
      const int lane = static_cast<int>(d % kBlock), from_lane = static_cast<int>(slot % kBlock);
      block.x[lane] = from.x[from_lane];
      block.y[lane] = from.y[from_lane];
      block.z[lane] = from.z[from_lane];
      block.radius[lane] = from.radius[from_lane];
      few_ids_[d] = block_ids_[slot];
    }
  }
  if (simd_ >= SimdPath::kAvx2) {
    sphere_nodes8_ = CollapseToBvh8(bvh.nodes);
  } else {
    sphere_nodes_ = CollapseToBvh4(bvh.nodes);
  }
}

void Accelerator::BuildGeneric(const BuildOptions& options) {
  std::vector<shapes::ShapeRef> refs;
  LargeVector<Aabb> bounds;
  const auto add = [&](ShapeKind kind, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const shapes::ShapeRef ref{kind, static_cast<std::uint32_t>(i)};
      const Bounds b = shapes::Visit(*shapes_, ref, [&](const auto& shape) {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, shapes::Instance>) {
          return shapes::BoundsOf(shape, *meshes_[shape.mesh]);
        } else {
          return shapes::BoundsOf(shape);
        }
      });
      if (b.Empty()) continue;  // an intersection of disjoint solids: nothing to see
      const bool bounded = std::isfinite(b.lo.x) && std::isfinite(b.lo.y) &&
                           std::isfinite(b.lo.z) && std::isfinite(b.hi.x) &&
                           std::isfinite(b.hi.y) && std::isfinite(b.hi.z);
      if (!bounded) {
        unbounded_.push_back(ref);
        continue;
      }
      refs.push_back(ref);
      bounds.push_back(ToAabb(b));
    }
  };
  add(ShapeKind::kPlane, shapes_->planes.size());
  add(ShapeKind::kBox, shapes_->boxes.size());
  add(ShapeKind::kCylinder, shapes_->cylinders.size());
  add(ShapeKind::kCone, shapes_->cones.size());
  add(ShapeKind::kDisc, shapes_->discs.size());
  add(ShapeKind::kTorus, shapes_->tori.size());
  add(ShapeKind::kCsg, shapes_->csgs.size());
  add(ShapeKind::kInstance, shapes_->instances.size());
  generic_bvh_ = Bvh::Build(bounds, options);
  generic_.resize(refs.size());
  for (std::size_t i = 0; i < refs.size(); ++i) generic_[i] = refs[generic_bvh_.order[i]];
  one_instance_ = generic_.size() == 1 && generic_[0].kind == ShapeKind::kInstance;
  walks_ = (!blocks_.empty() && !few_spheres_) || (!generic_.empty() && !one_instance_);
  others_ = !triangles_.empty() || !generic_.empty();
  planes_only_ = !unbounded_.empty() &&
                 std::all_of(unbounded_.begin(), unbounded_.end(),
                             [](shapes::ShapeRef ref) { return ref.kind == ShapeKind::kPlane; });
  if (planes_only_) {
    for (const shapes::ShapeRef ref : unbounded_) {
      const shapes::Plane& plane = shapes_->planes[ref.index];
      planes_.push_back({{plane.normal.x, plane.normal.y, plane.normal.z}, plane.shift, ref.index});
    }
  }
}

std::size_t Accelerator::MemoryBytes() const {
  std::size_t bytes =
      sphere_nodes_.size() * sizeof(Bvh4Node) + sphere_nodes8_.size() * sizeof(Bvh8Node) +
      blocks_.size() * sizeof(SphereBlock) + block_ids_.size() * sizeof(std::uint32_t) +
      few_blocks_.size() * sizeof(SphereBlock) +
      (few_slot_of_dense_.size() + few_dense_of_slot_.size() + few_ids_.size()) *
          sizeof(std::uint32_t) +
      triangles_.MemoryBytes() + generic_bvh_.MemoryBytes() +
      (generic_.size() + unbounded_.size()) * sizeof(shapes::ShapeRef);
  for (const TriangleBvh& tree : mesh_trees_) bytes += tree.MemoryBytes();
  for (const ParallelShadows& grid : parallel_) bytes += grid.MemoryBytes();
  return bytes;
}

// Writes *candidate only on a hit (t in (t_min, t_max)).
bool Accelerator::IntersectLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min, double t_max,
                                Candidate* candidate) const {
  return shapes::Visit(*shapes_, ref, [&](const auto& shape) {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (std::is_same_v<T, shapes::Csg>) {
      shapes::CsgHit hit;
      if (!shapes::IntersectCsg(*parts_, shape, ray, t_min, t_max, &hit)) return false;
      candidate->t = hit.t;
      candidate->csg = hit;
    } else if constexpr (std::is_same_v<T, shapes::Instance>) {
      // The ray in the mesh's frame, with the same t.
      const Ray local = shape.to_world.InverseRay(ray);
      TriangleHit hit;
      if (!mesh_trees_[shape.mesh].Intersect(local, t_min, t_max, &hit)) return false;
      candidate->t = hit.t;
      candidate->triangle = hit.id;
      candidate->u = hit.u;
      candidate->v = hit.v;
      candidate->normal = hit.normal;
    } else {
      const double t = shapes::Intersect(shape, ray, t_min, t_max);
      if (t == kNoHit) return false;
      candidate->t = t;
    }
    candidate->kind = ref.kind;
    candidate->index = ref.index;
    return true;
  });
}

bool Accelerator::OccludedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min,
                               double t_max) const {
  if (ref.kind == ShapeKind::kInstance) {
    const shapes::Instance& instance = shapes_->instances[ref.index];
    return mesh_trees_[instance.mesh].Occluded(instance.to_world.InverseRay(ray), t_min, t_max);
  }
  Candidate candidate;
  return IntersectLeaf(ref, ray, t_min, t_max, &candidate);
}

void Accelerator::Complete(const Candidate& c, const Ray& ray, bool normal, Hit* hit) const {
  hit->t = c.t;
  hit->kind = c.kind;
  hit->index = c.index;
  hit->surface = kNoSurface;
  if (c.kind == ShapeKind::kSphere) {
    hit->surface = c.index;
    hit->index = block_ids_[c.index];
    if (normal)
      hit->normal =
          shapes::NormalAt(BlockSphere(blocks_[c.index / kBlock], c.index % kBlock), ray.At(c.t));
    hit->material = shapes_->spheres[hit->index].material;
    return;
  }
  const Vec3 point = ray.At(c.t);
  if (c.kind == ShapeKind::kPlane) {
    const shapes::Plane& plane = shapes_->planes[c.index];
    hit->normal = plane.normal;
    hit->material = plane.material;
    hit->surface = c.index;
    return;
  }
  shapes::Visit(*shapes_, {c.kind, c.index}, [&](const auto& shape) {
    using T = std::decay_t<decltype(shape)>;
    if constexpr (std::is_same_v<T, shapes::Csg>) {
      hit->normal = shapes::CsgNormal(*parts_, *c.csg, point);
      hit->material = shapes::CsgMaterial(*parts_, *c.csg);
    } else if constexpr (std::is_same_v<T, shapes::Instance>) {
      hit->material = shape.material;
      if (!normal) return;
      const Vec3 local = shape.smooth ? meshes_[shape.mesh]->ShadingNormal(c.triangle, c.u, c.v)
                                      : Normalize(c.normal);
      hit->normal = shape.to_world.Direction(local);
    } else {
      hit->normal = shapes::NormalAt(shape, point);
      hit->material = shape.material;
    }
  });
}

bool Accelerator::IntersectUnboundedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min,
                                         double t_max, Candidate* candidate) const {
  return IntersectLeaf(ref, ray, t_min, t_max, candidate);
}

bool Accelerator::OccludedUnboundedLeaf(shapes::ShapeRef ref, const Ray& ray, double t_min,
                                        double t_max) const {
  return OccludedLeaf(ref, ray, t_min, t_max);
}

bool Accelerator::IntersectUnbounded(const Ray& ray, double t_min, double* closest, Candidate* best,
                                     std::uint32_t skip_plane) const {
  bool found = false;
  for (const shapes::ShapeRef ref : unbounded_) {
    if (ref.kind == ShapeKind::kPlane) {
      if (ref.index == skip_plane) continue;
      // The seed's floors and walls: tested here, without the generic leaf's dispatch.
      const double t = shapes::Intersect(shapes_->planes[ref.index], ray, t_min, *closest);
      if (t < *closest) {
        *closest = t;
        best->t = t;
        best->kind = ShapeKind::kPlane;
        best->index = ref.index;
        found = true;
      }
      continue;
    }
    // IntersectLeaf writes only on a hit, which is closer: straight into best (a Candidate
    // made and copied per shape was two memsets and a copy of ~100 bytes per ray). Out of
    // line, so that the planes' loop does not set up its call for every ray.
    if (IntersectUnboundedLeaf(ref, ray, t_min, *closest, best)) {
      *closest = best->t;
      found = true;
    }
  }
  return found;
}

namespace {

// Two rays in the lanes of SSE2 registers (the second may repeat the first), for the planes'
// tests.
struct TwoRays {
  __m128d origin[3], direction[3];
  __m128d surely_crossing;  // kSurelyCrossing * (|dx| + |dy| + |dz|), as shapes::Intersect
  // kParallelCosine * length and -kParallelCosine * length, made when first needed.
  mutable __m128d parallel_above = _mm_setzero_pd(), parallel_below = _mm_setzero_pd();
  mutable bool have_length = false;

  TwoRays(const Ray& a, const Ray& b) {
    const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
    for (int k = 0; k < 3; ++k) {
      origin[k] = _mm_set_pd(b.origin[k], a.origin[k]);
      direction[k] = _mm_set_pd(b.direction[k], a.direction[k]);
    }
    surely_crossing = _mm_mul_pd(_mm_set1_pd(shapes::kSurelyCrossing),
                                 _mm_add_pd(_mm_add_pd(_mm_and_pd(direction[0], magnitude),
                                                       _mm_and_pd(direction[1], magnitude)),
                                            _mm_and_pd(direction[2], magnitude)));
  }

  void MakeLength() const {
    if (have_length) return;
    // Length(direction): the square root of Dot(d, d), its terms added in Dot's order.
    const __m128d length = _mm_sqrt_pd(_mm_add_pd(
        _mm_add_pd(_mm_mul_pd(direction[0], direction[0]), _mm_mul_pd(direction[1], direction[1])),
        _mm_mul_pd(direction[2], direction[2])));
    parallel_above = _mm_mul_pd(_mm_set1_pd(shapes::kParallelCosine), length);
    parallel_below = _mm_mul_pd(_mm_set1_pd(-shapes::kParallelCosine), length);
    have_length = true;
  }
};

// shapes::Intersect (Plane) in both lanes, the same operations: the mask of the lanes whose
// ray crosses the plane at a t in (t_min, t_max), that t in *t. forward: t_min >= 0.
[[gnu::always_inline]] inline __m128d CrossPlane(const double normal[3], double shift,
                                                 const TwoRays& rays, bool forward, __m128d t_min,
                                                 __m128d t_max, __m128d* t) {
  const auto dot = [normal](const __m128d* v) {
    return _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(normal[0]), v[0]),
                                 _mm_mul_pd(_mm_set1_pd(normal[1]), v[1])),
                      _mm_mul_pd(_mm_set1_pd(normal[2]), v[2]));
  };
  const __m128d denominator = dot(rays.direction);
  const __m128d numerator = _mm_sub_pd(_mm_set1_pd(shift), dot(rays.origin));
  const __m128d zero = _mm_setzero_pd();
  // Going away from the plane or starting on it (where t_min >= 0), or parallel to it.
  __m128d miss = _mm_setzero_pd();
  if (forward)
    miss = _mm_or_pd(_mm_and_pd(_mm_cmple_pd(numerator, zero), _mm_cmpgt_pd(denominator, zero)),
                     _mm_and_pd(_mm_cmpge_pd(numerator, zero), _mm_cmplt_pd(denominator, zero)));
  // Parallel, where not surely crossing (the exact test answers the same in the lanes that are).
  const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  const __m128d surely = _mm_cmpgt_pd(_mm_and_pd(denominator, magnitude), rays.surely_crossing);
  if (_mm_movemask_pd(surely) != 3) {
    rays.MakeLength();
    miss = _mm_or_pd(miss, _mm_and_pd(_mm_cmpgt_pd(denominator, rays.parallel_below),
                                      _mm_cmplt_pd(denominator, rays.parallel_above)));
  }
  *t = _mm_div_pd(numerator, denominator);
  return _mm_andnot_pd(miss, _mm_and_pd(_mm_cmpgt_pd(*t, t_min), _mm_cmplt_pd(*t, t_max)));
}

// The lanes' bits of a plane that one or both rays skip (their Leaving).
inline int SkippedLanes(std::uint32_t plane, const std::uint32_t skip[2]) {
  return (plane == skip[0] ? 1 : 0) | (plane == skip[1] ? 2 : 0);
}

}  // namespace

unsigned Accelerator::IntersectUnboundedEach(const Ray* rays, int count, double t_min,
                                             const Leaving* leaving, double* closest,
                                             Candidate* best) const {
  unsigned found = 0;
  if (!planes_only_) {
    for (int r = 0; r < count; ++r)
      if (IntersectUnbounded(rays[r], t_min, &closest[r], &best[r],
                             leaving != nullptr ? leaving[r].Plane() : kNoSurface))
        found |= 1u << r;
    return found;
  }
  const bool forward = t_min >= 0;
  const __m128d low = _mm_set1_pd(t_min);
  for (int r = 0; r < count; r += 2) {
    const int second = r + 1 < count ? r + 1 : r;
    const int lanes = second != r ? 3 : 1;
    const TwoRays two(rays[r], rays[second]);
    __m128d near = _mm_set_pd(closest[second], closest[r]);
    const std::uint32_t skip[2] = {leaving != nullptr ? leaving[r].Plane() : kNoSurface,
                                   leaving != nullptr ? leaving[second].Plane() : kNoSurface};
    for (const UnboundedPlane& plane : planes_) {
      __m128d t;
      const __m128d crosses = CrossPlane(plane.normal, plane.shift, two, forward, low, near, &t);
      const int bits = _mm_movemask_pd(crosses) & lanes & ~SkippedLanes(plane.index, skip);
      if (bits == 0) continue;
      const __m128d take = _mm_castsi128_pd(_mm_set_epi64x(-(bits >> 1), -(bits & 1)));
      near = _mm_or_pd(_mm_and_pd(take, t), _mm_andnot_pd(take, near));
      alignas(16) double ts[2];
      _mm_store_pd(ts, t);
      for (int lane = 0; lane < 2; ++lane) {
        if ((bits >> lane & 1) == 0) continue;
        Candidate& c = best[r + lane];
        c.t = ts[lane];
        c.kind = ShapeKind::kPlane;
        c.index = plane.index;
      }
      found |= static_cast<unsigned>(bits) << r;
    }
    alignas(16) double out[2];
    _mm_store_pd(out, near);
    closest[r] = out[0];
    if (lanes == 3) closest[r + 1] = out[1];
  }
  return found;
}

unsigned Accelerator::OccludedUnboundedEach(const Ray* rays, int count, double t_min, double t_max,
                                            const Leaving* leaving) const {
  unsigned blocked = 0;
  if (!planes_only_) {
    for (int r = 0; r < count; ++r)
      if (OccludedUnbounded(rays[r], t_min, t_max,
                            leaving != nullptr ? leaving[r].Plane() : kNoSurface))
        blocked |= 1u << r;
    return blocked;
  }
  const bool forward = t_min >= 0;
  const __m128d low = _mm_set1_pd(t_min), high = _mm_set1_pd(t_max);
  for (int r = 0; r < count; r += 2) {
    const int second = r + 1 < count ? r + 1 : r;
    const int lanes = second != r ? 3 : 1;
    const TwoRays two(rays[r], rays[second]);
    const std::uint32_t skip[2] = {leaving != nullptr ? leaving[r].Plane() : kNoSurface,
                                   leaving != nullptr ? leaving[second].Plane() : kNoSurface};
    int bits = 0;
    for (const UnboundedPlane& plane : planes_) {
      __m128d t;
      bits |= _mm_movemask_pd(CrossPlane(plane.normal, plane.shift, two, forward, low, high, &t)) &
              ~SkippedLanes(plane.index, skip);
      if ((bits & lanes) == lanes) break;
    }
    blocked |= static_cast<unsigned>(bits & lanes) << r;
  }
  return blocked;
}

bool Accelerator::IntersectSpheres(const Ray& ray, const TraversalRay* traversal, double t_min,
                                   double* closest, Candidate* best,
                                   std::uint32_t skip_slot) const {
  if (blocks_.empty()) return false;
  // Culling runs in float (widened); each candidate is decided in double.
  avx2::SphereSlotHit hit;
  if (few_spheres_) {
    // Every packed block's leaf test, in block order (the answer does not depend on the order).
    leaf::SphereClosest spheres(few_blocks_.data(), few_ids_.data(), ray, t_min, *closest,
                                FewDense(skip_slot));
    float bound = Bound(*closest);
    for (std::uint32_t b = 0; b < few_blocks_.size(); ++b) bound = spheres(b, bound);
    if (!spheres.found) return false;
    hit = {spheres.closest, few_slot_of_dense_[spheres.slot]};
  } else if (simd_ >= SimdPath::kAvx2) {
    if (!avx2::ClosestSphere(sphere_nodes8_.data(), blocks_.data(), block_ids_.data(), ray,
                             *traversal, t_min, *closest, skip_slot, &hit))
      return false;
  } else {
    leaf::SphereClosest spheres(blocks_.data(), block_ids_.data(), ray, t_min, *closest, skip_slot);
    TraverseClosest4(sphere_nodes_.data(), TraversalRay4(*traversal), spheres.t_min_float,
                     Bound(*closest), spheres);
    if (!spheres.found) return false;
    hit = {spheres.closest, spheres.slot};
  }
  *closest = hit.t;
  best->t = hit.t;
  best->kind = ShapeKind::kSphere;
  best->index = hit.slot;
  return true;
}

bool Accelerator::IntersectOthers(const Ray& ray, const TraversalRay* traversal, double t_min,
                                  double* closest_out, Candidate* best_out) const {
  double closest = *closest_out;
  Candidate& best = *best_out;
  bool found = false;
  TriangleHit triangle;
  if (!triangles_.empty() && triangles_.Intersect(ray, t_min, closest, &triangle)) {
    closest = triangle.t;
    best.t = triangle.t;
    best.kind = ShapeKind::kTriangle;
    best.index = triangle.id;
    found = true;
  }
  found = IntersectGeneric(ray, traversal, t_min, &closest, &best) || found;
  *closest_out = closest;
  return found;
}

bool Accelerator::IntersectGeneric(const Ray& ray, const TraversalRay* traversal, double t_min,
                                   double* closest_out, Candidate* best) const {
  if (generic_.empty()) return false;
  if (one_instance_) {
    if (!IntersectLeaf(generic_[0], ray, t_min, *closest_out, best)) return false;
    *closest_out = best->t;
    return true;
  }
  double closest = *closest_out;
  bool found = false;
  TraverseClosest(generic_bvh_.nodes.data(), *traversal, RoundDown(t_min), Bound(closest),
                  [&](std::uint32_t first, std::uint32_t count, float bound) {
                    for (std::uint32_t i = first; i < first + count; ++i) {
                      if (IntersectLeaf(generic_[i], ray, t_min, closest, best)) {
                        closest = best->t;
                        found = true;
                        bound = Bound(best->t);
                      }
                    }
                    return bound;
                  });
  *closest_out = closest;
  return found;
}

bool Accelerator::Intersect(const Ray& ray, double t_min, double t_max, Hit* hit, bool normal,
                            Leaving leaving) const {
  if (shapes_ == nullptr) return false;
  double closest = t_max;
  Candidate best;
  // Unbounded shapes first: a floor hit bounds the walks below, which then skip what lies
  // beyond it.
  const bool found = IntersectUnbounded(ray, t_min, &closest, &best, leaving.Plane());
  return IntersectBounded(ray, t_min, closest, best, found, leaving.SphereSlot(), normal, hit);
}

[[gnu::always_inline]] inline bool Accelerator::IntersectBounded(const Ray& ray, double t_min,
                                                                 double closest, Candidate& best,
                                                                 bool found,
                                                                 std::uint32_t skip_slot,
                                                                 bool normal, Hit* hit) const {
  if (walks_) {
    const TraversalRay traversal(ray);
    found = IntersectSpheres(ray, &traversal, t_min, &closest, &best, skip_slot) || found;
    return IntersectRest(ray, &traversal, t_min, closest, best, found, normal, hit);
  }
  found = IntersectSpheres(ray, nullptr, t_min, &closest, &best, skip_slot) || found;
  return IntersectRest(ray, nullptr, t_min, closest, best, found, normal, hit);
}

[[gnu::always_inline]] inline bool Accelerator::IntersectRest(const Ray& ray,
                                                              const TraversalRay* traversal,
                                                              double t_min, double closest,
                                                              Candidate& best, bool found,
                                                              bool normal, Hit* hit) const {
  if (others_) found = IntersectOthers(ray, traversal, t_min, &closest, &best) || found;
  if (!found) return false;
  Complete(best, ray, normal, hit);
  return true;
}

unsigned Accelerator::IntersectEach(std::span<const Ray> rays, const Leaving* leaving, Hit* hits,
                                    bool normal) const {
  const int count = static_cast<int>(std::min<std::size_t>(rays.size(), kPacket));
  unsigned result = 0;
  if (shapes_ == nullptr) return result;
  double closest[kPacket];
  Candidate best[kPacket];
  for (int r = 0; r < count; ++r) closest[r] = kNoHit;
  unsigned found = IntersectUnboundedEach(rays.data(), count, 0, leaving, closest, best);
  if (few_spheres_ && packets_ && count >= 2) {
    // A few spheres: every one tested for eight rays at a time, then each ray's other shapes
    // (the generic BVH's walk needs the ray's TraversalRay where walks_).
    FewSpheres(rays.data(), count, 0, leaving, closest, best, &found);
    for (int r = 0; r < count; ++r) {
      const bool hit = (found >> r & 1) != 0;
      bool rest;
      if (walks_) {
        const TraversalRay traversal(rays[r]);
        rest = IntersectRest(rays[r], &traversal, 0, closest[r], best[r], hit, normal, &hits[r]);
      } else {
        rest = IntersectRest(rays[r], nullptr, 0, closest[r], best[r], hit, normal, &hits[r]);
      }
      result |= static_cast<unsigned>(rest) << r;
    }
    return result;
  }
  for (int r = 0; r < count; ++r)
    result |= static_cast<unsigned>(IntersectBounded(rays[r], 0, closest[r], best[r],
                                                     (found >> r & 1) != 0, leaving[r].SphereSlot(),
                                                     normal, &hits[r]))
              << r;
  return result;
}

namespace {

// One packet's sphere walk (avx2:: up to 8 rays, avx512:: up to 16): false when it cannot be
// one packet; else each ray's hit lowers closest[r] and fills best[r].
template <class Packet, class Candidate>
bool WalkPacket(const Accelerator& accelerator, std::span<const Ray> rays, double t_min,
                double* closest, Candidate* best, unsigned* found) {
  Packet packet(rays.data(), static_cast<int>(rays.size()), t_min);
  for (std::size_t r = 0; r < rays.size(); ++r) packet.closest[r] = closest[r];
  const auto walk = [&](const auto* nodes) {
    if constexpr (std::is_same_v<Packet, avx512::SpherePacket>) {
      return avx512::ClosestPacket(nodes, accelerator.sphere_blocks().data(),
                                   accelerator.sphere_block_ids().data(), packet);
    } else {
      return avx2::ClosestPacket(nodes, accelerator.sphere_blocks().data(),
                                 accelerator.sphere_block_ids().data(), packet);
    }
  };
  if (!(accelerator.simd() >= SimdPath::kAvx2 ? walk(accelerator.sphere_nodes8().data())
                                              : walk(accelerator.sphere_nodes().data())))
    return false;
  for (std::size_t r = 0; r < rays.size(); ++r) {
    if ((packet.found >> r & 1) == 0) continue;
    closest[r] = packet.closest[r];
    best[r].t = packet.closest[r];
    best[r].kind = ShapeKind::kSphere;
    best[r].index = packet.slot[r];
    *found |= 1u << r;
  }
  return true;
}

}  // namespace

void Accelerator::FewSpheres(const Ray* rays, int count, double t_min, const Leaving* leaving,
                             double* closest, Candidate* best, unsigned* found) const {
  for (int first = 0; first < count; first += 8) {
    const int n = std::min(count - first, 8);
    std::uint32_t skip[8];
    for (int r = 0; r < n; ++r)
      skip[r] = leaving != nullptr ? FewDense(leaving[first + r].SphereSlot()) : kNoSurface;
    avx2::SphereSlotHit sphere_hits[8];
    unsigned group_found = 0;
    avx2::ClosestFewSpheres(few_blocks_.data(), static_cast<std::uint32_t>(few_blocks_.size()),
                            few_ids_.data(), &rays[first], n, t_min, &closest[first], skip,
                            sphere_hits, &group_found);
    for (unsigned bits = group_found; bits != 0; bits &= bits - 1) {
      const int r = __builtin_ctz(bits);
      Candidate& c = best[first + r];
      closest[first + r] = c.t = sphere_hits[r].t;
      c.kind = ShapeKind::kSphere;
      c.index = few_slot_of_dense_[sphere_hits[r].slot];
    }
    *found |= group_found << first;
  }
}

bool Accelerator::PacketSpheres(std::span<const Ray> rays, double t_min, double* closest,
                                Candidate* best, unsigned* found) const {
  return packet16_ ? WalkPacket<avx512::SpherePacket>(*this, rays, t_min, closest, best, found)
                   : WalkPacket<avx2::SpherePacket>(*this, rays, t_min, closest, best, found);
}

bool Accelerator::PacketOthers(std::span<const Ray> rays, double t_min, double* closest,
                               Candidate* best, unsigned* found) const {
  // The triangle packets are of 8 rays (mesh_packet_avx2.cpp): the AVX-512 path's 16 rays go
  // 8 at a time, each 8 ray by ray where they cannot be one packet.
  if (rays.size() > static_cast<std::size_t>(avx2::kPacketSize)) {
    for (std::size_t first = 0; first < rays.size(); first += avx2::kPacketSize) {
      const std::size_t n = std::min<std::size_t>(rays.size() - first, avx2::kPacketSize);
      unsigned part = 0;
      if (!PacketOthers(rays.subspan(first, n), t_min, closest + first, best + first, &part)) {
        for (std::size_t r = first; r < first + n; ++r) {
          const TraversalRay traversal(rays[r]);
          if (IntersectOthers(rays[r], &traversal, t_min, &closest[r], &best[r]))
            part |= 1u << (r - first);
        }
      }
      *found |= part << first;
    }
    return true;
  }
  if (!triangles_.empty()) {
    TriangleHit hits[kPacket];
    unsigned hit = 0;
    if (!triangles_.IntersectPacket(rays, ~0u, t_min, closest, hits, &hit)) return false;
    for (unsigned bits = hit; bits != 0; bits &= bits - 1) {
      const int r = __builtin_ctz(bits);
      closest[r] = best[r].t = hits[r].t;
      best[r].kind = ShapeKind::kTriangle;
      best[r].index = hits[r].id;
    }
    *found |= hit;
  }
  if (generic_.empty() || PacketInstance(rays, t_min, closest, best, found)) return true;
  for (std::size_t r = 0; r < rays.size(); ++r) {
    const TraversalRay traversal(rays[r]);
    if (IntersectGeneric(rays[r], &traversal, t_min, &closest[r], &best[r])) *found |= 1u << r;
  }
  return true;
}

bool Accelerator::PacketInstance(std::span<const Ray> rays, double t_min, double* closest,
                                 Candidate* best, unsigned* found) const {
  if (!one_instance_) return false;
  // As IntersectGeneric: the instance's leaf test, in its frame.
  const shapes::Instance& instance = shapes_->instances[generic_[0].index];
  Ray local[kPacket];
  for (std::size_t r = 0; r < rays.size(); ++r) local[r] = instance.to_world.InverseRay(rays[r]);
  TriangleHit hits[kPacket];
  unsigned hit = 0;
  if (!mesh_trees_[instance.mesh].IntersectPacket(std::span(local, rays.size()), ~0u, t_min,
                                                  closest, hits, &hit))
    return false;
  for (unsigned bits = hit; bits != 0; bits &= bits - 1) {
    const int r = __builtin_ctz(bits);
    Candidate& c = best[r];
    closest[r] = c.t = hits[r].t;
    c.kind = ShapeKind::kInstance;
    c.index = generic_[0].index;
    c.triangle = hits[r].id;
    c.u = hits[r].u;
    c.v = hits[r].v;
    c.normal = hits[r].normal;
  }
  *found |= hit;
  return true;
}

unsigned Accelerator::IntersectPacket(std::span<const Ray> rays, double t_min, double t_max,
                                      Hit* hits, bool normal) const {
  const std::size_t count = std::min<std::size_t>(rays.size(), kPacket);
  unsigned result = 0;
  if (shapes_ == nullptr) return result;
  if (!packets_ || count < 2) {
    for (std::size_t r = 0; r < count; ++r)
      result |= static_cast<unsigned>(Intersect(rays[r], t_min, t_max, &hits[r], normal)) << r;
    return result;
  }
  // The AVX2 path walks 8 rays at a time.
  constexpr std::size_t kEight = avx2::kPacketSize;
  if (!packet16_ && count > kEight)
    return IntersectPacket(rays.first(kEight), t_min, t_max, hits, normal) |
           IntersectPacket(rays.subspan(kEight, count - kEight), t_min, t_max, hits + kEight,
                           normal)
               << kEight;
  double closest[kPacket];
  Candidate best[kPacket];
  unsigned found = 0;
  for (std::size_t r = 0; r < count; ++r) closest[r] = t_max;
  if (!unbounded_.empty())
    found =
        IntersectUnboundedEach(rays.data(), static_cast<int>(count), t_min, nullptr, closest, best);
  // The spheres before the others, as in Intersect (a tie goes to the part walked first).
  const bool spheres =
      blocks_.empty() || PacketSpheres(rays.first(count), t_min, closest, best, &found);
  const bool others = (triangles_.empty() && generic_.empty()) ||
                      (spheres && PacketOthers(rays.first(count), t_min, closest, best, &found));
  for (std::size_t r = 0; r < count; ++r) {
    if (!spheres || !others) {
      const TraversalRay traversal(rays[r]);
      if (!spheres && IntersectSpheres(rays[r], &traversal, t_min, &closest[r], &best[r]))
        found |= 1u << r;
      if (!others && IntersectOthers(rays[r], &traversal, t_min, &closest[r], &best[r]))
        found |= 1u << r;
    }
    if ((found >> r & 1) == 0) continue;
    Complete(best[r], rays[r], normal, &hits[r]);
    result |= 1u << r;
  }
  return result;
}

unsigned Accelerator::IntersectGroup(std::span<const Ray> rays, const Leaving* leaving, Hit* hits,
                                     bool normal) const {
  const std::size_t count = std::min<std::size_t>(rays.size(), kPacket);
  unsigned result = 0;
  if (shapes_ == nullptr) return result;
  if (!packets_ || simd_ < SimdPath::kAvx2 || blocks_.empty() || count < 2)
    return IntersectEach(rays.first(count), leaving, hits, normal);
  // Intersect's parts in its order, the spheres' walk eight rays at a time.
  constexpr int kGroup = 8;
  double closest[kPacket];
  Candidate best[kPacket];
  unsigned found = 0;
  for (std::size_t r = 0; r < count; ++r) closest[r] = kNoHit;
  found = IntersectUnboundedEach(rays.data(), static_cast<int>(count), 0, leaving, closest, best);
  for (std::size_t first = 0; first < count; first += kGroup) {
    const int n = static_cast<int>(std::min<std::size_t>(kGroup, count - first));
    std::uint32_t skip[kGroup];
    for (int r = 0; r < n; ++r) skip[r] = leaving[first + r].SphereSlot();
    avx2::SphereSlotHit sphere_hits[kGroup];
    unsigned group_found = 0;
    avx2::ClosestSpheres(sphere_nodes8_.data(), blocks_.data(), block_ids_.data(), &rays[first], n,
                         0, &closest[first], skip, sphere_hits, &group_found);
    for (unsigned bits = group_found; bits != 0; bits &= bits - 1) {
      const int r = __builtin_ctz(bits);
      Candidate& c = best[first + r];
      closest[first + r] = c.t = sphere_hits[r].t;
      c.kind = ShapeKind::kSphere;
      c.index = sphere_hits[r].slot;
    }
    found |= group_found << first;
  }
  for (std::size_t r = 0; r < count; ++r) {
    if (others_) {
      const TraversalRay traversal(rays[r]);
      if (IntersectOthers(rays[r], &traversal, 0, &closest[r], &best[r])) found |= 1u << r;
    }
    if ((found >> r & 1) == 0) continue;
    Complete(best[r], rays[r], normal, &hits[r]);
    result |= 1u << r;
  }
  return result;
}

bool Accelerator::OccludedUnbounded(const Ray& ray, double t_min, double t_max,
                                    std::uint32_t skip_plane) const {
  for (const shapes::ShapeRef ref : unbounded_) {
    if (ref.kind == ShapeKind::kPlane) {
      if (ref.index == skip_plane) continue;
      if (shapes::Intersect(shapes_->planes[ref.index], ray, t_min, t_max) != kNoHit) return true;
      continue;
    }
    if (OccludedUnboundedLeaf(ref, ray, t_min, t_max)) return true;
  }
  return false;
}

bool Accelerator::OccludedOthers(const Ray& ray, const TraversalRay& traversal, double t_min,
                                 double t_max) const {
  if (!triangles_.empty() && triangles_.Occluded(ray, t_min, t_max)) return true;
  return !generic_.empty() &&
         TraverseAny(generic_bvh_.nodes.data(), traversal, RoundDown(t_min), Bound(t_max),
                     [&](std::uint32_t first, std::uint32_t count) {
                       for (std::uint32_t i = first; i < first + count; ++i)
                         if (OccludedLeaf(generic_[i], ray, t_min, t_max)) return true;
                       return false;
                     });
}

bool Accelerator::OccludedSpheres(const Ray& ray, const TraversalRay* traversal, double t_min,
                                  double t_max, std::uint32_t skip_slot) const {
  const float t_min_float = RoundDown(t_min), t_max_float = Bound(t_max);
  if (few_spheres_) {
    const leaf::SphereAny spheres(few_blocks_.data(), ray, t_min, t_max, FewDense(skip_slot));
    for (std::uint32_t b = 0; b < few_blocks_.size(); ++b)
      if (spheres(b)) return true;
    return false;
  }
  const leaf::SphereAny spheres(blocks_.data(), ray, t_min, t_max, skip_slot);
  const LeafHint hint = any_hint;
  if (hint.tree == this && hint.block < blocks_.size() && spheres(hint.block)) return true;
  if (simd_ >= SimdPath::kAvx2
          ? avx2::Any(sphere_nodes8_.data(), *traversal, t_min_float, t_max_float, spheres)
          : TraverseAny4(sphere_nodes_.data(), TraversalRay4(*traversal), t_min_float, t_max_float,
                         spheres)) {
    any_hint = {this, spheres.hit_block};
    return true;
  }
  return false;
}

bool Accelerator::Occluded(const Ray& ray, double t_min, double t_max, Leaving leaving) const {
  if (shapes_ == nullptr) return false;
  if (OccludedUnbounded(ray, t_min, t_max, leaving.Plane())) return true;
  return OccludedBounded(ray, t_min, t_max, leaving.SphereSlot());
}

[[gnu::always_inline]] inline bool Accelerator::OccludedBounded(const Ray& ray, double t_min,
                                                                double t_max,
                                                                std::uint32_t skip_slot) const {
  const int parallel = blocks_.empty() ? 0 : ParallelOccluded(ray, t_min, t_max, skip_slot);
  if (parallel > 0) return true;
  if (!others_) return parallel < 0 && OccludedSpheresAlone(ray, t_min, t_max, skip_slot);
  const TraversalRay traversal(ray);
  if (parallel < 0 && OccludedSpheres(ray, &traversal, t_min, t_max, skip_slot)) return true;
  return OccludedOthers(ray, traversal, t_min, t_max);
}

unsigned Accelerator::OccludedEach(std::span<const Ray> rays, double t_min, double t_max,
                                   const Leaving* leaving) const {
  const int count = static_cast<int>(std::min<std::size_t>(rays.size(), kPacket));
  unsigned occluded = 0;
  if (shapes_ == nullptr) return occluded;
  occluded = OccludedUnboundedEach(rays.data(), count, t_min, t_max, leaving);
  for (int r = 0; r < count; ++r) {
    const std::uint32_t skip = leaving != nullptr ? leaving[r].SphereSlot() : kNoSurface;
    if ((occluded >> r & 1) == 0 && OccludedBounded(rays[r], t_min, t_max, skip))
      occluded |= 1u << r;
  }
  return occluded;
}

bool Accelerator::OccludedSpheresAlone(const Ray& ray, double t_min, double t_max,
                                       std::uint32_t skip_slot) const {
  if (few_spheres_) return OccludedSpheres(ray, nullptr, t_min, t_max, skip_slot);
  const TraversalRay traversal(ray);
  return OccludedSpheres(ray, &traversal, t_min, t_max, skip_slot);
}

const ParallelShadows* Accelerator::GridFor(const Vec3& direction) const {
  for (const ParallelShadows& grid : parallel_)
    if (grid.direction() == direction) return &grid;
  return nullptr;
}

int Accelerator::ParallelOccluded(const Ray& ray, double t_min, double t_max,
                                  std::uint32_t skip_slot) const {
  const ParallelShadows* grid = t_min >= 0 ? GridFor(ray.direction) : nullptr;
  if (grid == nullptr) return -1;
  return grid->Occluded(ray, t_min, t_max,
                        skip_slot == kNoSurface ? kNoSurface : block_ids_[skip_slot]);
}

bool Accelerator::Preparable(const Vec3& direction) const {
  return !shapes_->spheres.empty() && std::isfinite(direction.x) && std::isfinite(direction.y) &&
         std::isfinite(direction.z) && Dot(direction, direction) > 0;
}

void Accelerator::Keep(ParallelShadows grid) {
  if (!grid.empty()) parallel_.push_back(std::move(grid));
}

void Accelerator::PrepareDirection(const Vec3& direction) {
  if (shapes_ != nullptr && Preparable(direction) && GridFor(direction) == nullptr)
    Keep(ParallelShadows(shapes_->spheres, direction));
}

std::size_t Accelerator::prepared_directions() const { return parallel_.size(); }

unsigned Accelerator::ShadowCluster(const Ray* rays, unsigned pending) const {
  const Vec3& seed = rays[__builtin_ctz(pending)].origin;
  unsigned cluster = 0;
  for (unsigned rest = pending; rest != 0; rest &= rest - 1) {
    const int r = __builtin_ctz(rest);
    const Vec3 apart = rays[r].origin - seed;
    if (std::max({std::abs(apart.x), std::abs(apart.y), std::abs(apart.z)}) <= leaf_extent_)
      cluster |= 1u << r;
  }
  return cluster;
}

unsigned Accelerator::OccludedGroup(const Ray* rays, const Leaving* leaving, int n, double t_min,
                                    double t_max) const {
  std::uint32_t skip_slots[avx2::kShadowPacketSize];
  for (int r = 0; r < n; ++r) skip_slots[r] = leaving[r].SphereSlot();
  unsigned open = ((1u << n) - 1) & ~OccludedUnboundedEach(rays, n, t_min, t_max, leaving);
  // Rays whose origins lie far apart make a wide beam that enters many nodes: each packet holds
  // origins within a sphere leaf's size of each other; a ray alone walks alone.
  for (unsigned pending = open; pending != 0;) {
    const unsigned cluster = ShadowCluster(rays, pending);
    pending &= ~cluster;
    if ((cluster & (cluster - 1)) == 0) {
      const int r = __builtin_ctz(cluster);
      if (OccludedSpheresAlone(rays[r], t_min, t_max, skip_slots[r])) open &= ~cluster;
      continue;
    }
    avx2::ShadowPacket packet(rays, n, t_min, t_max, cluster);
    packet.skip_slots = skip_slots;
    const LeafHint hint = any_hint;
    packet.has_hint = hint.tree == this && hint.block < blocks_.size();
    packet.hint = hint.block;
    if (simd_ >= SimdPath::kAvx2)
      avx2::AnyPacket(sphere_nodes8_.data(), blocks_.data(), packet);
    else
      avx2::AnyPacket(sphere_nodes_.data(), blocks_.data(), packet);
    if (packet.occluded_any) any_hint = {this, packet.hit_block};
    open &= ~(cluster & ~packet.open);
  }
  unsigned occluded = ((1u << n) - 1) & ~open;
  for (unsigned rest = others_ ? open : 0; rest != 0; rest &= rest - 1) {
    const int r = __builtin_ctz(rest);
    if (OccludedOthers(rays[r], TraversalRay(rays[r]), t_min, t_max)) occluded |= 1u << r;
  }
  return occluded;
}

unsigned Accelerator::OccludedPacket(std::span<const Ray> rays, double t_min, double t_max,
                                     const Leaving* leaving) const {
  const int count = static_cast<int>(std::min<std::size_t>(rays.size(), kPacket));
  unsigned occluded = 0;
  if (shapes_ == nullptr) return occluded;
  Leaving none[kPacket];
  if (leaving == nullptr) leaving = none;
  for (int first = 0; first < count; first += avx2::kShadowPacketSize) {
    const int n = std::min(count - first, avx2::kShadowPacketSize);
    const Ray* group = rays.data() + first;
    if (!packets_ || blocks_.empty() || n < 2 || !avx2::ShadowRaysShareDirection(group, n)) {
      occluded |= OccludedEach(std::span<const Ray>(group, n), t_min, t_max, leaving + first)
                  << first;
      continue;
    }
    occluded |= OccludedGroup(group, leaving + first, n, t_min, t_max) << first;
  }
  return occluded;
}

}  // namespace lancer::accel
