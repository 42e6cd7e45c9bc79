#include "check/cases.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/intersect.h"

namespace tt::check {

Scene randomScene(int n, unsigned seed, bool plane) {
  Scene s;
  s.materials.push_back(Material{});
  std::mt19937 rng(seed);
  const float side = 100.0f * std::cbrt(float(std::max(n, 1)) / 1000.0f);
  std::uniform_real_distribution<float> pos(-side, side), rad(0.5f, 3.0f);
  for (int i = 0; i < n; ++i) {
    Sphere sp;
    sp.center = vec3(pos(rng), pos(rng), pos(rng));
    sp.radius = rad(rng);
    sp.castShadow = i % 7 != 3;
    s.spheres.push_back(sp);
  }
  if (plane) {
    Plane p;
    p.point = vec3(0.0f, -side - 5.0f, 0.0f);
    p.normal = vec3(0.0f, 1.0f, 0.0f);
    s.planes.push_back(p);
  }
  s.camera.eye = vec3(0.0f, 0.3f * side, -2.5f * side);
  return s;
}

Scene clusteredScene(int n, unsigned seed) {
  Scene s = randomScene(0, seed, true);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-200.0f, 200.0f), rad(0.2f, 2.0f);
  std::normal_distribution<float> gauss(0.0f, 4.0f);
  vec3 centres[5];
  for (vec3& c : centres) c = vec3(pos(rng), pos(rng), pos(rng));
  for (int i = 0; i < n; ++i) {
    Sphere sp;
    sp.center = centres[i % 5] + vec3(gauss(rng), gauss(rng), gauss(rng));
    sp.radius = rad(rng);
    sp.castShadow = i % 7 != 3;
    s.spheres.push_back(sp);
  }
  s.planes[0].point = vec3(0.0f, -230.0f, 0.0f);
  s.camera.eye = vec3(0.0f, 60.0f, -500.0f);
  return s;
}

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

std::vector<Ray> randomRays(const Scene& s, int count, unsigned seed, float axisFraction) {
  std::mt19937 rng(seed);
  const Bounds b = sceneBounds(s);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<Ray> rays(size_t(std::max(count, 0)));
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

namespace {

struct Rng {
  std::mt19937 rng;
  std::uniform_real_distribution<float> u01{0.0f, 1.0f};
  std::normal_distribution<float> gauss{0.0f, 1.0f};
  explicit Rng(unsigned seed) : rng(seed) {}
  vec3 unit() { return glm::normalize(vec3(gauss(rng), gauss(rng), gauss(rng))); }
  float u() { return u01(rng); }
  const Sphere& sphere(const Scene& s) { return s.spheres[rng() % s.spheres.size()]; }
};

// Case 0 of edgeRays: along a tangent, from a few radii back, nudged by ulps.
Ray grazingRay(Rng& g, const Sphere& sp, const vec3& u) {
  Ray r;
  const vec3 t = glm::normalize(glm::cross(u, g.unit()));
  r.org = sp.center + sp.radius * u - (2.0f + 5.0f * g.u()) * sp.radius * t;
  const int ulps = int(g.rng() % 9) - 4;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < std::abs(ulps); ++j)
      r.org[k] = std::nextafter(r.org[k], ulps > 0 ? kInf : -kInf);
  r.dir = t;
  return r;
}

// Cases 2 and 3 of edgeRays: from outside at the sphere, tMax exactly its t or just after.
Ray tMaxEdgeRay(Rng& g, const Scene& s, const Sphere& sp, const vec3& u) {
  Ray r;
  r.org = sp.center + (1.5f + 4.0f * g.u()) * sp.radius * u;
  r.dir = glm::normalize(sp.center + 0.9f * sp.radius * g.unit() - r.org);
  float t = intersectSphere(r.org, r.dir, sp.center, sp.radius, 0.0f, kInf);
  if (!s.planes.empty() && (g.rng() & 1)) {
    const Plane& pl = s.planes[g.rng() % s.planes.size()];
    const float tp = intersectPlane(r.org, r.dir, pl.point, pl.normal, 0.0f, kInf);
    if (tp < kInf) t = tp;
  }
  if (t < kInf) r.tMax = (g.rng() & 1) ? t : std::nextafter(t, kInf);
  return r;
}

}  // namespace

