#include "shapes/triangle.h"

namespace lancer::shapes {

Bounds BoundsOf(const Triangle& triangle) {
  Bounds b;
  b.Grow(triangle.a);
  b.Grow(triangle.b);
  b.Grow(triangle.c);
  return b;
}

}  // namespace lancer::shapes
