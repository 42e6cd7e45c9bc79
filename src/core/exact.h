// The reference's ray/primitive functions: double inputs, long double arithmetic, no float on
// the path. Slow and obviously right; what "pixels wrong" is measured against (DESIGN.md).
#pragma once

#include <cmath>
#include <limits>

#include "core/math.h"

namespace tt::exact {

using real = long double;

inline constexpr double kNone = std::numeric_limits<double>::infinity();

inline real dot(const dvec3& a, const dvec3& b) {
  return real(a.x) * b.x + real(a.y) * b.y + real(a.z) * b.z;
}

// Both roots of |o + t d - c| = r for a unit d, t0 <= t1 (Ray Tracing Gems ch. 7's form in long
// double). False when the line misses the sphere.
inline bool sphereRoots(const dvec3& o, const dvec3& d, const dvec3& c, double r, real& t0, real& t1) {
  const real f[3] = {real(o.x) - c.x, real(o.y) - c.y, real(o.z) - c.z};
  const real b = -(f[0] * d.x + f[1] * d.y + f[2] * d.z);
  const real perp[3] = {f[0] + b * d.x, f[1] + b * d.y, f[2] + b * d.z};
  const real r2 = real(r) * r;
  const real disc = r2 - (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]);
  if (disc < 0) return false;
  const real q = b + std::copysign(std::sqrt(disc), b);
  const real cc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - r2;
  t0 = q == 0 ? 0 : cc / q;
  t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

// Closest root in (tMin, tMax), kNone if none.
inline double intersectSphere(const dvec3& o, const dvec3& d, const dvec3& c, double r, double tMin,
                              double tMax) {
  real t0 = 0, t1 = 0;
  if (!sphereRoots(o, d, c, r, t0, t1)) return kNone;
  if (t0 > tMin && t0 < tMax) return double(t0);
  if (t1 > tMin && t1 < tMax) return double(t1);
  return kNone;
}

// A ray leaving a point o on the sphere itself: the other end of its chord, t = -2 (o - c).d,
// or kNone when the ray leaves towards the outside (a sphere is convex). No offset needed.
inline double leaveSphere(const dvec3& o, const dvec3& d, const dvec3& c, double tMax) {
  const real t = -2 * dot(o - c, d);
  return t > 0 && t < tMax ? double(t) : kNone;
}

// Two-sided plane through p with unit normal n.
inline double intersectPlane(const dvec3& o, const dvec3& d, const dvec3& p, const dvec3& n, double tMin,
                             double tMax) {
  const real denom = dot(n, d);
  if (denom == 0) return kNone;
  const real num = (real(p.x) - o.x) * n.x + (real(p.y) - o.y) * n.y + (real(p.z) - o.z) * n.z;
  const real t = num / denom;
  return t > tMin && t < tMax ? double(t) : kNone;
}

}  // namespace tt::exact
