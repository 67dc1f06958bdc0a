// Primary-ray throughput of Lancer's BVH against Embree 3 on the same spheres and rays, then
// on the same triangle mesh.
//
//   embree_compare [--quick] [--mesh-only] [--obj FILE]
//
// For N = 10^3, 10^5, 10^6 spheres on a regular grid filling the view, traces the 800x600
// pixel-centre primary rays (closest hit) through lancer::accel::Accelerator::Intersect and
// through rtcIntersect1 on an RTC_GEOMETRY_TYPE_SPHERE_POINT geometry, with 1 and 2 threads,
// and prints build times, Mrays/s and the ratio Lancer / Embree. Each figure is the best of
// several passes. Hits are cross-checked (same sphere for every ray).
//
// Embree's packets (e16_Mr/s, whole/e16): the same rays through rtcIntersect16, the 4x4 pixel
// blocks of the image each one packet (coherent context, every lane valid), the issue's
// moonshot; mismatch counts the rays where Lancer's hit differs from either of Embree's.
//
// The whole path (whole_Mr/s, whole/embree): the same spheres as a scene (one ambient-only
// material, no light, so every ray is a primary ray) rendered by lancer::render::Render, what
// `lancer render` runs: camera rays, traversal, shading, samples, film, tiles on the threads;
// 800x600 at --spp S samples per pixel (16; --quick: 4), rays / render seconds, best of the
// passes, against Embree's rtcIntersect1 on the pixel-centre rays above. With --spp 1 the whole
// path's camera rays are exactly those rays (one sample per pixel is at its centre); with more
// samples they are more coherent than Embree's, which the renderer's ray packets use.
//
// Then the mesh (CompareMesh): a geodesic sphere of 1,003,520 triangles is written as an OBJ
// file (FILE, default /tmp/lancer_icosphere_224.obj), read back by Lancer's OBJ reader
// (tinyobjloader; timed against reading the file's bytes), put once as a mesh instance filling
// the view, and traced with the same rays as an RTC_GEOMETRY_TYPE_TRIANGLE geometry of the same
// float corners, Lancer's passes alternated with Embree's (the best of each). Hits are
// cross-checked by distance. lancer_Mr/s there is Accelerator::Intersect ray by ray (the
// single-ray path, as rtcIntersect1); whole_Mr/s is the whole path as for the spheres: the
// instance in an ambient-only scene rendered by lancer::render::Render at --spp S (its primary
// rays traced as 8-ray packets, the mesh's tree walked once per packet), rays / render seconds,
// against the same Embree figure (rtcIntersect1 on the pixel-centre rays).
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "accel/accelerator.h"
#include "base/parallel.h"
#include "base/timer.h"
#include "lang/obj_file.h"
#include "mesh/icosphere.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/scene.h"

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

// Lane i of an N-wide Embree ray and hit (N = 1: an RTCRayHit, which has that layout): `ray`,
// moved by -offset (into an instance's frame), with an empty hit.
void SetEmbreeRay(const Ray& ray, const Vec3& offset, RTCRayHitN* rayhit, unsigned n, unsigned i) {
  RTCRayN* r = RTCRayHitN_RayN(rayhit, n);
  RTCRayN_org_x(r, n, i) = static_cast<float>(ray.origin.x - offset.x);
  RTCRayN_org_y(r, n, i) = static_cast<float>(ray.origin.y - offset.y);
  RTCRayN_org_z(r, n, i) = static_cast<float>(ray.origin.z - offset.z);
  RTCRayN_dir_x(r, n, i) = static_cast<float>(ray.direction.x);
  RTCRayN_dir_y(r, n, i) = static_cast<float>(ray.direction.y);
  RTCRayN_dir_z(r, n, i) = static_cast<float>(ray.direction.z);
  RTCRayN_tnear(r, n, i) = 0;
  RTCRayN_tfar(r, n, i) = std::numeric_limits<float>::infinity();
  RTCRayN_time(r, n, i) = 0;
  RTCRayN_mask(r, n, i) = ~0u;
  RTCRayN_id(r, n, i) = 0;
  RTCRayN_flags(r, n, i) = 0;
  RTCHitN* h = RTCRayHitN_HitN(rayhit, n);
  RTCHitN_geomID(h, n, i) = RTC_INVALID_GEOMETRY_ID;
  RTCHitN_instID(h, n, i, 0) = RTC_INVALID_GEOMETRY_ID;
}

