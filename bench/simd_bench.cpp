// The BVH walks on each SIMD path, in the same run: the SSE2 4-wide trees (the portable
// baseline) against the AVX2 8-wide ones, on the same shapes and rays.
//
//   build/release/bench/simd_bench --benchmark_filter=Primary
//   build/release/bench/simd_bench --benchmark_filter=Packets   (single rays against packets)
//   build/release/bench/simd_bench --benchmark_filter=ShadowPackets   (the same for shadow rays)
//   build/release/bench/simd_bench --benchmark_filter=MirrorRays   (mirror rays, with Leaving)
//   build/release/bench/simd_bench --benchmark_filter=FewSpheres   (a few spheres: walk or not)
//   build/release/bench/simd_bench --benchmark_filter=ShadowRays   (the tree walk, or the grid of
//                                                                   a prepared direction)
//   build/release/bench/simd_bench --benchmark_filter=Each   (scattered rays eight at a time:
//                                                             one by one, or the planes by two)
//
// Args: shape count, path (0 = sse2, 1 = avx2). Primary: the 800x600 pixel-centre rays of an
// 0.8 rad camera into a grid of spheres filling the view (embree_compare's scene), one thread;
// Random: rays from the origin through a cloud of random spheres (render_bench's); Mesh: the
// primary rays through a geodesic sphere of 20 n^2 triangles filling the view. MeshLeaves: the
// AVX2 mesh walk's leaf layouts side by side (after / before).
//
//   build/release/bench/simd_bench --benchmark_filter=MeshLeaves
//
// MeshPackets: the same mesh's primary rays one by one against 8-ray packets (after / before).
// RoundUp: accel::RoundUp (every walk's float bound after a hit) on doubles that round to float
// either way about as often, with a branch on the way the conversion went (/0/*, as it was
// before 2026-12-18) and without (/1/*, accel/rounding.h); independent (/*/0) or chained (/*/1).
//
//   taskset -c 1 build/release/bench/simd_bench --benchmark_filter=RoundUp
//
//   taskset -c 1 build/release/bench/simd_bench --benchmark_filter=MeshPackets
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "accel/parallel_shadows.h"
#include "accel/rounding.h"
#include "accel/wide_avx2.h"
#include "mesh/icosphere.h"
#include "render/camera.h"
#include "render/tracer.h"
#include "shapes/mesh.h"

namespace {

using namespace lancer;

accel::SimdPath PathOf(const benchmark::State& state) {
  return state.range(1) == 1 ? accel::SimdPath::kAvx2 : accel::SimdPath::kSse2;
}

// Refuses to time a path the processor lacks (it would time the other one under its name).
bool Runnable(benchmark::State& state) {
  if (PathOf(state) <= accel::DetectedSimd()) return true;
  state.SkipWithError("this processor has no AVX2");
  return false;
}

// The same for the benchmarks that run the AVX2 path whatever their arguments.
bool HasAvx2(benchmark::State& state) {
  if (accel::DetectedSimd() >= accel::SimdPath::kAvx2) return true;
  state.SkipWithError("this processor has no AVX2");
  return false;
}

std::vector<Ray> PrimaryRays(int width, int height) {
  scene::Camera camera;
  camera.angle = 0.8;
  std::vector<Ray> rays;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      rays.push_back(render::CameraRay(camera, width, height, i + 0.5, j + 0.5, 0.5, 0.5));
  return rays;
}

LargeVector<shapes::Sphere> SphereGrid(int count) {
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)) - 1e-9));
  LargeVector<shapes::Sphere> spheres;
  const double z0 = 1.2 * side;
  for (int k = 0; k < side && static_cast<int>(spheres.size()) < count; ++k)
    for (int j = 0; j < side && static_cast<int>(spheres.size()) < count; ++j)
      for (int i = 0; i < side && static_cast<int>(spheres.size()) < count; ++i)
        spheres.push_back({{i - (side - 1) / 2.0, j - (side - 1) / 2.0, z0 + k}, 0.3});
  return spheres;
}

