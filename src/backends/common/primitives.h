// Flat arrays of the scene's primitives, shared by the backends' inner loops.
#pragma once

#include <cmath>
#include <vector>

#include "backends/backend.h"
#include "core/intersect.h"
#include "scene/options.h"
#include "scene/scene.h"

namespace tt {


struct SphereData {
  vec3 center;
  float radius;
};

struct PlaneData {
  vec3 point;
  vec3 normal;
};

struct Primitives {
  std::vector<SphereData> spheres;
  std::vector<PlaneData> planes;
  std::vector<uint8_t> casts;  // per object id (spheres then planes): casts shadows
  SphereMethod method = SphereMethod::Robust;
  // Spheres tested in double (Scene::Sphere::precise, under the robust method only): per sphere
  // id a flag and the exact centre; both empty when there are none (anyPrecise false).
  bool anyPrecise = false;
  std::vector<uint8_t> precise;
  std::vector<dvec3> exactCenters;

  Primitives(const Scene& scene, const Options& options);

  bool isPrecise(uint32_t id) const { return anyPrecise && precise[id]; }
  // The sphere test every structure calls for sphere `id` (s = spheres[id], possibly a copy in
  // the structure's order): intersectSphere on the float data, or intersectSphereDouble for a
  // precise sphere. Ordinary spheres pay one predictable branch.
  float hitSphere(uint32_t id, const SphereData& s, const vec3& o, const vec3& d, float tMin,
                  float tMax) const {
    if (isPrecise(id)) [[unlikely]]
      return intersectSphereDouble(o, d, exactCenters[id], double(s.radius), tMin, tMax);
    return intersectSphere(method, o, d, s.center, s.radius, tMin, tMax);
  }
  float hitSphere(uint32_t id, const SphereData& s, const Ray& ray, float tMin, float tMax) const {
    return hitSphere(id, s, ray.org, ray.dir, tMin, tMax);
  }
  // For a loop that branches once per ray on anyPrecise: without precise spheres the float test
  // alone, exactly as before them.
  template <bool kAnyPrecise>
  float hitSphereIf(uint32_t id, const SphereData& s, const Ray& ray, float tMin, float tMax) const {
    if constexpr (kAnyPrecise) return hitSphere(id, s, ray, tMin, tMax);
    else return intersectSphere(method, ray.org, ray.dir, s.center, s.radius, tMin, tMax);
  }
  // Closest plane hit below hit.t; updates hit. Returns true if one was found.
  bool intersectPlanes(const Ray& ray, Hit& hit, TraceCounters* counters) const;
  bool occludedByPlanes(const Ray& ray, TraceCounters* counters) const;

  // Closest hit with the planes first: their nearest hit cuts the sphere search short. A sphere
  // at exactly the plane's t still wins, as in the flat loop (spheres first, planes strictly
  // nearer). `searchSpheres(cut, best, local)` searches the spheres below cut.tMax, updating best.
  template <class SphereSearch>
  bool closestPlanesFirst(const Ray& ray, Hit& hit, TraceCounters* counters, SphereSearch&& searchSpheres) const {
    Hit plane;
    plane.t = ray.tMax;
    const bool onPlane = intersectPlanes(ray, plane, counters);
    Ray cut = ray;
    if (onPlane) cut.tMax = std::nextafter(plane.t, kInf);
    Hit best;
    best.t = cut.tMax;
    TraceCounters local;
    const bool found = searchSpheres(cut, best, local);
    if (counters) counters->add(local);
    if (found) hit = best;
    else if (onPlane) hit = plane;
    return found || onPlane;
  }
};

}  // namespace tt