static_assert(offsetof(RTCRayHit, hit) == 12 * sizeof(float) &&
                  sizeof(RTCRay) == 12 * sizeof(float),
              "an RTCRayHit is the N = 1 layout of RTCRayHitN");

// What one ray met: the primitive (~0u for nothing) and the distance (infinity for nothing).
struct EmbreeHit {
  std::uint32_t primitive = ~0u;
  float t = std::numeric_limits<float>::infinity();
};

EmbreeHit Intersect1(RTCScene scene, RTCIntersectContext* context, const Ray& ray,
                     const Vec3& offset) {
  RTCRayHit rayhit;
  SetEmbreeRay(ray, offset, reinterpret_cast<RTCRayHitN*>(&rayhit), 1, 0);
  rtcIntersect1(scene, context, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
  return {rayhit.hit.primID, rayhit.ray.tfar};
}

constexpr int kPacket = 16, kBlockSide = 4;
static_assert(kWidth % kBlockSide == 0 && kHeight % kBlockSide == 0);
constexpr std::size_t kPackets =
    static_cast<std::size_t>(kWidth / kBlockSide) * (kHeight / kBlockSide);

// Traces Embree packets [first, last) with rtcIntersect16: packet p holds the rays of the 4x4
// pixel block p (blocks row after row, the block's pixels row by row), so each packet's rays
// are as coherent as a renderer's; each ray's hit goes to hits[its pixel].
void Intersect16(RTCScene scene, const std::vector<Ray>& rays, const Vec3& offset,
                 std::size_t first, std::size_t last, EmbreeHit* hits) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) int valid[kPacket];
  std::fill(valid, valid + kPacket, -1);
  alignas(64) RTCRayHit16 packet;
  std::uint32_t pixel[kPacket];
  for (std::size_t p = first; p < last; ++p) {
    const int bx = static_cast<int>(p % (kWidth / kBlockSide)) * kBlockSide;
    const int by = static_cast<int>(p / (kWidth / kBlockSide)) * kBlockSide;
    for (int lane = 0; lane < kPacket; ++lane) {
      pixel[lane] = (by + lane / kBlockSide) * kWidth + bx + lane % kBlockSide;
      SetEmbreeRay(rays[pixel[lane]], offset, reinterpret_cast<RTCRayHitN*>(&packet), kPacket,
                   lane);
    }
    rtcIntersect16(valid, scene, &context, &packet);
    for (int lane = 0; lane < kPacket; ++lane)
      hits[pixel[lane]] = packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID
                              ? EmbreeHit{}
                              : EmbreeHit{packet.hit.primID[lane], packet.ray.tfar[lane]};
  }
}

// Whether the device traces 16-ray packets natively (else Embree splits them).
const char* NativeRay16(RTCDevice device) {
  return rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) ? "native"
                                                                                  : "emulated";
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

// BestMrays of two traces, their passes alternated (a, b, a, b, ...), so that both see the
// same share of a busy machine's load; the best of each, in *a_mrays and *b_mrays.
template <class TraceA, class TraceB>
void BestMraysAlternated(int threads, std::size_t ray_count, int passes, TraceA&& a, TraceB&& b,
                         double* a_mrays, double* b_mrays) {
  double best_a = 1e30, best_b = 1e30;
  for (int p = 0; p < passes; ++p) {
    best_a = std::min(best_a, TimePass(threads, ray_count, a));
    best_b = std::min(best_b, TimePass(threads, ray_count, b));
  }
  *a_mrays = ray_count / best_a / 1e6;
  *b_mrays = ray_count / best_b / 1e6;
}

