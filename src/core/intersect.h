// The ray/primitive functions, written once and called by every backend (hand-written traversal
// and the Embree user-geometry callbacks), so a difference between backends is a traversal
// difference, never a formula difference.
#pragma once

#include <cmath>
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

// Two-sided infinite plane through p with unit normal n. kInf when parallel or outside (tMin,tMax).
inline float intersectPlane(const vec3& o, const vec3& d, const vec3& p, const vec3& n,
                            float tMin, float tMax) {
  const float denom = glm::dot(n, d);
  if (denom == 0.0f) return kInf;
  const float t = glm::dot(p - o, n) / denom;
  return (t > tMin && t < tMax) ? t : kInf;
}

}  // namespace tt