// Closest hit of each ray in turn; items = rays.
void TraceAll(benchmark::State& state, const accel::Accelerator& accelerator,
              const std::vector<Ray>& rays) {
  std::size_t i = 0;
  for (auto _ : state) {
    accel::Hit hit;
    benchmark::DoNotOptimize(accelerator.Intersect(rays[i], 0, kNoHit, &hit));
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Primary(benchmark::State& state) {
  if (!Runnable(state)) return;
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = PathOf(state)});
  TraceAll(state, accelerator, PrimaryRays(800, 600));
}
BENCHMARK(BM_Primary)->ArgsProduct({{1000, 100000, 1000000}, {0, 1}});

LargeVector<shapes::Sphere> RandomSpheres(int count, unsigned seed) {
  std::mt19937 rng(seed);
  const double extent = std::cbrt(static_cast<double>(count));
  std::uniform_real_distribution<double> u(-extent, extent);
  LargeVector<shapes::Sphere> spheres;
  for (int i = 0; i < count; ++i) spheres.push_back({{u(rng), u(rng), 2 * extent + u(rng)}, 0.25});
  return spheres;
}

std::vector<Ray> RandomRays(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) rays.push_back({{0, 0, 0}, Normalize({u(rng), u(rng), 1})});
  return rays;
}

void BM_RandomClosest(benchmark::State& state) {
  if (!Runnable(state)) return;
  shapes::ShapeSet shape_set;
  shape_set.spheres = RandomSpheres(static_cast<int>(state.range(0)), 5);
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = PathOf(state)});
  TraceAll(state, accelerator, RandomRays(1 << 16, 6));
}
BENCHMARK(BM_RandomClosest)->ArgsProduct({{1000, 1000000}, {0, 1}});

void BM_RandomAny(benchmark::State& state) {
  if (!Runnable(state)) return;
  shapes::ShapeSet shape_set;
  shape_set.spheres = RandomSpheres(static_cast<int>(state.range(0)), 5);
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = PathOf(state)});
  const std::vector<Ray> rays = RandomRays(1 << 16, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(accelerator.Occluded(rays[i], 0, kNoHit));
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RandomAny)->ArgsProduct({{1000, 1000000}, {0, 1}});

// A few spheres (Annex A has 6) and a floor, single rays: the 4-wide tree's walk (mode 0,
// BuildOptions::simd = kSse2, the path such scenes took before) against every block's leaf
// test in turn (mode 1, the default there: Accelerator::kFewSphereBlocks). Args: sphere count,
// mode, query (0 = closest hit, 1 = any hit). The primary rays of BM_Primary. items = rays.
void BM_FewSpheres(benchmark::State& state) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  shape_set.planes.push_back({{0, 1, 0}, -1.5});
  accel::BuildOptions options;
  if (state.range(1) == 0) options.simd = accel::SimdPath::kSse2;
  const accel::Accelerator accelerator(shape_set, options);
  if (accelerator.few_spheres() != (state.range(1) == 1)) {
    state.SkipWithError("not the path asked for (LANCER_SIMD set?)");
    return;
  }
  const std::vector<Ray> rays = PrimaryRays(800, 600);
  std::size_t i = 0;
  for (auto _ : state) {
    if (state.range(2) == 0) {
      accel::Hit hit;
      benchmark::DoNotOptimize(accelerator.Intersect(rays[i], 0, kNoHit, &hit));
    } else {
      benchmark::DoNotOptimize(accelerator.Occluded(rays[i], 0, kNoHit));
    }
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FewSpheres)->ArgsProduct({{6, 16}, {0, 1}, {0, 1}});