// The comparison tables' columns: Lancer's tree alone, Embree's single rays, the whole path,
// then Embree's 16-ray packets.
void PrintHeader(const char* what) {
  std::printf("%9s %7s %12s %12s %12s %12s %7s %9s %12s %13s %10s %10s\n", what, "threads",
              "lancer_build", "embree_build", "lancer_Mr/s", "embree_Mr/s", "ratio", "mismatch",
              "whole_Mr/s", "whole/embree", "e16_Mr/s", "whole/e16");
}
constexpr const char* kRowFormat =
    "%9zu %7d %11.3fs %11.3fs %12.2f %12.2f %7.2f %9zu %12.2f %13.2f %10.2f %10.2f\n";

void CompareSpheres(const std::vector<Ray>& rays, int passes, int spp);
bool CompareMesh(const std::vector<Ray>& rays, int passes, int spp, const std::string& obj);

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, mesh_only = false, spheres_only = false;
  int spp = 0;
  std::string obj = "/tmp/lancer_icosphere_224.obj";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--mesh-only") == 0) mesh_only = true;
    if (std::strcmp(argv[i], "--spheres-only") == 0) spheres_only = true;
    if (std::strcmp(argv[i], "--obj") == 0 && i + 1 < argc) obj = argv[++i];
    if (std::strcmp(argv[i], "--spp") == 0 && i + 1 < argc) spp = std::atoi(argv[++i]);
  }
  const int passes = quick ? 2 : 7;
  if (spp <= 0) spp = quick ? 4 : 16;
  const std::vector<Ray> rays = PrimaryRays();
  RTCDevice device = rtcNewDevice(nullptr);
  std::printf("Embree %s: 16-ray packets %s on this processor\n", RTC_VERSION_STRING,
              NativeRay16(device));
  rtcReleaseDevice(device);
  if (!mesh_only) CompareSpheres(rays, passes, spp);
  if (spheres_only) return 0;
  return CompareMesh(rays, passes, spp, obj) ? 0 : 1;
}

namespace {

// Rays per second through the whole of lancer::render::Render (best of `passes` renders of
// 800x600 at spp samples per pixel) for the scene's shapes, ambient-only.
double WholePathMrays(lancer::scene::Scene scene, int threads, int passes, int spp) {
  lancer::scene::Material material;
  material.color = {0.9, 0.6, 0.3};
  scene.materials = {material};
  scene.ambient = {0.5, 0.5, 0.5};
  lancer::render::RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.samples_per_pixel = spp;
  options.threads = threads;
  double best = 0;
  for (int p = 0; p < std::max(1, passes / 2); ++p) {
    lancer::render::RenderStats stats;
    lancer::render::Render(scene, options, &stats, {}, nullptr);
    best = std::max(best, stats.rays / stats.render_seconds / 1e6);
  }
  return best;
}

void CompareSpheres(const std::vector<Ray>& rays, int passes, int spp) {
  std::printf(
      "%zu primary rays (%dx%d), best of %d passes; whole path: lancer::render::Render of the "
      "ambient-only spheres, %d samples per pixel, best of %d; e16: rtcIntersect16 on the "
      "same rays, a 4x4 pixel block a packet\n\n",
      rays.size(), kWidth, kHeight, passes, spp, std::max(1, passes / 2));
  PrintHeader("spheres");
  for (int count : {1000, 100000, 1000000}) {
    const std::vector<Sphere> spheres = SphereGrid(count);
    for (int threads : {1, 2}) {
      Stopwatch lancer_build;
      lancer::shapes::ShapeSet shape_set;
      shape_set.spheres.assign(spheres.begin(), spheres.end());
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

      std::vector<std::uint32_t> lancer_hits(rays.size());
      const double lancer_mrays =
          BestMrays(threads, rays.size(), passes, [&](std::size_t first, std::size_t last) {
            for (std::size_t r = first; r < last; ++r) {
              lancer::accel::Hit hit;
              lancer_hits[r] =
                  accelerator.Intersect(rays[r], 0, lancer::kNoHit, &hit) ? hit.index : ~0u;
            }
          });
      std::vector<EmbreeHit> embree_hits(rays.size()), packet_hits(rays.size());
      const double embree_mrays =
          BestMrays(threads, rays.size(), passes, [&](std::size_t first, std::size_t last) {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            for (std::size_t r = first; r < last; ++r)
              embree_hits[r] = Intersect1(scene, &context, rays[r], Vec3{});
          });
      const double packet_mrays =
          kPacket * BestMrays(threads, kPackets, passes, [&](std::size_t first, std::size_t last) {
            Intersect16(scene, rays, Vec3{}, first, last, packet_hits.data());
          });
      std::size_t mismatches = 0;
      for (std::size_t r = 0; r < rays.size(); ++r)
        mismatches += lancer_hits[r] != embree_hits[r].primitive ||
                      lancer_hits[r] != packet_hits[r].primitive;
      lancer::scene::Scene whole;
      whole.spheres.assign(spheres.begin(), spheres.end());
      const double whole_mrays = WholePathMrays(std::move(whole), threads, passes, spp);
      std::printf(kRowFormat, static_cast<std::size_t>(count), threads, lancer_build_seconds,
                  embree_build_seconds, lancer_mrays, embree_mrays, lancer_mrays / embree_mrays,
                  mismatches, whole_mrays, whole_mrays / embree_mrays, packet_mrays,
                  whole_mrays / packet_mrays);
      std::fflush(stdout);
      rtcReleaseScene(scene);
      rtcReleaseDevice(device);
    }
  }
}

}  // namespace

