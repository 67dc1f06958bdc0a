#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "base/huge_pages.h"
#include "geometry/ray.h"
#include "geometry/vec3.h"
#include "shapes/sphere.h"

namespace lancer::accel {

// The spheres of an accelerator as seen along one direction, for the shadow rays toward a
// light at infinity, which all have that direction (POV-Ray's light buffer, for parallel
// rays). On the plane across the direction each sphere is a disc; the plane is cut into
// square cells twice as wide as most discs (radius plus a margin far above the rounding of
// the tests), and each sphere is listed in the cell of its centre, or, if its disc is wider,
// in every cell the disc overlaps. A line of that direction can meet only the spheres listed
// in the 2 x 2 cells nearest to where it crosses the plane; each cell's spheres are listed
// from the farthest along the direction to the nearest, so that a ray stops at the first one
// wholly behind its origin. Each sphere left is tested exactly (shapes::Intersect on the
// sphere rounded to float, as the accelerator stores and the tree walks test it): the answer
// is the one a walk of the sphere tree gives.
class ParallelShadows {
 public:
  ParallelShadows() = default;
  // For the scene's `spheres`, each rounded to float here as the accelerator stores it
  // (accel::Pack), and a finite, non-zero direction; it reads nothing else, so that it can be
  // built beside the sphere tree, and reads the spheres it tests from `spheres`, which must
  // outlive it.
  // empty() where the grid would take more than kMaxBytes or list the spheres more than
  // kEntriesPerSphere times each and a thousand more (a few spheres far larger than the rest).
  ParallelShadows(std::span<const shapes::Sphere> spheres, const Vec3& direction);

  static constexpr std::size_t kMaxBytes = std::size_t{20} << 20;
  static constexpr std::size_t kEntriesPerSphere = 4;

  bool empty() const { return entries_.empty(); }
  // The direction it answers for: a ray of exactly this direction.
  const Vec3& direction() const { return direction_; }

  // Whether a sphere other than spheres[skip] meets `ray` (ray.direction ==
  // direction(), t_min >= 0) with t in (t_min, t_max): 1 or 0; -1 where it cannot say, for an
  // origin so far from the spheres that the margin would not cover the rounding.
  int Occluded(const Ray& ray, double t_min, double t_max, std::uint32_t skip) const;

  std::size_t MemoryBytes() const;
  std::size_t cells() const { return static_cast<std::size_t>(columns_) * rows_; }
  std::size_t entries() const { return entries_.size(); }

 private:
  // A sphere's centre on the plane (u, v), its key (the centre's distance along the
  // direction from the plane through 0, plus its radius), each rounded to float, and its index.
  struct Entry {
    float u, v, key;
    std::uint32_t id;
  };

  std::span<const shapes::Sphere> spheres_;

  Vec3 direction_;
  Vec3 unit_;   // direction_ normalised
  Vec3 u_, v_;  // the plane across it
  double u0_ = 0, v0_ = 0, inverse_cell_ = 0;
  int columns_ = 0, rows_ = 0;
  double slack_ = 0;       // the keys' rounding, and a margin
  double max_origin_ = 0;  // origins farther than this (largest coordinate) are not answered
  LargeVector<std::uint32_t> first_;  // cells + 1: where each cell's entries begin
  LargeVector<float> reach_;          // each cell's largest radius, with the margins
  LargeVector<Entry> entries_;
};

}  // namespace lancer::accel