// Primary rays in the renderer's order (each pixel's samples in turn, row by row) traced 8 at a
// time, one by one (Intersect) or as one packet (IntersectPacket), on the AVX2 path: the ratio
// of the two is what packets gain. Args: sphere count, samples per pixel (1: the 800x600
// pixel centres, a packet is 8 pixels of a row; 16: the 4x4 samples of the central 200x150
// pixels of 800x600, a packet is half a pixel's), mode (0 = one by one, 1 = packets).
// items = rays.
std::vector<Ray> SampleRays(int samples) {
  scene::Camera camera;
  camera.angle = 0.8;
  const render::CameraFrame frame = render::MakeCameraFrame(camera, 800, 600);
  const int x0 = samples == 1 ? 0 : 300, y0 = samples == 1 ? 0 : 225;
  const int x1 = samples == 1 ? 800 : 500, y1 = samples == 1 ? 600 : 375;
  std::vector<Ray> rays;
  for (int j = y0; j < y1; ++j) {
    for (int i = x0; i < x1; ++i) {
      for (int s = 0; s < samples; ++s) {
        double u, v;
        render::SampleOffset(s, samples, &u, &v);
        Ray ray;
        render::CameraRay(frame, 800, 600, i + u, j + v, 0.5, 0.5, &ray);
        rays.push_back(ray);
      }
    }
  }
  return rays;
}

void BM_Packets(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const std::vector<Ray> rays = SampleRays(static_cast<int>(state.range(1)));
  const bool packets = state.range(2) == 1;
  constexpr std::size_t kPacket = accel::Accelerator::kPacket;
  std::size_t i = 0;
  for (auto _ : state) {
    accel::Hit hits[kPacket];
    const std::span<const Ray> packet(&rays[i], kPacket);
    if (packets) {
      benchmark::DoNotOptimize(accelerator.IntersectPacket(packet, 0, kNoHit, hits));
    } else {
      for (std::size_t r = 0; r < kPacket; ++r)
        benchmark::DoNotOptimize(accelerator.Intersect(packet[r], 0, kNoHit, &hits[r]));
    }
    i += kPacket;
    if (i + kPacket > rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations() * kPacket);
}
BENCHMARK(BM_Packets)->ArgsProduct({{1000, 100000, 1000000}, {1, 16}, {0, 1}});

// The same primary rays, 16 at a time (Accelerator::kPacket), through the AVX2 path's 8-ray
// packets (two per 16 rays) and the AVX-512 path's 16-ray ones, in the same run:
//
//   taskset -c 1 build/release/bench/simd_bench --benchmark_filter=PacketWidth
//
// Args: sphere count, samples per pixel (as BM_Packets: 1, a packet is 16 pixels of a row; 16,
// one pixel's 4x4 samples), mode (0 = AVX2, 8-ray packets; 1 = AVX-512, 16-ray packets; 2 =
// AVX-512, its kernel handed 8 rays at a time). items = rays.
void BM_PacketWidth(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(2));
  if (accel::DetectedSimd() < (mode == 0 ? accel::SimdPath::kAvx2 : accel::SimdPath::kAvx512)) {
    state.SkipWithError("this processor lacks the path");
    return;
  }
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  const accel::SimdPath path = mode == 0 ? accel::SimdPath::kAvx2 : accel::SimdPath::kAvx512;
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = path});
  const std::vector<Ray> rays = SampleRays(static_cast<int>(state.range(1)));
  constexpr std::size_t kPacket = accel::Accelerator::kPacket;
  const std::size_t step = mode == 1 ? kPacket : kPacket / 2;
  std::size_t i = 0;
  for (auto _ : state) {
    accel::Hit hits[kPacket];
    for (std::size_t first = 0; first < kPacket; first += step)
      benchmark::DoNotOptimize(accelerator.IntersectPacket(
          std::span<const Ray>(&rays[i + first], step), 0, kNoHit, hits + first));
    i += kPacket;
    if (i + kPacket > rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations() * kPacket);
}
BENCHMARK(BM_PacketWidth)->ArgsProduct({{1000, 100000, 1000000}, {1, 16}, {0, 1, 2}});

// The shadow rays of the primary hits toward one light at infinity, as the renderer makes them
// (each hit point moved off its sphere, the hits of a row in turn, 8 at a time), tested one by
// one (Occluded) or as one packet (OccludedPacket) on the AVX2 path. Args: sphere count, mode
// (0 = one by one, 1 = packets). items = rays.
std::vector<Ray> ShadowRays(const accel::Accelerator& accelerator) {
  const Vec3 to_light = Normalize({-0.5, 0.8, -0.4});
  std::vector<Ray> rays;
  for (const Ray& ray : PrimaryRays(800, 600)) {
    accel::Hit hit;
    if (!accelerator.Intersect(ray, 0, kNoHit, &hit) || Dot(hit.normal, to_light) <= 0) continue;
    const Vec3 point = ray.At(hit.t);
    rays.push_back({point + hit.normal * (1e-9 * std::max(1.0, Length(point))), to_light});
  }
  return rays;
}