namespace {

// Seconds to read the file's bytes (the baseline of the OBJ load time).
double ReadBytesSeconds(const std::string& path) {
  Stopwatch watch;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return 0;
  std::vector<char> buffer(1 << 20);
  std::size_t total = 0;
  for (std::size_t got; (got = std::fread(buffer.data(), 1, buffer.size(), file)) > 0;)
    total += got;
  std::fclose(file);
  return total > 0 ? watch.Seconds() : 0;
}

// An Embree scene of the mesh's triangles (the same float corners), built on `threads`.
RTCScene EmbreeMesh(RTCDevice device, const lancer::shapes::Mesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const std::size_t vertex_count = mesh.positions.size() / 3;
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertex_count));
  std::copy(mesh.positions.begin(), mesh.positions.end(), vertices);
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.TriangleCount()));
  std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  return scene;
}

bool CompareMesh(const std::vector<Ray>& rays, int passes, int spp, const std::string& obj) {
  constexpr int kFrequency = 224;  // 20 * 224^2 = 1,003,520 triangles
  if (!lancer::bench::WriteObj(lancer::bench::MakeIcosphere(kFrequency), obj)) {
    std::fprintf(stderr, "cannot write %s\n", obj.c_str());
    return false;
  }
  double load_seconds = 1e30, bytes_seconds = 1e30;
  std::shared_ptr<const lancer::shapes::Mesh> mesh;
  for (int run = 0; run < std::max(1, passes / 2); ++run) {
    bytes_seconds = std::min(bytes_seconds, ReadBytesSeconds(obj));
    Stopwatch load;
    lancer::lang::ObjResult result = lancer::lang::ReadObjMesh(obj, false);
    load_seconds = std::min(load_seconds, load.Seconds());
    if (!result.mesh) {
      std::fprintf(stderr, "cannot read %s: %s\n", obj.c_str(), result.error.c_str());
      return false;
    }
    mesh = std::make_shared<const lancer::shapes::Mesh>(std::move(*result.mesh));
  }
  std::printf(
      "\nmesh: %zu triangles, %zu vertices, closed %s; OBJ %.1f MB read in %.3f s (its "
      "bytes alone: %.3f s, %.1fx)\n\n",
      mesh->TriangleCount(), mesh->positions.size() / 3, mesh->closed ? "yes" : "no",
      static_cast<double>(std::filesystem::file_size(obj)) / 1e6, load_seconds, bytes_seconds,
      load_seconds / bytes_seconds);
  std::printf(
      "lancer_Mr/s: Accelerator::Intersect ray by ray; whole_Mr/s: lancer::render::Render of "
      "the ambient-only instance, %d samples per pixel (primary rays in 8-ray packets); both "
      "against embree_Mr/s, rtcIntersect1 on the pixel-centre rays, and e16_Mr/s, "
      "rtcIntersect16 on the same rays in 4x4 pixel blocks\n\n",
      spp);
  PrintHeader("triangles");
  const Vec3 offset{0, 0, 2.2};  // the sphere fills the 0.8 rad view
  lancer::shapes::ShapeSet shape_set;
  shape_set.instances.push_back({0, lancer::Similarity::Translation(offset), false, 0});
  const std::vector<std::shared_ptr<const lancer::shapes::Mesh>> meshes = {mesh};
  for (int threads : {1, 2}) {
    double lancer_build_seconds = 1e30, embree_build_seconds = 1e30;
    std::optional<Accelerator> accelerator;
    for (int run = 0; run < std::max(1, passes / 2); ++run) {
      accelerator.reset();
      Stopwatch build;
      accelerator.emplace(shape_set, lancer::shapes::CsgParts{}, meshes,
                          lancer::accel::BuildOptions{.max_leaf_size = 4, .threads = threads});
      lancer_build_seconds = std::min(lancer_build_seconds, build.Seconds());
    }
    const std::string config = "threads=" + std::to_string(threads);
    RTCDevice device = rtcNewDevice(config.c_str());
    RTCScene scene = nullptr;
    for (int run = 0; run < std::max(1, passes / 2); ++run) {
      if (scene != nullptr) rtcReleaseScene(scene);
      scene = EmbreeMesh(device, *mesh);
      Stopwatch build;
      rtcCommitScene(scene);
      embree_build_seconds = std::min(embree_build_seconds, build.Seconds());
    }
    std::vector<float> lancer_t(rays.size());
    std::vector<EmbreeHit> embree_hits(rays.size()), packet_hits(rays.size());
    double lancer_mrays = 0, embree_mrays = 0;
    BestMraysAlternated(
        threads, rays.size(), passes,
        [&](std::size_t first, std::size_t last) {
          for (std::size_t r = first; r < last; ++r) {
            lancer::accel::Hit hit;
            lancer_t[r] = accelerator->Intersect(rays[r], 0, lancer::kNoHit, &hit)
                              ? static_cast<float>(hit.t)
                              : std::numeric_limits<float>::infinity();
          }
        },
        [&](std::size_t first, std::size_t last) {
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          for (std::size_t r = first; r < last; ++r)
            embree_hits[r] = Intersect1(scene, &context, rays[r], offset);
        },
        &lancer_mrays, &embree_mrays);
    const double packet_mrays =
        kPacket * BestMrays(threads, kPackets, passes, [&](std::size_t first, std::size_t last) {
          Intersect16(scene, rays, offset, first, last, packet_hits.data());
        });
    const auto same = [](float a, float b) { return a == b || std::abs(a - b) <= 1e-4f * b; };
    std::size_t mismatches = 0;
    for (std::size_t r = 0; r < rays.size(); ++r)
      mismatches += !same(lancer_t[r], embree_hits[r].t) || !same(lancer_t[r], packet_hits[r].t);
    lancer::scene::Scene whole;
    whole.instances = shape_set.instances;
    whole.meshes = meshes;
    const double whole_mrays = WholePathMrays(std::move(whole), threads, passes, spp);
    std::printf(kRowFormat, mesh->TriangleCount(), threads, lancer_build_seconds,
                embree_build_seconds, lancer_mrays, embree_mrays, lancer_mrays / embree_mrays,
                mismatches, whole_mrays, whole_mrays / embree_mrays, packet_mrays,
                whole_mrays / packet_mrays);
    std::fflush(stdout);
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  return true;
}

}  // namespace
