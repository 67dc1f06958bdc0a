#pragma once

namespace lancer::accel {

// A sphere rounded to float: what the accelerator stores and intersects.
struct PackedSphere {
  float x, y, z, radius;
};

// The spheres of one BVH leaf (up to 4) in SoA layout, one cache line, tested together with
// SSE. Unused lanes hold NaN, which no test accepts.
struct alignas(64) SphereBlock {
  float x[4], y[4], z[4], radius[4];
};

}  // namespace lancer::accel
