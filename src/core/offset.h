// Origins of secondary rays: moved off the surface so they do not hit it again (shadow acne).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/math.h"

namespace tt {

enum class OffsetMethod { None, Epsilon, IntegerUlp, ErrorBound };

// Ray Tracing Gems ch. 6 (Wächter & Binder): move p along n by a number of ulps that scales
// with |p|, and by a fixed absolute amount close to the origin. n points to the side the new
// ray leaves towards.
inline vec3 offsetRayOrigin(const vec3& p, const vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f;
  constexpr float kFloatScale = 1.0f / 65536.0f;
  constexpr float kIntScale = 256.0f;
  vec3 out;
  for (int i = 0; i < 3; ++i) {
    const int32_t ofi = static_cast<int32_t>(kIntScale * n[i]);
    const int32_t bits = std::bit_cast<int32_t>(p[i]);
    const float pi = std::bit_cast<float>(bits + (p[i] < 0.0f ? -ofi : ofi));
    out[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
  }
  return out;
}

// std::nextafter(v, +inf) and std::nextafter(v, -inf), bit for bit (pbrt's NextFloatUp/Down),
// inline: libm's nextafterf is an out-of-line call per moved component of every secondary origin.
// On the bits alone, so that denormals-are-zero (the render threads' MXCSR) cannot change it.
inline float nextFloatUp(float v) {
  const uint32_t bits = std::bit_cast<uint32_t>(v);
  if ((bits & 0x7fffffffu) >= 0x7f800000u && bits != 0xff800000u) return v;  // NaN, +inf
  if (bits == 0x80000000u) return std::bit_cast<float>(1u);  // -0: smallest positive subnormal
  return std::bit_cast<float>((bits & 0x80000000u) ? bits - 1 : bits + 1);
}

inline float nextFloatDown(float v) {
  const uint32_t bits = std::bit_cast<uint32_t>(v);
  if ((bits & 0x7fffffffu) >= 0x7f800000u && bits != 0x7f800000u) return v;  // NaN, -inf
  if (bits == 0u) return std::bit_cast<float>(0x80000001u);  // +0: smallest negative subnormal
  return std::bit_cast<float>((bits & 0x80000000u) ? bits + 1 : bits - 1);
}

// offset > 0 ? nextFloatUp(v) : offset < 0 ? nextFloatDown(v) : v, bit for bit, in integer
// selects without branches (so that lane loops vectorize): a finite non-zero v steps one unit
// of its bits away from zero when it moves the way its sign points, else towards zero; a zero
// becomes the smallest subnormal of the offset's sign; an infinity moving back becomes the
// largest finite float; NaN and the other infinities stay.
inline float stepAway(float v, float offset) {
  const uint32_t b = std::bit_cast<uint32_t>(v);
  const bool up = offset > 0.0f, down = offset < 0.0f;  // both false for 0 and NaN
  const bool neg = (b >> 31) != 0, back = neg != down;  // back: towards zero (finite v)
  const uint32_t mag = b & 0x7fffffffu;
  uint32_t r = back ? b - 1 : b + 1;
  r = mag == 0u ? (down ? 0x80000001u : 1u) : r;
  r = mag >= 0x7f800000u ? ((mag == 0x7f800000u) & back ? b - 1 : b) : r;
  return std::bit_cast<float>(up | down ? r : b);
}

// pbrt-v4 (OffsetRayOrigin, §6.8.6): move p along n by the projection of its per-component
// absolute error bound pError onto n, then one float further from p in each moved component
// so the rounding of the sum cannot pull the origin back inside the error box.
inline vec3 offsetRayOriginErrorBound(const vec3& p, const vec3& pError, const vec3& n) {
  const float d = glm::dot(glm::abs(n), pError);
  const vec3 offset = d * n;
  vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.0f) po[i] = nextFloatUp(po[i]);
    else if (offset[i] < 0.0f) po[i] = nextFloatDown(po[i]);
  }
  return po;
}

// pbrt's gamma(n) = n u / (1 - n u), u = 2^-24: the bound on n chained float roundings.
constexpr float errorGamma(int n) {
  constexpr float u = 0.5f * std::numeric_limits<float>::epsilon();
  return float(n) * u / (1.0f - float(n) * u);
}

// pbrt's sphere refinement: p reprojected onto the sphere (c, r), with the absolute error
// bound of the result (gamma(5)|p - c| for the reprojection, plus the translation back by c).
inline vec3 refineSpherePoint(const vec3& p, const vec3& c, float r, vec3& pError) {
  vec3 q = p - c;
  const float len = glm::length(q);
  if (len > 0.0f) q *= r / len;
  const vec3 out = c + q;
  pError = errorGamma(5) * glm::abs(q) + errorGamma(2) * (glm::abs(c) + glm::abs(q));
  return out;
}