std::vector<Ray> edgeRays(const Scene& s, int count, unsigned seed) {
  Rng g(seed);
  std::vector<Ray> rays;
  while (int(rays.size()) < count && !s.spheres.empty()) {
    const Sphere& sp = g.sphere(s);
    const vec3 u = g.unit();
    Ray r;
    switch (g.rng() % 4) {
      case 0:
        r = grazingRay(g, sp, u);
        break;
      case 1:  // origin on the surface, any direction
        r.org = sp.center + sp.radius * u;
        r.dir = g.unit();
        break;
      default:
        r = tMaxEdgeRay(g, s, sp, u);
        break;
    }
    r.tMin = (g.rng() % 3 == 0) ? 1e-4f : 0.0f;
    rays.push_back(r);
  }
  return rays;
}

std::vector<Ray> clusteredRays(const Scene& s, int count, unsigned seed) {
  Rng g(seed);
  const Bounds b = sceneBounds(s);
  std::vector<Ray> rays;
  while (int(rays.size()) < count) {
    const vec3 org = b.lo + vec3(g.u(), g.u(), g.u()) * (b.hi - b.lo);
    const vec3 aim = s.spheres.empty() ? g.unit() : glm::normalize(g.sphere(s).center - org);
    for (int i = 0; i < 64 && int(rays.size()) < count; ++i) {
      Ray r;
      r.org = org;
      r.dir = glm::normalize(aim + 0.02f * g.unit());
      rays.push_back(r);
    }
  }
  return rays;
}

std::vector<Ray> insideRays(const Scene& s, int count, unsigned seed) {
  Rng g(seed);
  std::vector<Ray> rays;
  while (int(rays.size()) < count && !s.spheres.empty()) {
    const Sphere& sp = g.sphere(s);
    Ray r;
    r.org = sp.center + 0.9f * g.u() * sp.radius * g.unit();
    r.dir = g.unit();
    r.tMin = 1e-4f;
    rays.push_back(r);
  }
  return rays;
}

std::vector<Ray> farRays(const Scene& s, int count, unsigned seed) {
  Rng g(seed);
  const Bounds b = sceneBounds(s);
  const vec3 mid = 0.5f * (b.lo + b.hi);
  const float size = std::max(glm::length(b.hi - b.lo), 1.0f);
  std::vector<Ray> rays;
  while (int(rays.size()) < count) {
    Ray r;
    r.org = mid + size * std::pow(10.0f, 2.0f + 2.0f * g.u()) * g.unit();
    const vec3 target = b.lo + vec3(g.u(), g.u(), g.u()) * (b.hi - b.lo);
    r.dir = glm::normalize(target - r.org);
    rays.push_back(r);
  }
  return rays;
}

bool bruteIntersect(const Scene& s, const Ray& r, Hit& hit) {
  Hit best;
  best.t = r.tMax;
  bool found = false;
  for (uint32_t i = 0; i < s.spheres.size(); ++i) {
    const float t =
        intersectSphere(r.org, r.dir, s.spheres[i].center, s.spheres[i].radius, r.tMin, best.t);
    if (t < best.t) best = Hit{t, i}, found = true;
  }
  const uint32_t base = uint32_t(s.spheres.size());
  for (uint32_t i = 0; i < s.planes.size(); ++i) {
    const float t =
        intersectPlane(r.org, r.dir, s.planes[i].point, s.planes[i].normal, r.tMin, best.t);
    if (t < best.t) best = Hit{t, base + i}, found = true;
  }
  if (found) hit = best;
  return found;
}

float bruteHitOf(const Scene& s, const Ray& r, uint32_t id) {
  if (id < s.spheres.size())
    return intersectSphere(r.org, r.dir, s.spheres[id].center, s.spheres[id].radius, r.tMin,
                           r.tMax);
  const size_t p = id - s.spheres.size();
  if (p >= s.planes.size()) return kInf;
  return intersectPlane(r.org, r.dir, s.planes[p].point, s.planes[p].normal, r.tMin, r.tMax);
}

bool castsShadow(const Scene& s, uint32_t id) {
  if (id < s.spheres.size()) return s.spheres[id].castShadow;
  return id - s.spheres.size() < s.planes.size() && s.planes[id - s.spheres.size()].castShadow;
}

bool bruteOccluded(const Scene& s, const Ray& r) {
  const uint32_t n = uint32_t(s.spheres.size() + s.planes.size());
  for (uint32_t id = 0; id < n; ++id)
    if (castsShadow(s, id) && bruteHitOf(s, r, id) < kInf) return true;
  return false;
}

}  // namespace tt::check