void BM_ShadowPackets(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const std::vector<Ray> rays = ShadowRays(accelerator);
  const bool packets = state.range(1) == 1;
  constexpr std::size_t kPacket = 8;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::span<const Ray> packet(&rays[i], kPacket);
    if (packets) {
      benchmark::DoNotOptimize(accelerator.OccludedPacket(packet, 0, kNoHit));
    } else {
      for (std::size_t r = 0; r < kPacket; ++r)
        benchmark::DoNotOptimize(accelerator.Occluded(packet[r], 0, kNoHit));
    }
    i += kPacket;
    if (i + kPacket > rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations() * kPacket);
}
BENCHMARK(BM_ShadowPackets)->ArgsProduct({{1000, 100000, 1000000}, {0, 1}});

// The mirror rays of the primary hits on the grid (a floor under it), from the hit points
// moved off the surface as the tracer moves them, each with its Leaving (accel::Leaving).
struct MirrorRay {
  Ray ray;
  accel::Leaving leaving;
};
MirrorRay MirrorOf(const Ray& ray, const accel::Hit& hit) {
  const Vec3 direction = Normalize(ray.direction), point = ray.At(hit.t);
  const bool inner = Dot(hit.normal, direction) > 0;
  const Vec3 normal = inner ? -hit.normal : hit.normal;
  return {{point + normal * render::SurfaceOffset(ray.origin, point),
           direction - normal * (2 * Dot(direction, normal))},
          accel::LeavingSurface(hit, !inner)};
}
std::vector<MirrorRay> MirrorRays(const accel::Accelerator& accelerator) {
  std::vector<MirrorRay> rays;
  for (const Ray& ray : PrimaryRays(800, 600)) {
    accel::Hit hit;
    if (accelerator.Intersect(ray, 0, kNoHit, &hit)) rays.push_back(MirrorOf(ray, hit));
  }
  return rays;
}

// SphereGrid(count) over a floor.
shapes::ShapeSet GridOverAFloor(int count) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(count);
  shape_set.planes.push_back({{0, 1, 0}, -0.6 * std::cbrt(static_cast<double>(count))});
  return shape_set;
}

