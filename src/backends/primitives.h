// Flat arrays of the scene's primitives, shared by the backends' inner loops.
#pragma once

#include <vector>

#include "backends/backend.h"
#include "core/intersect.h"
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

  Primitives(const Scene& scene, const Config& config);
  // Closest plane hit below hit.t; updates hit. Returns true if one was found.
  bool intersectPlanes(const Ray& ray, Hit& hit, TraceCounters* counters) const;
  bool occludedByPlanes(const Ray& ray, TraceCounters* counters) const;
};

}  // namespace tt
