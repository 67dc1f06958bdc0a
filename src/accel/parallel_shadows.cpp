#include "accel/parallel_shadows.h"

#include <algorithm>
#include <cmath>

#include "accel/accelerator.h"
#include "shapes/sphere.h"

namespace lancer::accel {
namespace {

// The margin, relative to the scene's size (its largest coordinate). The tests below and the
// exact test round to ~1e-16 of the coordinates they handle; 1e-7 is a billion times that,
// and a ten-millionth of the scene in width adds next to no candidates.
constexpr double kRelativeMargin = 1e-7;
// Origins up to this many scene sizes away are answered (the rounding grows with them).
constexpr double kOriginReach = 1e6;
// At most this many cells per sphere (plus a few): far-apart spheres get wider cells.
constexpr double kCellsPerSphere = 2;
// Entries allowed above kEntriesPerSphere per sphere: a few large spheres among few small ones.
constexpr std::size_t kSpareEntries = 1024;
// Cells of at most this many spheres are sorted by insertion.
constexpr std::size_t kInsertionSort = 32;

}  // namespace

ParallelShadows::ParallelShadows(std::span<const shapes::Sphere> spheres, const Vec3& direction)
    : spheres_(spheres), direction_(direction), unit_(Normalize(direction)) {
  // A basis across the direction: the axis least along it, made orthogonal.
  const double ax = std::abs(unit_.x), ay = std::abs(unit_.y), az = std::abs(unit_.z);
  const Vec3 axis =
      ax <= ay && ax <= az ? Vec3{1, 0, 0} : (ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  u_ = Normalize(Cross(unit_, axis));
  v_ = Cross(unit_, u_);

  // Each pass visits the spheres in order, rounded to float as the accelerator stores them:
  // `visit(index, centre, radius)`.
  const auto each_sphere = [&](const auto& visit) {
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const shapes::Sphere s = Unpack(Pack(spheres[i]));
      visit(static_cast<std::uint32_t>(i), s.center, s.radius);
    }
  };
  std::size_t n = 0;
  double extent = 0, radii = 0;
  each_sphere([&](std::uint32_t, const Vec3& c, double r) {
    ++n;
    radii += r;
    extent = std::max({extent, std::abs(c.x) + r, std::abs(c.y) + r, std::abs(c.z) + r});
  });
  if (n == 0 || !std::isfinite(extent) || extent <= 0) return;
  const double margin = kRelativeMargin * extent;
  // The keys are floats: rounded by up to 2^-24 of 2.8 extents (1.7e-7 of one), less than
  // two margins; the slack is four.
  slack_ = 4 * margin;
  // The entries' places on the plane are floats too (the same rounding); the cut by distance
  // from the line takes eight margins more than the radius.
  const double plane_margin = 8 * margin;
  max_origin_ = kOriginReach * extent;
  // A sphere's reach on the plane: its radius and two margins, one for the exact test's
  // rounding, one for the cells'.
  const auto reach_of = [&](double r) { return r + 2 * margin; };
  double u_lo = INFINITY, u_hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
  each_sphere([&](std::uint32_t, const Vec3& c, double r) {
    const double u = Dot(c, u_), v = Dot(c, v_), reach = reach_of(r);
    u_lo = std::min(u_lo, u - reach);
    u_hi = std::max(u_hi, u + reach);
    v_lo = std::min(v_lo, v - reach);
    v_hi = std::max(v_hi, v + reach);
  });
  // Cells twice the mean reach wide (plus a margin), wider where the spheres are far apart.
  const double width = u_hi - u_lo, height = v_hi - v_lo;
  double cell = 2 * reach_of(radii / static_cast<double>(n)) + 2 * margin;
  const double most_cells = kCellsPerSphere * static_cast<double>(n) + 64;
  if ((width / cell + 1) * (height / cell + 1) > most_cells)
    cell = std::max(cell, std::sqrt(width * height / most_cells) * 1.01 + margin);
  const double cols = std::floor(width / cell) + 1, rows = std::floor(height / cell) + 1;
  if (!(cols * rows <= 2 * most_cells)) return;
  u0_ = u_lo;
  v0_ = v_lo;
  inverse_cell_ = 1 / cell;
  columns_ = static_cast<int>(cols);
  rows_ = static_cast<int>(rows);
  const auto column = [&](double u) {
    return std::clamp(static_cast<int>((u - u0_) * inverse_cell_), 0, columns_ - 1);
  };
  const auto row = [&](double v) {
    return std::clamp(static_cast<int>((v - v0_) * inverse_cell_), 0, rows_ - 1);
  };
  // A sphere whose reach, with a margin for the cells' rounding, is at most half a cell is
  // found from the 2 x 2 cells nearest to any point of its disc when listed in its centre's
  // cell alone; a wider one is listed in every cell its disc's square overlaps.
  const double half_cell = cell / 2;
  const auto cells_of = [&](double u, double v, double r, const auto& add) {
    const double reach = reach_of(r);
    if (reach + margin <= half_cell) {
      add(static_cast<std::size_t>(row(v)) * columns_ + column(u));
      return;
    }
    const int c0 = column(u - reach), c1 = column(u + reach);
    const int r0 = row(v - reach), r1 = row(v + reach);
    for (int j = r0; j <= r1; ++j)
      for (int i = c0; i <= c1; ++i) add(static_cast<std::size_t>(j) * columns_ + i);
  };
  // Count, then place.
  const std::size_t cell_count = static_cast<std::size_t>(columns_) * rows_;
  first_.assign(cell_count + 1, 0);
  std::size_t total = 0;
  bool fits = true;
  each_sphere([&](std::uint32_t, const Vec3& c, double r) {
    if (!fits) return;
    cells_of(Dot(c, u_), Dot(c, v_), r, [&](std::size_t i) {
      ++first_[i + 1];
      ++total;
    });
    fits =
        total <= kEntriesPerSphere * n + kSpareEntries &&
        total * sizeof(Entry) + cell_count * (sizeof(std::uint32_t) + sizeof(float)) <= kMaxBytes;
  });
  if (!fits) {
    first_ = {};
    return;
  }
  for (std::size_t i = 0; i < cell_count; ++i) first_[i + 1] += first_[i];
  entries_.resize(total);
  reach_.assign(cell_count, 0);
  {
    // Each cell's next free place; first_ itself is kept.
    LargeVector<std::uint32_t> next(first_.begin(), first_.end() - 1);
    each_sphere([&](std::uint32_t id, const Vec3& c, double r) {
      const double u = Dot(c, u_), v = Dot(c, v_);
      const Entry entry{static_cast<float>(u), static_cast<float>(v),
                        static_cast<float>(Dot(c, unit_) + r), id};
      // Rounded up past the float's rounding (a relative 2^-24).
      const float reach = static_cast<float>((r + plane_margin) * (1 + 1e-6));
      cells_of(u, v, r, [&](std::size_t i) {
        entries_[next[i]++] = entry;
        reach_[i] = std::max(reach_[i], reach);
      });
    });
  }
  // Farthest along the direction first (by key; then by index, as placed).
  const auto farther = [](const Entry& a, const Entry& b) { return a.key > b.key; };
  for (std::size_t i = 0; i < cell_count; ++i) {
    Entry* begin = entries_.data() + first_[i];
    Entry* end = entries_.data() + first_[i + 1];
    if (static_cast<std::size_t>(end - begin) > kInsertionSort) {
      std::stable_sort(begin, end, farther);
      continue;
    }
    for (Entry* e = begin + 1; e < end; ++e) {
      const Entry moving = *e;
      Entry* place = e;
      for (; place > begin && farther(moving, place[-1]); --place) *place = place[-1];
      *place = moving;
    }
  }
}

int ParallelShadows::Occluded(const Ray& ray, double t_min, double t_max,
                              std::uint32_t skip) const {
  const Vec3& o = ray.origin;
  if (!(std::max({std::abs(o.x), std::abs(o.y), std::abs(o.z)}) <= max_origin_)) return -1;
  // The 2 x 2 cells nearest to where the line crosses the plane.
  const double ou = Dot(o, u_), ov = Dot(o, v_);
  const double fu = (ou - u0_) * inverse_cell_ - 0.5;
  const double fv = (ov - v0_) * inverse_cell_ - 0.5;
  if (!(fu >= -1 && fv >= -1 && fu < columns_ && fv < rows_)) return 0;
  const int i0 = static_cast<int>(std::floor(fu)), j0 = static_cast<int>(std::floor(fv));
  const int i_lo = std::max(i0, 0), i_hi = std::min(i0 + 1, columns_ - 1);
  const int j_lo = std::max(j0, 0), j_hi = std::min(j0 + 1, rows_ - 1);
  // The spheres whose key is below this are wholly behind the origin, and so are all after
  // the first of them in a cell.
  const double behind = Dot(o, unit_) - slack_;
  for (int j = j_lo; j <= j_hi; ++j) {
    for (int i = i_lo; i <= i_hi; ++i) {
      const std::size_t cell = static_cast<std::size_t>(j) * columns_ + i;
      // The line passes farther from a centre than this (the cell's largest radius, with
      // the margins): it misses that sphere.
      const double reach = reach_[cell];
      const double reach2 = reach * reach;
      const Entry* end = entries_.data() + first_[cell + 1];
      for (const Entry* e = entries_.data() + first_[cell]; e != end; ++e) {
        if (static_cast<double>(e->key) < behind) break;
        const double du = e->u - ou, dv = e->v - ov;
        // One branch for both (the surface the ray leaves passes the first test every time).
        if ((du * du + dv * dv > reach2) | (e->id == skip)) continue;
        if (shapes::Intersect(Unpack(Pack(spheres_[e->id])), ray, t_min, t_max) != kNoHit) return 1;
      }
    }
  }
  return 0;
}

std::size_t ParallelShadows::MemoryBytes() const {
  return first_.capacity() * sizeof(std::uint32_t) + reach_.capacity() * sizeof(float) +
         entries_.capacity() * sizeof(Entry);
}

}  // namespace lancer::accel
