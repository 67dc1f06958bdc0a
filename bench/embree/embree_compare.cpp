// Primary-ray throughput of Lancer's BVH against Embree 3 on the same spheres and rays.
//
//   embree_compare [--quick]
//
// For N = 10^3, 10^5, 10^6 spheres on a regular grid filling the view, traces the 800x600
// pixel-centre primary rays (closest hit) through lancer::accel::Accelerator::Intersect and
// through rtcIntersect1 on an RTC_GEOMETRY_TYPE_SPHERE_POINT geometry, with 1 and 2 threads,
// and prints build times, Mrays/s and the ratio Lancer / Embree. Each figure is the best of
// several passes. Hits are cross-checked (same sphere for every ray).
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "accel/accelerator.h"
#include "base/parallel.h"
#include "base/timer.h"
#include "render/camera.h"

namespace {

using lancer::Ray;
using lancer::Stopwatch;
using lancer::Vec3;
using lancer::accel::Accelerator;
using lancer::shapes::Sphere;

constexpr int kWidth = 800, kHeight = 600;

std::vector<Sphere> SphereGrid(int count) {
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)) - 1e-9));
  std::vector<Sphere> spheres;
  spheres.reserve(count);
  // Unit spacing, centred on the view axis, the front layer far enough to fill the 0.8 rad view.
  const double z0 = 1.2 * side;
  for (int k = 0; k < side && static_cast<int>(spheres.size()) < count; ++k)
    for (int j = 0; j < side && static_cast<int>(spheres.size()) < count; ++j)
      for (int i = 0; i < side && static_cast<int>(spheres.size()) < count; ++i)
        spheres.push_back({{i - (side - 1) / 2.0, j - (side - 1) / 2.0, z0 + k}, 0.3});
  return spheres;
}

std::vector<Ray> PrimaryRays() {
  lancer::scene::Camera camera;
  camera.angle = 0.8;
  std::vector<Ray> rays;
  rays.reserve(kWidth * kHeight);
  for (int j = 0; j < kHeight; ++j)
    for (int i = 0; i < kWidth; ++i)
      rays.push_back(
          lancer::render::CameraRay(camera, kWidth, kHeight, i + 0.5, j + 0.5, 0.5, 0.5));
  return rays;
}

// Runs trace(first, last) over the rays on `threads` threads, in chunks handed out dynamically.
template <class Trace>
double TimePass(int threads, std::size_t ray_count, Trace&& trace) {
  constexpr std::size_t kChunk = 1024;
  std::atomic<std::size_t> next{0};
  Stopwatch watch;
  lancer::RunOnThreads(threads, [&](int) {
    for (;;) {
      const std::size_t first = next.fetch_add(kChunk);
      if (first >= ray_count) break;
      trace(first, std::min(first + kChunk, ray_count));
    }
  });
  return watch.Seconds();
}

template <class Trace>
double BestMrays(int threads, std::size_t ray_count, int passes, Trace&& trace) {
  double best = 1e30;
  for (int p = 0; p < passes; ++p) best = std::min(best, TimePass(threads, ray_count, trace));
  return ray_count / best / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int passes = quick ? 2 : 7;
  const std::vector<Ray> rays = PrimaryRays();
  std::printf("%zu primary rays (%dx%d), best of %d passes\n\n", rays.size(), kWidth, kHeight,
              passes);
  std::printf("%9s %7s %12s %12s %12s %12s %7s %9s\n", "spheres", "threads", "lancer_build",
              "embree_build", "lancer_Mr/s", "embree_Mr/s", "ratio", "mismatch");
  for (int count : {1000, 100000, 1000000}) {
    const std::vector<Sphere> spheres = SphereGrid(count);
    for (int threads : {1, 2}) {
      Stopwatch lancer_build;
      lancer::shapes::ShapeSet shape_set;
      shape_set.spheres = spheres;
      const Accelerator accelerator(shape_set, {.max_leaf_size = 4, .threads = threads});
      const double lancer_build_seconds = lancer_build.Seconds();

      const std::string config = "threads=" + std::to_string(threads);
      RTCDevice device = rtcNewDevice(config.c_str());
      RTCScene scene = rtcNewScene(device);
      RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
      auto* vertices = static_cast<float*>(
          rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                  4 * sizeof(float), spheres.size()));
      for (std::size_t i = 0; i < spheres.size(); ++i) {
        const lancer::accel::PackedSphere s = lancer::accel::Pack(spheres[i]);
        vertices[4 * i + 0] = s.x;
        vertices[4 * i + 1] = s.y;
        vertices[4 * i + 2] = s.z;
        vertices[4 * i + 3] = s.radius;
      }
      rtcCommitGeometry(geometry);
      rtcAttachGeometry(scene, geometry);
      rtcReleaseGeometry(geometry);
      Stopwatch embree_build;
      rtcCommitScene(scene);
      const double embree_build_seconds = embree_build.Seconds();

      std::vector<std::uint32_t> lancer_hits(rays.size()), embree_hits(rays.size());
      const double lancer_mrays =
          BestMrays(threads, rays.size(), passes, [&](std::size_t first, std::size_t last) {
            for (std::size_t r = first; r < last; ++r) {
              lancer::accel::Hit hit;
              lancer_hits[r] =
                  accelerator.Intersect(rays[r], 0, lancer::kNoHit, &hit) ? hit.index : ~0u;
            }
          });
      const double embree_mrays =
          BestMrays(threads, rays.size(), passes, [&](std::size_t first, std::size_t last) {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            for (std::size_t r = first; r < last; ++r) {
              RTCRayHit rayhit;
              rayhit.ray.org_x = static_cast<float>(rays[r].origin.x);
              rayhit.ray.org_y = static_cast<float>(rays[r].origin.y);
              rayhit.ray.org_z = static_cast<float>(rays[r].origin.z);
              rayhit.ray.dir_x = static_cast<float>(rays[r].direction.x);
              rayhit.ray.dir_y = static_cast<float>(rays[r].direction.y);
              rayhit.ray.dir_z = static_cast<float>(rays[r].direction.z);
              rayhit.ray.tnear = 0;
              rayhit.ray.tfar = std::numeric_limits<float>::infinity();
              rayhit.ray.time = 0;
              rayhit.ray.mask = ~0u;
              rayhit.ray.id = 0;
              rayhit.ray.flags = 0;
              rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
              rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
              rtcIntersect1(scene, &context, &rayhit);
              embree_hits[r] =
                  rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID ? ~0u : rayhit.hit.primID;
            }
          });
      std::size_t mismatches = 0;
      for (std::size_t r = 0; r < rays.size(); ++r) mismatches += lancer_hits[r] != embree_hits[r];
      std::printf("%9d %7d %11.3fs %11.3fs %12.2f %12.2f %7.2f %9zu\n", count, threads,
                  lancer_build_seconds, embree_build_seconds, lancer_mrays, embree_mrays,
                  lancer_mrays / embree_mrays, mismatches);
      std::fflush(stdout);
      rtcReleaseScene(scene);
      rtcReleaseDevice(device);
    }
  }
  return 0;
}
