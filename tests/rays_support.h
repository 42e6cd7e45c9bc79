// Random rays for the agreement tests (test_conformance, test_hierarchy).
#pragma once

#include <random>
#include <vector>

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

}  // namespace tt::testing
