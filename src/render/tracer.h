// Shared shading for every backend: the surface data of the closest hit is computed once here,
// from the plain Hit a backend returned.
#pragma once

#include "backends/backend.h"
#include "render/renderer.h"

namespace tt {

struct SurfacePoint {
  vec3 p;       // hit point
  vec3 normal;  // unit, facing the incoming ray (planes are two-sided; inside spheres flip)
  uint32_t object;
  const Material* material;
};

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit);

// One per render thread: traces rays and shades hits, counting into its own stats.
class Tracer {
 public:
  Tracer(const Scene& scene, const Backend& backend, const RenderSettings& settings)
      : scene_(scene), backend_(backend), settings_(settings) {}

  Color trace(const Ray& ray, int depth);
  // Primary rays of one tile through the backend's coherent path, then their shading.
  void tracePrimary(const Ray* rays, Hit* hits, bool* found, int n);
  Color shadePrimary(const Ray& ray, const Hit& hit, bool found);
  RenderStats& stats() { return stats_; }

 private:
  Color shade(const Ray& ray, const SurfacePoint& sp, int depth);
  Color lightContribution(const Light& light, const Ray& ray, const SurfacePoint& sp);
  bool inShadow(const SurfacePoint& sp, const vec3& toLight, float distance);
  void takeCounters();

  const Scene& scene_;
  const Backend& backend_;
  const RenderSettings& settings_;
  RenderStats stats_;
  TraceCounters counters_;
};

}  // namespace tt