// Mirror rays one by one, their own surface tested (0) or skipped (1, Leaving), on the AVX2
// path; items = rays. The answers are the same (leaving_test.cpp).
void BM_MirrorRays(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const shapes::ShapeSet shape_set = GridOverAFloor(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const std::vector<MirrorRay> rays = MirrorRays(accelerator);
  const bool leaving = state.range(1) == 1;
  std::size_t i = 0;
  for (auto _ : state) {
    accel::Hit hit;
    const MirrorRay& r = rays[i];
    benchmark::DoNotOptimize(accelerator.Intersect(r.ray, 0, kNoHit, &hit, true,
                                                   leaving ? r.leaving : accel::Leaving{}));
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MirrorRays)->ArgsProduct({{1000, 100000}, {0, 1}});

// The mirror rays of the sphere hits of each 4 x 2 pixel block (the tracer's 8-ray packets),
// as groups of up to eight.
std::vector<std::vector<MirrorRay>> MirrorGroups(const accel::Accelerator& accelerator) {
  constexpr int kWidth = 800, kHeight = 600;
  const std::vector<Ray> primary = PrimaryRays(kWidth, kHeight);
  std::vector<std::vector<MirrorRay>> groups;
  for (int by = 0; by < kHeight; by += 2)
    for (int bx = 0; bx < kWidth; bx += 4) {
      std::vector<MirrorRay> group;
      for (int j = by; j < by + 2; ++j)
        for (int i = bx; i < bx + 4; ++i) {
          const Ray& ray = primary[j * kWidth + i];
          accel::Hit hit;
          if (accelerator.Intersect(ray, 0, kNoHit, &hit) && hit.kind == accel::ShapeKind::kSphere)
            group.push_back(MirrorOf(ray, hit));
        }
      if (!group.empty()) groups.push_back(group);
    }
  return groups;
}

// One group's sphere walk: the group walk (grouped) or each ray's own; returns the hits' bits.
unsigned WalkGroup(const accel::Accelerator& accelerator, const std::vector<MirrorRay>& group,
                   bool grouped, accel::avx2::SphereSlotHit* hits) {
  Ray rays[8];
  double t_max[8];
  std::uint32_t skip[8];
  const int n = static_cast<int>(group.size());
  for (int i = 0; i < n; ++i) {
    rays[i] = group[i].ray;
    t_max[i] = kNoHit;
    skip[i] = group[i].leaving.SphereSlot();
  }
  const auto* nodes = accelerator.sphere_nodes8().data();
  const auto* blocks = accelerator.sphere_blocks().data();
  const auto* ids = accelerator.sphere_block_ids().data();
  unsigned found = 0;
  if (grouped) {
    accel::avx2::ClosestSpheres(nodes, blocks, ids, rays, n, 0, t_max, skip, hits, &found);
  } else {
    for (int i = 0; i < n; ++i)
      found |= static_cast<unsigned>(accel::avx2::ClosestSphere(nodes, blocks, ids, rays[i],
                                                                accel::TraversalRay(rays[i]), 0,
                                                                kNoHit, skip[i], &hits[i]))
               << i;
  }
  return found;
}

// The sphere tree's walk of those groups, each ray's own (0) or the group walk (1,
// avx2::ClosestSpheres); items = rays. mismatches: rays whose answers differ (0).
void BM_MirrorGroups(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const shapes::ShapeSet shape_set = GridOverAFloor(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const auto groups = MirrorGroups(accelerator);
  const bool grouped = state.range(1) == 1;
  int mismatches = 0;
  for (const auto& group : groups) {
    accel::avx2::SphereSlotHit own[8], together[8];
    const unsigned a = WalkGroup(accelerator, group, false, own);
    const unsigned b = WalkGroup(accelerator, group, true, together);
    for (std::size_t i = 0; i < group.size(); ++i)
      mismatches +=
          (a >> i & 1) != (b >> i & 1) ||
          ((a >> i & 1) && (own[i].t != together[i].t || own[i].slot != together[i].slot));
  }
  std::size_t g = 0, rays = 0;
  for (auto _ : state) {
    accel::avx2::SphereSlotHit hits[8];
    benchmark::DoNotOptimize(WalkGroup(accelerator, groups[g], grouped, hits));
    benchmark::DoNotOptimize(hits);
    rays += groups[g].size();
    if (++g == groups.size()) g = 0;
  }
  state.counters["mismatches"] = mismatches;
  state.SetItemsProcessed(static_cast<std::int64_t>(rays));
}
BENCHMARK(BM_MirrorGroups)->ArgsProduct({{1000, 100000}, {0, 1}});

// The shadow rays toward a light at infinity from the surfaces that the primary rays and
// their mirror rays hit (the tracer's rays: moved off the surface, each with its Leaving).
constexpr Vec3 kToLight{0.45, 0.8, -0.4};
std::vector<MirrorRay> SecondaryShadowRays(const accel::Accelerator& accelerator) {
  std::vector<MirrorRay> rays;
  const auto add = [&](const Ray& ray, const accel::Hit& hit) {
    const Vec3 point = ray.At(hit.t);
    const bool inner = Dot(hit.normal, ray.direction) > 0;
    const Vec3 normal = inner ? -hit.normal : hit.normal;
    if (Dot(normal, kToLight) <= 0) return;
    rays.push_back({{point + normal * render::SurfaceOffset(ray.origin, point), kToLight},
                    accel::LeavingSurface(hit, !inner)});
  };
  for (const Ray& ray : PrimaryRays(800, 600)) {
    accel::Hit hit;
    if (accelerator.Intersect(ray, 0, kNoHit, &hit)) add(ray, hit);
  }
  for (const MirrorRay& mirror : MirrorRays(accelerator)) {
    accel::Hit hit;
    if (accelerator.Intersect(mirror.ray, 0, kNoHit, &hit, true, mirror.leaving))
      add(mirror.ray, hit);
  }
  return rays;
}

// Those shadow rays one by one, through the sphere tree's any-hit walk (0) or the grid of
// the prepared direction (1, ParallelShadows), on the AVX2 path; items = rays. The answers
// are the same (parallel_shadows_test.cpp).
void BM_ShadowRays(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const shapes::ShapeSet shape_set = GridOverAFloor(static_cast<int>(state.range(0)));
  accel::Accelerator accelerator(shape_set, {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const std::vector<MirrorRay> rays = SecondaryShadowRays(accelerator);
  if (state.range(1) == 1) accelerator.PrepareDirection(kToLight);
  std::size_t i = 0;
  for (auto _ : state) {
    const MirrorRay& r = rays[i];
    benchmark::DoNotOptimize(accelerator.Occluded(r.ray, 0, kNoHit, r.leaving));
    if (++i == rays.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ShadowRays)->ArgsProduct({{1000, 100000, 1000000}, {0, 1}});

// Annex A's shapes (six spheres, a floor), in the frame of SphereGrid's camera.
shapes::ShapeSet AnnexLike() {
  shapes::ShapeSet shape_set;
  shape_set.spheres.push_back({{0, 0.5, 12}, 4});
  for (int i = 0; i < 5; ++i) shape_set.spheres.push_back({{-2.0 + i, -2.4, 7}, 0.4});
  shape_set.planes.push_back({Normalize({0, 1, 0.08}), -3});
  return shape_set;
}

// The mirror rays (Each: 0) or those shadow rays through the prepared direction (1), eight at
// a time as the tracer hands the scattered ones of a packet, each alone (Intersect, Occluded:
// the second argument 0) or together (IntersectEach, OccludedEach: 1): the floor tested two
// rays at a time, and among a few spheres every sphere for eight rays at once. Third
// argument: the 10^3 grid over a floor, on the AVX2 path (0), or AnnexLike (1, the path
// chosen for a few spheres). items = rays. The answers are the same (group_test.cpp).
void BM_Each(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const bool annex = state.range(2) == 1;
  const shapes::ShapeSet shape_set = annex ? AnnexLike() : GridOverAFloor(1000);
  accel::Accelerator accelerator(
      shape_set, annex ? accel::BuildOptions{.threads = 2}
                       : accel::BuildOptions{.threads = 2, .simd = accel::SimdPath::kAvx2});
  const bool shadows = state.range(0) == 1, each = state.range(1) == 1;
  const std::vector<MirrorRay> secondary =
      shadows ? SecondaryShadowRays(accelerator) : MirrorRays(accelerator);
  if (shadows) accelerator.PrepareDirection(kToLight);
  constexpr std::size_t kEight = 8;
  const std::size_t groups = secondary.size() / kEight;
  std::vector<Ray> rays;
  std::vector<accel::Leaving> leaving;
  for (std::size_t i = 0; i < groups * kEight; ++i) {
    rays.push_back(secondary[i].ray);
    leaving.push_back(secondary[i].leaving);
  }
  std::size_t g = 0;
  for (auto _ : state) {
    const std::span<const Ray> group(&rays[g * kEight], kEight);
    const accel::Leaving* from = &leaving[g * kEight];
    unsigned bits = 0;
    accel::Hit hits[kEight];
    if (shadows && each) {
      bits = accelerator.OccludedEach(group, 0, kNoHit, from);
    } else if (shadows) {
      for (std::size_t r = 0; r < kEight; ++r)
        bits |= static_cast<unsigned>(accelerator.Occluded(group[r], 0, kNoHit, from[r])) << r;
    } else if (each) {
      bits = accelerator.IntersectEach(group, from, hits);
    } else {
      for (std::size_t r = 0; r < kEight; ++r)
        bits |= static_cast<unsigned>(
                    accelerator.Intersect(group[r], 0, kNoHit, &hits[r], true, from[r]))
                << r;
    }
    benchmark::DoNotOptimize(bits);
    benchmark::DoNotOptimize(hits);
    if (++g == groups) g = 0;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kEight));
}
BENCHMARK(BM_Each)->ArgsProduct({{0, 1}, {0, 1}, {0, 1}});

// The smallest float >= v, as accel::RoundUp was: a branch on whether the conversion rounded
// down (kept here as the baseline of BM_RoundUp).
float RoundUpWithABranch(double v) {
  const float f = static_cast<float>(v);
  return f < v ? accel::NextUp(f) : f;
}

// Over 4096 distances in (0, 100) in random order; items = roundings. Second argument: each
// rounding independent of the others (0; their sum kept), or each fed by the one before (1:
// carry * 0 added to the next distance), so that a mispredicted branch is the cost in the
// first and the operations' latency in the second, where a predicted branch lets the next
// rounding start before the comparison is known. A walk has both: its bound after a hit is
// its next slab tests' operand.
void BM_RoundUp(benchmark::State& state) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> distance(0, 100);
  std::vector<double> values(4096);
  for (double& v : values) v = distance(rng);
  const bool branchless = state.range(0) == 1, chained = state.range(1) == 1;
  const auto round = [branchless](double v) {
    return branchless ? accel::RoundUp(v) : RoundUpWithABranch(v);
  };
  for (auto _ : state) {
    float carry = 0, sum = 0;
    if (chained) {
      for (const double v : values) carry = round(v + static_cast<double>(carry) * 0.0);
    } else {
      for (const double v : values) sum += round(v);
    }
    benchmark::DoNotOptimize(carry);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(values.size()));
}
BENCHMARK(BM_RoundUp)->ArgsProduct({{0, 1}, {0, 1}});

// Preparing a direction: the grid of the spheres across it; items = spheres.
void BM_PrepareDirection(benchmark::State& state) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = SphereGrid(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const accel::ParallelShadows grid(shape_set.spheres, kToLight);
    benchmark::DoNotOptimize(grid.entries());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PrepareDirection)->Arg(1000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// A geodesic sphere of 20 n^2 triangles, one instance of it filling the view.
struct IcosphereScene {
  explicit IcosphereScene(int n) {
    const bench::Icosphere ico = bench::MakeIcosphere(n);
    auto mesh = std::make_shared<shapes::Mesh>();
    mesh->positions = ico.positions;
    mesh->indices = ico.indices;
    shapes::Finish(*mesh);
    meshes = {mesh};
    shape_set.instances.push_back({0, Similarity::Translation({0, 0, 2.2}), false, 0});
  }
  shapes::ShapeSet shape_set;
  std::vector<std::shared_ptr<const shapes::Mesh>> meshes;
};

// Args: icosphere frequency n (20 n^2 triangles), path.
void BM_Mesh(benchmark::State& state) {
  if (!Runnable(state)) return;
  const IcosphereScene scene(static_cast<int>(state.range(0)));
  const accel::Accelerator accelerator(scene.shape_set, shapes::CsgParts{}, scene.meshes,
                                       {.threads = 2, .simd = PathOf(state)});
  TraceAll(state, accelerator, PrimaryRays(800, 600));
}
BENCHMARK(BM_Mesh)->ArgsProduct({{71, 224}, {0, 1}})->Unit(benchmark::kNanosecond);

// The AVX2 mesh walk with 8-triangle leaves (after) against the same tree with 4-triangle
// leaves (before: the layout until 8-wide leaves), in the same run: each iteration traces the
// next 1024 primary rays through both, alternating which goes first, each timed on its own.
// Counters: Mrays/s of each, and after / before. Arg: icosphere frequency n.
void BM_MeshLeaves(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const IcosphereScene scene(static_cast<int>(state.range(0)));
  const accel::BuildOptions four{
      .threads = 2, .simd = accel::SimdPath::kAvx2, .avx2_triangle_leaf = 4};
  const accel::BuildOptions eight{.threads = 2, .simd = accel::SimdPath::kAvx2};
  const accel::Accelerator before(scene.shape_set, shapes::CsgParts{}, scene.meshes, four);
  const accel::Accelerator after(scene.shape_set, shapes::CsgParts{}, scene.meshes, eight);
  const std::vector<Ray> rays = PrimaryRays(800, 600);
  constexpr std::size_t kChunk = 1024;
  double seconds[2] = {0, 0};
  std::size_t first = 0, traced = 0;
  bool swap = false;
  for (auto _ : state) {
    const std::size_t last = std::min(first + kChunk, rays.size());
    for (int k = 0; k < 2; ++k) {
      const int which = (k == 1) != swap;  // 0: before, 1: after
      const accel::Accelerator& accelerator = which == 0 ? before : after;
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t r = first; r < last; ++r) {
        accel::Hit hit;
        benchmark::DoNotOptimize(accelerator.Intersect(rays[r], 0, kNoHit, &hit));
      }
      seconds[which] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    traced += last - first;
    first = last == rays.size() ? 0 : last;
    swap = !swap;
  }
  state.counters["before_Mrays"] = traced / seconds[0] / 1e6;
  state.counters["after_Mrays"] = traced / seconds[1] / 1e6;
  state.counters["after/before"] = seconds[0] / seconds[1];
  state.SetItemsProcessed(2 * traced);
}
BENCHMARK(BM_MeshLeaves)->Arg(224)->Unit(benchmark::kMicrosecond)->MinTime(5);

// The primary rays of the renderer's order (SampleRays) through the icosphere instance of
// 1,003,520 triangles (n = 224) on the AVX2 path, 8 at a time: one by one (Intersect: before)
// against one packet (IntersectPacket: after, the mesh's tree walked once for the 8 rays), in
// the same run: each iteration traces the next 1024 rays both ways, alternating which goes
// first, each timed on its own. Counters: Mrays/s of each, and after / before. Arg: samples
// per pixel (1: the 800x600 pixel centres; 16: the central 200x150 pixels' 4x4 samples).
void BM_MeshPackets(benchmark::State& state) {
  if (!HasAvx2(state)) return;
  const IcosphereScene scene(224);
  const accel::Accelerator accelerator(scene.shape_set, shapes::CsgParts{}, scene.meshes,
                                       {.threads = 2, .simd = accel::SimdPath::kAvx2});
  const std::vector<Ray> rays = SampleRays(static_cast<int>(state.range(0)));
  constexpr std::size_t kPacket = accel::Accelerator::kPacket, kChunk = 1024;
  double seconds[2] = {0, 0};
  std::size_t first = 0, traced = 0;
  bool swap = false;
  for (auto _ : state) {
    const std::size_t last = std::min(first + kChunk, rays.size() / kPacket * kPacket);
    for (int k = 0; k < 2; ++k) {
      const int which = (k == 1) != swap;  // 0: one by one, 1: packets
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t r = first; r < last; r += kPacket) {
        accel::Hit hits[kPacket];
        const std::span<const Ray> packet(&rays[r], kPacket);
        if (which == 1) {
          benchmark::DoNotOptimize(accelerator.IntersectPacket(packet, 0, kNoHit, hits));
        } else {
          for (std::size_t i = 0; i < kPacket; ++i)
            benchmark::DoNotOptimize(accelerator.Intersect(packet[i], 0, kNoHit, &hits[i]));
        }
      }
      seconds[which] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    traced += last - first;
    first = last == rays.size() / kPacket * kPacket ? 0 : last;
    swap = !swap;
  }
  state.counters["single_Mrays"] = traced / seconds[0] / 1e6;
  state.counters["packet_Mrays"] = traced / seconds[1] / 1e6;
  state.counters["packet/single"] = seconds[0] / seconds[1];
  state.SetItemsProcessed(2 * traced);
}
BENCHMARK(BM_MeshPackets)->Arg(1)->Arg(16)->Unit(benchmark::kMicrosecond)->MinTime(5);

}  // namespace

BENCHMARK_MAIN();