// Without the surface it came from, pbrt's bound for a reprojected point: gamma(5)|p|.
inline vec3 offsetRayOriginErrorBound(const vec3& p, const vec3& n) {
  const vec3 err = errorGamma(5) * glm::abs(p) + vec3(1e-9f);
  return offsetRayOriginErrorBound(p, err, n);
}

inline vec3 offsetRayOrigin(OffsetMethod m, const vec3& p, const vec3& n, float epsilon) {
  switch (m) {
    case OffsetMethod::None: return p;
    case OffsetMethod::Epsilon: return p + epsilon * n;
    case OffsetMethod::IntegerUlp: return offsetRayOrigin(p, n);
    case OffsetMethod::ErrorBound: return offsetRayOriginErrorBound(p, n);
  }
  return p;
}

// The origin of a secondary ray from a hit p on a sphere (c, r) or, with r == 0, on a plane
// through c; n faces the side the ray leaves to. For ErrorBound (pbrt) a sphere point is first
// reprojected onto the sphere and offset by that point's bound, which grows with |c| + r (a
// huge sphere's surface is only known to ulp(|c|)); a plane point's bound is gamma(7) of
// max|p| + max|c| on every axis.
// The other methods ignore the surface.
inline vec3 offsetHitOrigin(OffsetMethod m, const vec3& p, const vec3& n, float epsilon,
                            const vec3& c, float r) {
  if (m != OffsetMethod::ErrorBound) return offsetRayOrigin(m, p, n, epsilon);
  vec3 err;
  if (r > 0.0f) {
    const vec3 pr = refineSpherePoint(p, c, r, err);
    return offsetRayOriginErrorBound(pr, err, n);
  }
  // p = o + t d: every component carries rounding of the whole point's magnitude (a hit far
  // out on a floor has p.y ~ 0 but an error ~ ulp(t)), so the bound is the same on all axes.
  const float mag = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) +
                  std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
  err = vec3(errorGamma(7) * mag + 1e-9f);
  return offsetRayOriginErrorBound(p, err, n);
}

// pbrt's bound for a hit p = o + t d on the plane through c with unit normal n, derived per hit
// (issue 12): how far p may lie off the plane along n, from the rounding of t = (c - o).n / d.n
// (its numerator grows with |c| and |o|, its quotient with |t|) and of o + t d (with |o| and
// |t d|), plus the rounding of the next ray's own plane test from near p (|c| + |p|), which must
// not see the plane ahead either. gamma(7) of their sum along |n|.
inline float planeHitErrorBound(const vec3& p, const vec3& n, const vec3& c, const Ray& ray, float t) {
  const vec3 an = glm::abs(n);
  const float points = glm::dot(an, glm::abs(c) + 2.0f * glm::abs(ray.org) + glm::abs(p));
  const float along = 2.0f * std::fabs(t) * glm::dot(an, glm::abs(ray.dir));
  return errorGamma(7) * (points + along) + 1e-9f;
}

// The origin of a secondary ray from the hit p = ray.org + t ray.dir on the plane through c (n
// faces the side the ray leaves to). ErrorBound moves p by planeHitErrorBound along n, then one
// float further per moved component; the other methods as offsetRayOrigin.
inline vec3 offsetPlaneOrigin(OffsetMethod m, const vec3& p, const vec3& n, float epsilon, const vec3& c,
                              const Ray& ray, float t) {
  if (m != OffsetMethod::ErrorBound) return offsetRayOrigin(m, p, n, epsilon);
  const float sum = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
  const vec3 err(planeHitErrorBound(p, n, c, ray, t) / sum);  // dot(|n|, err) = the bound
  return offsetRayOriginErrorBound(p, err, n);
}

// The origin of a secondary ray from the hit p = ray.org + t ray.dir on a precise sphere (its test
// in double, intersectSphereDouble): the surface is known far better than float, so p's error is
// the float rounding of t and of o + t d alone. ErrorBound moves p by the plane bound without
// its plane-test term (c = 0: no float test of the surface): gamma(7) of 2|o| + |p| + 2|t d|
// along n; the other methods as offsetRayOrigin. Reprojecting onto the float sphere (pbrt's
// refinement) would bring back the float centre's rounding, ulp(|c|).
inline vec3 offsetPreciseSphereOrigin(OffsetMethod m, const vec3& p, const vec3& n, float epsilon,
                                      const Ray& ray, float t) {
  return offsetPlaneOrigin(m, p, n, epsilon, vec3(0.0f), ray, t);
}

}  // namespace tt
