// The ray/primitive functions, written once and called by every backend (hand-written traversal
// and the Embree user-geometry callbacks), so a difference between backends is a traversal
// difference, never a formula difference.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "core/math.h"

namespace tt {

enum class SphereMethod { Robust, Naive };

// The ray-independent terms of a sphere for rays from one origin o (thesis §3.1: computed once
// per frame for primary rays). Both formulas below take them, so a per-frame precompute gives
// bit-identical results to the per-ray form.
struct SphereTerms {
  vec3 f;       // o - c
  float c;      // f.f - r^2
  float r2;     // r^2
};

inline SphereTerms sphereTerms(const vec3& o, const vec3& center, float r) {
  const vec3 f = o - center;
  const float r2 = r * r;
  return {f, glm::dot(f, f) - r2, r2};
}

// Closest root inside (tMin, tMax), or kInf; d must be unit length. Robust form (Ray Tracing
// Gems ch. 7): the discriminant from the distance of the centre to the ray line, and the stable
// q-based pair of roots. A ray starting inside hits the far side.
inline float intersectSphere(const SphereTerms& k, const vec3& d, float tMin, float tMax) {
  const float b = -glm::dot(k.f, d);  // projection of (c - o) on d
  const vec3 perp = k.f + b * d;      // f - (f.d) d
  const float disc = k.r2 - glm::dot(perp, perp);
  if (disc < 0.0f) return kInf;
  const float s = std::sqrt(disc);
  const float q = b + std::copysign(s, b);
  float t0 = k.c / q;
  float t1 = q;
  if (q == 0.0f) t0 = t1 = 0.0f;  // b == 0 and disc == 0: a tangent ray through its origin
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin && t0 < tMax) return t0;
  if (t1 > tMin && t1 < tMax) return t1;
  return kInf;
}

// The thesis's form (figure 2.4.4, corrected for inside starts): b^2 - c with no care for
// cancellation. Kept for the numerical stress study.
inline float intersectSphereNaive(const SphereTerms& k, const vec3& d, float tMin, float tMax) {
  const float a = -glm::dot(d, k.f);  // d.(c - o)
  const float disc = a * a - k.c;
  if (disc < 0.0f) return kInf;
  const float s = std::sqrt(disc);
  const float t0 = a - s;
  const float t1 = a + s;
  if (t0 > tMin && t0 < tMax) return t0;
  if (t1 > tMin && t1 < tMax) return t1;
  return kInf;
}

inline float intersectSphere(const vec3& o, const vec3& d, const vec3& c, float r, float tMin,
                             float tMax) {
  return intersectSphere(sphereTerms(o, c, r), d, tMin, tMax);
}

inline float intersectSphereNaive(const vec3& o, const vec3& d, const vec3& c, float r,
                                  float tMin, float tMax) {
  return intersectSphereNaive(sphereTerms(o, c, r), d, tMin, tMax);
}

inline float intersectSphere(SphereMethod m, const SphereTerms& k, const vec3& d, float tMin,
                             float tMax) {
  return m == SphereMethod::Robust ? intersectSphere(k, d, tMin, tMax)
                                   : intersectSphereNaive(k, d, tMin, tMax);
}

inline float intersectSphere(SphereMethod m, const vec3& o, const vec3& d, const vec3& c,
                             float r, float tMin, float tMax) {
  return m == SphereMethod::Robust ? intersectSphere(o, d, c, r, tMin, tMax)
                                   : intersectSphereNaive(o, d, c, r, tMin, tMax);
}

// Spheres whose float test is too coarse (issue 12): the stress_floor's sphere of radius 1e6
// under an eye 3 above it. The float test forms |o - c|^2 - r^2, so its hit points are only good
// to about gamma(7) (|c| + |o| + r) (the bound pbrt's offset lifts secondary origins by): 0.8 for
// that floor, where the eye is 3 away. A sphere is precise when that bound, seen from the eye
// (the frame's `eye`), subtends more than kPreciseSphereAngle, i.e. when the eye is nearer its
// surface than about 1/240 of its radius and distance. 1e-4 rad is 1/16 of a pixel at 640 wide
// and 60 degrees: below it the float test is kept (ordinary spheres never come near it: about
// 5e-6 at distance 10 from a unit sphere). Chosen once per sphere when the eye-centred scene is
// made (scene/relative.cpp).
inline constexpr double kPreciseSphereAngle = 1e-4;

inline bool sphereNeedsDouble(const dvec3& c, double r, const dvec3& eye) {
  constexpr double u = 0.5 * double(std::numeric_limits<float>::epsilon());
  const double bound = 7.0 * u / (1.0 - 7.0 * u) * (glm::length(c) + glm::length(eye) + r);
  const double gap = std::fabs(glm::length(c - eye) - r);  // the eye's distance to the surface
  return bound > kPreciseSphereAngle * gap;
}

// The ray/sphere test of a precise sphere: Ray Tracing Gems ch. 7's robust form (as
// intersectSphere) in double on the sphere's exact centre c, for any |d| (a float unit vector is
// not unit in double). The root is rounded to float once, then checked against (tMin, tMax) like
// the float forms. Its error is that rounding (the roots' own error is ~1e-10 for the floor), so
// the pbrt offset of its hits is the ray's rounding only (offsetPreciseSphereOrigin).
inline float intersectSphereDouble(const vec3& o, const vec3& d, const dvec3& c, double r,
                                   float tMin, float tMax) {
  const dvec3 f = dvec3(o) - c, dd(d);
  const double a = glm::dot(dd, dd);
  const double b = -glm::dot(f, dd);
  const dvec3 perp = f + (b / a) * dd;
  const double disc = a * (r * r - glm::dot(perp, perp));
  if (disc < 0.0) return kInf;
  const double q = b + std::copysign(std::sqrt(disc), b);
  double t0 = (glm::dot(f, f) - r * r) / q, t1 = q / a;
  if (q == 0.0) t0 = t1 = 0.0;
  if (t0 > t1) std::swap(t0, t1);
  const float f0 = float(t0), f1 = float(t1);
  if (f0 > tMin && f0 < tMax) return f0;
  if (f1 > tMin && f1 < tMax) return f1;
  return kInf;
}

// Two-sided infinite plane through p with unit normal n. kInf when parallel or outside (tMin,tMax).
inline float intersectPlane(const vec3& o, const vec3& d, const vec3& p, const vec3& n,
                            float tMin, float tMax) {
  const float denom = glm::dot(n, d);
  if (denom == 0.0f) return kInf;
  const float t = glm::dot(p - o, n) / denom;
  return (t > tMin && t < tMax) ? t : kInf;
}

}  // namespace tt
