// Micro-benchmarks of the renderer half: shape kernels, BVH build, BVH traversal, the tiles'
// order.
//
//   build/release/bench/render_bench --benchmark_filter=TileBands
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "e2e/grid_layout.h"
#include "geometry/rotation.h"
#include "render/lights.h"
#include "render/renderer.h"
#include "shapes/box.h"
#include "shapes/plane.h"
#include "shapes/sphere.h"

namespace {

using namespace lancer;

std::vector<Ray> RandomRays(int count, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) rays.push_back({{0, 0, 0}, Normalize({u(rng), u(rng), 1})});
  return rays;
}

// Random rays from the origin into a cube of random spheres in front of it.
LargeVector<shapes::Sphere> RandomSpheres(int count, unsigned seed) {
  std::mt19937 rng(seed);
  const double extent = std::cbrt(static_cast<double>(count));
  std::uniform_real_distribution<double> u(-extent, extent);
  LargeVector<shapes::Sphere> spheres;
  spheres.reserve(count);
  for (int i = 0; i < count; ++i) spheres.push_back({{u(rng), u(rng), 2 * extent + u(rng)}, 0.25});
  return spheres;
}

void BM_RaySphere(benchmark::State& state) {
  const std::vector<Ray> rays = RandomRays(1024, 0.3, 1);
  const shapes::Sphere sphere{{0, 0, 10}, 2};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shapes::Intersect(sphere, rays[i++ & 1023], 0, kNoHit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RaySphere);

void BM_RayBox(benchmark::State& state) {
  const std::vector<Ray> rays = RandomRays(1024, 0.3, 2);
  const shapes::Box box{{0, 0, 10}, {1, 2, 1.5}, RotationXYZ({0.3, 0.4, 0.5})};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shapes::Intersect(box, rays[i++ & 1023], 0, kNoHit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayBox);

void BM_RayPlane(benchmark::State& state) {
  const std::vector<Ray> rays = RandomRays(1024, 1, 3);
  const shapes::Plane plane{Normalize({0.1, 1, 0.2}), -1};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shapes::Intersect(plane, rays[i++ & 1023], 0, kNoHit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RayPlane);

// Args: sphere count, build threads.
void BM_BuildSpheres(benchmark::State& state) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = RandomSpheres(static_cast<int>(state.range(0)), 4);
  for (auto _ : state) {
    const accel::Accelerator accelerator(
        shape_set, {.max_leaf_size = 4, .threads = static_cast<int>(state.range(1))});
    benchmark::DoNotOptimize(accelerator.MemoryBytes());
    state.counters["bytes"] = static_cast<double>(accelerator.MemoryBytes());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BuildSpheres)
    ->ArgsProduct({{1000, 100000, 1000000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Args: sphere count. One thread, rays from the origin through the cloud of spheres.
void BM_ClosestHit(benchmark::State& state) {
  const LargeVector<shapes::Sphere> spheres = RandomSpheres(static_cast<int>(state.range(0)), 5);
  shapes::ShapeSet shape_set;
  shape_set.spheres.assign(spheres.begin(), spheres.end());
  const accel::Accelerator accelerator(shape_set, {});
  const std::vector<Ray> rays = RandomRays(1 << 16, 0.45, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    accel::Hit hit;
    benchmark::DoNotOptimize(accelerator.Intersect(rays[i++ & 0xFFFF], 0, kNoHit, &hit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestHit)->Arg(1000)->Arg(100000)->Arg(1000000);

void BM_AnyHit(benchmark::State& state) {
  const LargeVector<shapes::Sphere> spheres = RandomSpheres(static_cast<int>(state.range(0)), 5);
  shapes::ShapeSet shape_set;
  shape_set.spheres.assign(spheres.begin(), spheres.end());
  const accel::Accelerator accelerator(shape_set, {});
  const std::vector<Ray> rays = RandomRays(1 << 16, 0.45, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(accelerator.Occluded(rays[i++ & 0xFFFF], 0, kNoHit));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AnyHit)->Arg(1000)->Arg(100000)->Arg(1000000);

// make bench's grid (bench/e2e/grid_layout.h: the layout grid_scene writes), with three
// mirror textures where grid_scene has six.
scene::Scene GridScene(int count) {
  const bench::GridLayout grid(count);
  scene::Scene scene;
  scene.ambient = {bench::kGridAmbient, bench::kGridAmbient, bench::kGridAmbient};
  scene.camera.angle = bench::kGridCameraAngle;
  const auto mirror = [](double ks, double phong, double reflect, Vec3 colour) {
    scene::Material material;
    material.kd = 0.8;
    material.ks = ks;
    material.phong = phong;
    material.reflect = reflect;
    material.color = colour;
    return material;
  };
  scene.materials.push_back(mirror(0.2, 5, 0.2, {0.8, 0.8, 0.8}));
  for (const Vec3 colour : {Vec3{0.9, 0.3, 0.2}, Vec3{0.3, 0.8, 0.35}, Vec3{0.3, 0.55, 0.9}})
    scene.materials.push_back(mirror(0.3, 20, 0.3, colour));
  const double intensity = bench::kGridLightIntensity;
  scene.lights.emplace_back(bench::GridLayout::LightDirection(),
                            Vec3{intensity, intensity, intensity});
  scene.planes.push_back({{0, 1, 0}, grid.floor_y, 0});
  const int side = grid.side;
  for (int n = 0; n < count; ++n)
    scene.spheres.push_back({grid.Center(n % side, n / side % side, n / (side * side)),
                             bench::kGridRadius, static_cast<std::uint32_t>(1 + n % 3)});
  return scene;
}

// An 800x600 frame of GridScene(count), 1 spp, depth 5, one thread, its tiles in bands of
// `band` rows (render::TileAt; 1 = row after row, as before 2026-12-18). The same pixels.
// Args: sphere count, band.
void BM_TileBands(benchmark::State& state) {
  const scene::Scene scene = GridScene(static_cast<int>(state.range(0)));
  const render::RenderOptions options{.width = 800,
                                      .height = 600,
                                      .samples_per_pixel = 1,
                                      .threads = 1,
                                      .depth = 5,
                                      .tile_band = static_cast<int>(state.range(1))};
  const render::FrameRenderer renderer(scene, options);
  std::vector<std::uint8_t> rgb(800 * 600 * 3);
  std::uint64_t rays = 0;
  for (auto _ : state) rays += renderer.RenderRect({0, 0, 800, 600}, rgb.data(), {}, nullptr);
  state.SetItemsProcessed(static_cast<std::int64_t>(rays));
}
BENCHMARK(BM_TileBands)
    ->ArgsProduct({{1000, 1000000}, {1, 4}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

// The samples of an area light (radius 1, 16 samples) seen from 1024 points of a floor, all
// of them per iteration, the way the tracer takes them (/x/0: one LightSampler per point and
// light, which computes the disc's frame, its turn and the spot's cosines once) and the way it
// took them before (/x/1: all of that again for every sample, as SampleLight did). The
// samples are the same. Args: 0 a point light, 1 a spot light; the way.
void BM_AreaLightSamples(benchmark::State& state) {
  scene::Light light;
  light.kind = state.range(0) == 1 ? scene::LightKind::kSpot : scene::LightKind::kPoint;
  light.position = {0, 4, 0};
  light.direction = {0, -1, 0};
  light.angle = 0.5;
  light.falloff = 0.9;
  light.radius = 1;
  light.samples = 16;
  const bool per_sample = state.range(1) == 1;
  std::vector<Vec3> points;
  for (int i = 0; i < 1024; ++i) points.push_back({(i % 32) * 0.25 - 4, 0, (i / 32) * 0.25 - 4});
  const render::SpotCone cone(light);
  for (auto _ : state) {
    for (const Vec3& point : points) {
      const double spin = render::PointSpin(point);
      const render::LightSampler sampler(light, cone, point, spin);
      for (int k = 0; k < sampler.count(); ++k) {
        if (per_sample) {
          const render::SpotCone again(light);
          benchmark::DoNotOptimize(render::LightSampler(light, again, point, spin).Sample(k));
        } else {
          benchmark::DoNotOptimize(sampler.Sample(k));
        }
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * points.size() * light.samples);
}
BENCHMARK(BM_AreaLightSamples)->ArgsProduct({{0, 1}, {0, 1}});

BENCHMARK_MAIN();
