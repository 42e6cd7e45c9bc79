// Random rays for the agreement tests (test_conformance, test_hierarchy).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "core/intersect.h"
#include "core/math.h"
#include "scene/scene.h"

namespace tt::testing {

struct Bounds {
  vec3 lo{kInf}, hi{-kInf};
};

Bounds sceneBounds(const Scene& s) {
  Bounds b;
  for (const Sphere& sp : s.spheres) {
    b.lo = glm::min(b.lo, sp.center - sp.radius);
    b.hi = glm::max(b.hi, sp.center + sp.radius);
  }
  b.lo = glm::min(b.lo, s.camera.eye);
  b.hi = glm::max(b.hi, s.camera.eye);
  return b;
}

// Random rays: origins in the scene's box, half aimed at a sphere, 20% with a finite tMax, and
// `axisFraction` of them parallel to an axis (two exact zero components, signed zeros mixed).
std::vector<Ray> randomRays(const Scene& s, int count, unsigned seed, float axisFraction = 0.1f) {
  std::mt19937 rng(seed);
  const Bounds b = sceneBounds(s);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<Ray> rays(count);
  for (Ray& r : rays) {
    const vec3 t(u01(rng), u01(rng), u01(rng));
    r.org = b.lo + t * (b.hi - b.lo);
    vec3 d(gauss(rng), gauss(rng), gauss(rng));
    if (u01(rng) < 0.5f && !s.spheres.empty())
      d = s.spheres[rng() % s.spheres.size()].center - r.org + 0.5f * d;
    if (u01(rng) < axisFraction) {
      const int axis = int(rng() % 3);
      const float sign = (rng() & 1) ? 1.0f : -1.0f;
      vec3 a((rng() & 1) ? 0.0f : -0.0f, (rng() & 1) ? 0.0f : -0.0f, (rng() & 1) ? 0.0f : -0.0f);
      a[axis] = sign;
      d = a;
      // Aim it through a sphere: copy the sphere centre's other two coordinates.
      if (!s.spheres.empty() && (rng() & 1)) {
        const vec3 c = s.spheres[rng() % s.spheres.size()].center;
        for (int k = 0; k < 3; ++k)
          if (k != axis) r.org[k] = c[k];
      }
    }
    r.dir = glm::normalize(d);
    r.tMin = 0.0f;
    r.tMax = u01(rng) < 0.2f ? 0.1f * glm::length(b.hi - b.lo) * (0.1f + u01(rng)) : kInf;
  }
  return rays;
}

// Rays at the float test's edges around random spheres of s: grazing (tangent to the sphere, the
// origin moved by a few ulps either side), origins on the surface (inside and outside as
// rounded, heading in and out), and rays whose tMax is exactly the scalar test's hit t (no hit:
// the interval is open) or the float after it (a hit), plus the same towards the planes.
inline std::vector<Ray> edgeRays(const Scene& s, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  auto unit = [&] { return glm::normalize(vec3(gauss(rng), gauss(rng), gauss(rng))); };
  std::vector<Ray> rays;
  while (int(rays.size()) < count && !s.spheres.empty()) {
    const Sphere& sp = s.spheres[rng() % s.spheres.size()];
    const vec3 u = unit();
    const vec3 onSurface = sp.center + sp.radius * u;
    Ray r;
    switch (rng() % 4) {
      case 0: {  // grazing: along a tangent, from a few radii back, nudged by ulps
        vec3 t = glm::normalize(glm::cross(u, unit()));
        r.org = onSurface - (2.0f + 5.0f * u01(rng)) * sp.radius * t;
        const int ulps = int(rng() % 9) - 4;
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < std::abs(ulps); ++j)
            r.org[k] = std::nextafter(r.org[k], ulps > 0 ? kInf : -kInf);
        r.dir = t;
        break;
      }
      case 1:  // origin on the surface, any direction
        r.org = onSurface;
        r.dir = unit();
        break;
      case 2:  // from outside at the sphere, tMax exactly its t or just after
      case 3: {
        r.org = sp.center + (1.5f + 4.0f * u01(rng)) * sp.radius * u;
        r.dir = glm::normalize(sp.center + 0.9f * sp.radius * unit() - r.org);
        float t = intersectSphere(r.org, r.dir, sp.center, sp.radius, 0.0f, kInf);
        if (!s.planes.empty() && (rng() & 1)) {
          const Plane& pl = s.planes[rng() % s.planes.size()];
          const float tp = intersectPlane(r.org, r.dir, pl.point, pl.normal, 0.0f, kInf);
          if (tp < kInf) t = tp;
        }
        if (t < kInf) r.tMax = (rng() & 1) ? t : std::nextafter(t, kInf);
        break;
      }
    }
    r.tMin = (rng() % 3 == 0) ? 1e-4f : 0.0f;
    rays.push_back(r);
  }
  return rays;
}

}  // namespace tt::testing
