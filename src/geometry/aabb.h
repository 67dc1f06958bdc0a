#pragma once

#include <limits>

namespace lancer {

// An axis-aligned box in float, as the BVH stores it. Built from double bounds rounded
// outward, so it always contains the shape it bounds.
struct Aabb {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
};

}  // namespace lancer
