#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "accel/bvh.h"
#include "geometry/vec3.h"
#include "shapes/box.h"
#include "shapes/plane.h"
#include "shapes/ray.h"
#include "shapes/sphere.h"

namespace lancer::accel {

enum class ShapeKind : std::uint8_t { kSphere, kBox, kPlane };

// The closest surface a ray meets.
struct Hit {
  double t = shapes::kNoHit;
  Vec3 normal;  // outward unit geometric normal (for planes: the plane's own normal)
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t index = 0;  // into the span of that kind given to the constructor
};

// A sphere rounded to float: what the accelerator stores and intersects.
struct PackedSphere {
  float x, y, z, radius;
};

// The spheres of one BVH leaf (up to 4) in SoA layout, one cache line, tested together with
// SSE. Unused lanes hold NaN, which no test accepts.
struct alignas(64) SphereBlock {
  float x[4], y[4], z[4], radius[4];
};

// Spheres read in place from an array of records that each begin like shapes::Sphere (the
// centre, then the radius) and are `stride` bytes apart: shapes::Sphere itself, or a scene's
// spheres with their material after them, without copying a million of them first.
class SphereArray {
 public:
  SphereArray() = default;
  SphereArray(std::span<const shapes::Sphere> spheres)  // NOLINT: implicit, as a span is
      : first_(reinterpret_cast<const std::byte*>(spheres.data())),
        stride_(sizeof(shapes::Sphere)),
        size_(spheres.size()) {}
  SphereArray(const std::vector<shapes::Sphere>& spheres)  // NOLINT: implicit, as a span is
      : SphereArray(std::span<const shapes::Sphere>(spheres)) {}
  SphereArray(const void* first, std::size_t stride, std::size_t size)
      : first_(static_cast<const std::byte*>(first)), stride_(stride), size_(size) {}

  shapes::Sphere operator[](std::size_t i) const {
    shapes::Sphere sphere;
    std::memcpy(&sphere, first_ + i * stride_, sizeof sphere);
    return sphere;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  const std::byte* first_ = nullptr;
  std::size_t stride_ = sizeof(shapes::Sphere);
  std::size_t size_ = 0;
};

// All the shapes of a scene, ready for ray queries: one BVH over the spheres, one over the
// boxes, and the planes (unbounded) tested one by one.
class Accelerator {
 public:
  Accelerator() = default;
  // Spheres are stored in float: the accelerator's spheres are the given ones rounded to float
  // (centre and radius), and every query answers for those.
  Accelerator(SphereArray spheres, std::span<const shapes::Box> boxes,
              std::span<const shapes::Plane> planes, const BuildOptions& options);

  // The closest hit with t in (t_min, t_max), or false.
  bool Intersect(const shapes::Ray& ray, double t_min, double t_max, Hit* hit) const;
  // Whether any shape is hit with t in (t_min, t_max).
  bool Occluded(const shapes::Ray& ray, double t_min, double t_max) const;

  // Bytes held by the BVHs and shape arrays.
  std::size_t MemoryBytes() const;
  // The sphere BVH, 4 wide; its leaf children are positions in the block array.
  const LargeVector<Bvh4Node>& sphere_nodes() const { return sphere_nodes_; }
  // The blocks of spheres the leaves point at.
  const LargeVector<SphereBlock>& sphere_blocks() const { return blocks_; }
  // The input sphere index of each lane of each block (4 per block).
  const LargeVector<std::uint32_t>& sphere_block_ids() const { return block_ids_; }

 private:
  LargeVector<Bvh4Node> sphere_nodes_;
  LargeVector<SphereBlock> blocks_;
  LargeVector<std::uint32_t> block_ids_;  // 4 per block: indices of the input spheres
  Bvh box_bvh_;
  std::vector<shapes::Box> boxes_;  // leaf order
  std::vector<shapes::Plane> planes_;
};

// The sphere rounded to float, as the accelerator stores it (radius made non-negative).
PackedSphere Pack(const shapes::Sphere& sphere);
inline shapes::Sphere Unpack(const PackedSphere& s) { return {{s.x, s.y, s.z}, s.radius}; }

}  // namespace lancer::accel
