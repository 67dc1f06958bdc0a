#include "shapes/torus.h"

#include <algorithm>
#include <cmath>

namespace lancer::shapes {
namespace {

double Evaluate(const double* c, int degree, double x) {
  double value = c[degree];
  for (int i = degree - 1; i >= 0; --i) value = value * x + c[i];
  return value;
}

// The root of the polynomial in [lo, hi], where it is monotonic and changes sign: Newton steps
// kept inside a shrinking bracket, bisection when a step would leave it.
double RefineRoot(const double* c, int degree, double lo, double hi, double f_lo) {
  double derivative[4];
  for (int i = 1; i <= degree; ++i) derivative[i - 1] = c[i] * i;
  double x = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double f = Evaluate(c, degree, x);
    if (f == 0) return x;
    if ((f < 0) == (f_lo < 0)) {
      lo = x;
    } else {
      hi = x;
    }
    const double slope = Evaluate(derivative, degree - 1, x);
    double next = slope != 0 ? x - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x || hi - lo <= 4 * std::numeric_limits<double>::epsilon() * std::abs(x)) {
      return next;
    }
    x = next;
  }
  return x;
}

}  // namespace

int PolynomialRoots(const double* c, int degree, double lo, double hi, double* roots) {
  if (degree == 1) {
    const double x = -c[0] / c[1];
    if (x >= lo && x <= hi) {
      roots[0] = x;
      return 1;
    }
    return 0;
  }
  // The derivative's roots split [lo, hi] into pieces where the polynomial is monotonic.
  double derivative[4];
  for (int i = 1; i <= degree; ++i) derivative[i - 1] = c[i] * i;
  double breaks[6];
  int count = 0;
  breaks[count++] = lo;
  count += PolynomialRoots(derivative, degree - 1, lo, hi, breaks + count);
  breaks[count++] = hi;
  int found = 0;
  double f_left = Evaluate(c, degree, breaks[0]);
  for (int i = 0; i + 1 < count; ++i) {
    const double f_right = Evaluate(c, degree, breaks[i + 1]);
    if (f_left == 0) {
      if (found == 0 || roots[found - 1] != breaks[i]) roots[found++] = breaks[i];
    } else if ((f_left < 0) != (f_right < 0) && f_right != 0) {
      roots[found++] = RefineRoot(c, degree, breaks[i], breaks[i + 1], f_left);
    }
    f_left = f_right;
  }
  if (f_left == 0 && (found == 0 || roots[found - 1] != breaks[count - 1]))
    roots[found++] = breaks[count - 1];
  return found;
}

double Intersect(const Torus& torus, const Ray& ray, double t_min, double t_max) {
  const Mat3 to_local = torus.orientation.Transposed();
  const Vec3 origin = to_local * (ray.origin - torus.center);
  const Vec3 direction = to_local * ray.direction;
  const double length = Length(direction);
  const Vec3 d = direction / length;
  // Where the line meets a sphere a little wider than the bounding one (so that no root lies
  // at the ends of the search interval, where a sign could be lost); s is distance along the
  // unit direction.
  const double R = torus.major, r = torus.minor, bound = 1.01 * (R + r);
  const double b = Dot(origin, d);
  const double discriminant = b * b - (Dot(origin, origin) - bound * bound);
  if (discriminant < 0) return kNoHit;
  const double root = std::sqrt(discriminant);
  const double s_enter = -b - root, s_exit = -b + root;
  // The roots are sought over the whole chord, whatever (t_min, t_max): the same ray always
  // gives the same roots, so CSG can step from one to the next by raising t_min.
  if (!(s_exit > t_min * length && s_enter < t_max * length)) return kNoHit;
  // The quartic in x = s - s_enter, from a point on the bounding sphere: moderate coefficients.
  const Vec3 o = origin + d * s_enter;
  const double beta = Dot(o, d);
  const double gamma = Dot(o, o) + R * R - r * r;
  const double a_xz = d.x * d.x + d.z * d.z;
  const double b_xz = o.x * d.x + o.z * d.z;
  const double c_xz = o.x * o.x + o.z * o.z;
  const double coefficients[5] = {gamma * gamma - 4 * R * R * c_xz,
                                  4 * beta * gamma - 8 * R * R * b_xz,
                                  4 * beta * beta + 2 * gamma - 4 * R * R * a_xz, 4 * beta, 1};
  double roots[4];
  const int n = PolynomialRoots(coefficients, 4, 0, s_exit - s_enter, roots);
  for (int i = 0; i < n; ++i) {
    const double t = (roots[i] + s_enter) / length;
    if (t > t_min && t < t_max) return t;
  }
  return kNoHit;
}

Vec3 NormalAt(const Torus& torus, const Vec3& point) {
  const Vec3 p = torus.orientation.Transposed() * (point - torus.center);
  // From the nearest point of the core circle to the surface point.
  const double ring = std::sqrt(p.x * p.x + p.z * p.z);
  const Vec3 core = ring > 0 ? Vec3{p.x * torus.major / ring, 0, p.z * torus.major / ring}
                             : Vec3{torus.major, 0, 0};
  return torus.orientation * Normalize(p - core);
}

Bounds BoundsOf(const Torus& torus) {
  const double e = torus.major + torus.minor;
  const Bounds local{{-e, -torus.minor, -e}, {e, torus.minor, e}};
  Similarity place = Similarity::Rotation(torus.orientation);
  place.translates = true;
  place.translation = torus.center;
  return Transformed(local, place);
}

bool Inside(const Torus& torus, const Vec3& point) {
  const Vec3 p = torus.orientation.Transposed() * (point - torus.center);
  const double ring = std::sqrt(p.x * p.x + p.z * p.z) - torus.major;
  return ring * ring + p.y * p.y < torus.minor * torus.minor;
}

Torus Transformed(const Torus& t, const Similarity& by) {
  return {by.Point(t.center), by.rotates ? by.rotation * t.orientation : t.orientation,
          t.major * by.Magnitude(), t.minor * by.Magnitude(), t.material};
}

}  // namespace lancer::shapes
