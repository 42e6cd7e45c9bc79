// Bounding volumes and their conservative ray tests (thesis §5.1): axis-aligned boxes and
// bounding spheres. "Conservative" means a ray that hits anything inside the volume within
// (tMin, tMax) is never rejected, whatever the rounding; a false accept only costs time.
//
// Ray/box is the slab test with IEEE infinities for zero direction components and the far
// distance padded by 1 + 2*gamma(3) (Ize, "Robust BVH Ray Traversal", JCGT 2013). A NaN from
// 0 * inf (origin exactly on a slab plane of an axis the ray is parallel to) leaves that slab
// unconstrained, i.e. the ray in a face plane counts as inside: conservative.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/math.h"

namespace tt {

struct Aabb {
  vec3 lo{kInf};
  vec3 hi{-kInf};

  void extend(const vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  vec3 center() const { return 0.5f * (lo + hi); }
  vec3 extent() const { return hi - lo; }
  // Half the surface area (the SAH's measure); 0 for an empty box.
  float halfArea() const {
    const vec3 e = hi - lo;
    if (e.x < 0.0f || e.y < 0.0f || e.z < 0.0f) return 0.0f;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
  // Grown by `eps` on every side.
  Aabb padded(float eps) const { return Aabb{lo - vec3(eps), hi + vec3(eps)}; }
};

// The one padding rule for a sphere's box, used wherever one is made (the BVH build, the built
// AABB hierarchy, the octree's root, Embree's user-geometry bounds): c ± (r + pad) with
// pad = kSphereBoxPad * (max |c_i| + r). Rounding c ± r to float moves a face by at most half an
// ulp of max |c_i| + r (6e-8 of it), and a hit point the ray/sphere functions compute lies within
// a few ulps of the sphere; the pad is ~170 times the first, so neither ever puts a sphere hit
// outside the box. It costs nothing measurable (1e-5 of a radius for spheres near the origin).
constexpr float kSphereBoxPad = 1e-5f;

inline Aabb sphereBox(const vec3& c, float r) {
  const float pad = kSphereBoxPad * (std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}) + r);
  return Aabb{c - vec3(r + pad), c + vec3(r + pad)};
}

// gamma(n) = n*eps/(1 - n*eps) of pbrt / Ize, for float.
constexpr float gammaBound(int n) {
  constexpr float e = std::numeric_limits<float>::epsilon() * 0.5f;
  return (float(n) * e) / (1.0f - float(n) * e);
}

// A ray prepared for many box tests: 1/d per axis (±inf for zero components).
struct RayBoxQuery {
  vec3 org;
  vec3 invDir;
  explicit RayBoxQuery(const Ray& r) : org(r.org), invDir(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z) {}
};

// Slab test: true if the ray overlaps `b` inside [tMin, tMax]; tEnter/tExit are the overlap
// (tExit padded, so a hit at t inside the box always lies in [tEnter, tExit]).
inline bool intersectBox(const RayBoxQuery& q, const vec3& lo, const vec3& hi, float tMin,
                         float tMax, float& tEnter, float& tExit) {
  constexpr float pad = 1.0f + 2.0f * gammaBound(3);
  float t0 = tMin, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    float tn = (lo[a] - q.org[a]) * q.invDir[a];
    float tf = (hi[a] - q.org[a]) * q.invDir[a];
    if (tn > tf) std::swap(tn, tf);
    else if (!(tn <= tf)) continue;  // NaN: the origin lies in a face plane the ray is parallel to
    tf *= pad;
    t0 = tn > t0 ? tn : t0;  // NaN is never greater: ignored
    t1 = tf < t1 ? tf : t1;
    if (t0 > t1) return false;
  }
  if (t0 == kInf) return false;  // parallel outside a slab with tMax = inf: inf > inf is false
  tEnter = t0;
  tExit = t1;
  return true;
}

inline bool intersectBox(const RayBoxQuery& q, const Aabb& b, float tMin, float tMax, float& tEnter,
                         float& tExit) {
  return intersectBox(q, b.lo, b.hi, tMin, tMax, tEnter, tExit);
}

// A bounding sphere. The radius is stored already grown (see boundingSphereOf), so the plain
// test below is conservative.
struct BoundSphere {
  vec3 center{0.0f};
  float radius = 0.0f;
};

// Ray/bounding-sphere test: true if the ray's segment [tMin, tMax] comes within the radius of
// the centre; tEnter is where it enters (clamped to tMin). d must be unit length. Uses the same
// distance-to-line discriminant as the robust ray/sphere test; the slack below covers the
// rounding of b ± s (a few ulps of |f| + r).
inline bool intersectBoundSphere(const Ray& ray, const vec3& c, float r, float tMin, float tMax,
                                 float& tEnter) {
  const vec3 f = ray.org - c;
  const float b = -glm::dot(f, ray.dir);  // distance along the ray to the closest approach
  const vec3 perp = f + b * ray.dir;
  const float disc = r * r - glm::dot(perp, perp);
  if (disc < 0.0f) return false;
  const float s = std::sqrt(disc);
  const float slack = 8.0f * std::numeric_limits<float>::epsilon() * (std::fabs(b) + r);
  const float t0 = b - s - slack, t1 = b + s + slack;
  if (t1 < tMin || t0 > tMax) return false;
  tEnter = std::max(t0, tMin);
  return true;
}

inline bool intersectBoundSphere(const Ray& ray, const BoundSphere& s, float tMin, float tMax,
                                 float& tEnter) {
  return intersectBoundSphere(ray, s.center, s.radius, tMin, tMax, tEnter);
}

// Grows a bounding radius so that sphere-surface points computed by the ray/sphere function
// (accurate to a few ulps of the coordinates) are never outside it.
inline float padRadius(const vec3& c, float r) {
  return r * (1.0f + 1e-4f) + 1e-5f * std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
}

// Does the sphere (c, r) overlap the box? (Arvo's distance test.)
inline bool sphereOverlapsBox(const vec3& c, float r, const Aabb& b) {
  const vec3 q = glm::clamp(c, b.lo, b.hi);
  const vec3 d = c - q;
  return glm::dot(d, d) <= r * r;
}

}  // namespace tt
