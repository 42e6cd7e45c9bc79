// The ray/sphere test of core/intersect.h (intersectSphere robust, intersectSphereNaive) on 16
// rays in SIMD lanes, written once for every packet of the hand-written structures: the BVH's
// packets (thesis/lanes16.h: per-lane origins) and the binned primary tiles (primary_frame.cpp:
// the eye's per-frame §3.1 terms, splatted). Every lane does the scalar function's operations
// in its order (glm::dot is (x + y) + z; no FMA contraction), so its roots are the scalar ones
// bit for bit.
#pragma once

#include "backends/common/simd.h"
#include "core/intersect.h"

namespace tt::lanes {

using simd::f16;

// First stage, given f = origin - centre, cc = f·f - r² and the directions: robust, b = -(f·d)
// and disc = r² - |f + b d|²; naive, b = a = -(d·f) and disc = a² - cc. A lane with disc < 0
// misses (its roots below come out NaN and fail every range check, as the scalar early return).
struct SphereDisc {
  f16 b, disc;
};
inline SphereDisc sphereDisc(SphereMethod method, const f16& fx, const f16& fy, const f16& fz,
                             const f16& cc, float r2, const f16& dx, const f16& dy, const f16& dz) {
  using namespace simd;
  if (method == SphereMethod::Naive) {
    const f16 a = -((dx * fx + dy * fy) + dz * fz);
    return {a, a * a - cc};
  }
  const f16 b = -((fx * dx + fy * dy) + fz * dz);
  const f16 px = fx + b * dx, py = fy + b * dy, pz = fz + b * dz;
  return {b, splat16(r2) - ((px * px + py * py) + pz * pz)};
}

// The lanes whose discriminant is not negative (the scalar test goes on to the roots).
inline unsigned realRoots(const SphereDisc& s) {
  return ~simd::lessMask(s.disc, simd::splat16(0.0f));
}

// Second stage: the two roots, before their check against (tMin, tMax). Robust: ordered as the
// scalar swap leaves them (a tangent ray through its origin, q = 0, gives 0 and 0); naive:
// a - s, a + s.
struct Roots {
  f16 near, far;
};
inline Roots sphereRoots(SphereMethod method, const SphereDisc& s, const f16& cc) {
  using namespace simd;
  const f16 root = sqrt16(s.disc);
  if (method == SphereMethod::Naive) return {s.b - root, s.b + root};
  const f16 q = s.b + copySign(root, s.b);
  const unsigned zero = equalMask(q, splat16(0.0f));
  const f16 t0 = select(zero, splat16(0.0f), cc / q), t1 = select(zero, splat16(0.0f), q);
  const unsigned swap = greaterMask(t0, t1);
  return {select(swap, t1, t0), select(swap, t0, t1)};
}

inline unsigned inside(const f16& t, const f16& tmin, const f16& tmax) {
  return simd::greaterMask(t, tmin) & simd::lessMask(t, tmax);
}

// Per lane: the nearer root inside (tmin, tmax), else the farther one, else kInf.
inline f16 rootT(const Roots& k, const f16& tmin, const f16& tmax) {
  return simd::select(inside(k.near, tmin, tmax), k.near,
                      simd::select(inside(k.far, tmin, tmax), k.far, simd::splat16(kInf)));
}

}  // namespace tt::lanes
