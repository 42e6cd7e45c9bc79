// The surface data of closest hits, shared by every backend: the hit point, the normal facing the
// ray, and the origin its shadow and reflection rays leave from. One at a time, or a tile's hits
// at once in SoA lanes (the same operations in the same order per lane, so the same floats).
#pragma once

#include <cstdint>

#include "core/intersect.h"
#include "core/math.h"
#include "core/offset.h"
#include "scene/scene.h"

namespace tt {

struct SurfacePoint {
  vec3 p;       // hit point
  vec3 normal;  // unit, facing the incoming ray (planes are two-sided; inside spheres flip)
  vec3 leave;   // where shadow and reflection rays start (the offset origin)
  uint32_t object;
  const Material* material;
};

// p, normal, object and material (not leave).
void surfaceAtInto(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp);
// Also `leave`: offset.h's offsetHitOrigin (spheres), offsetPlaneOrigin (planes) or, for a
// precise sphere hit by the double test (sm robust), offsetPreciseSphereOrigin.
void surfacePointInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                      const Ray& ray, const Hit& hit, SurfacePoint& sp);
// surfacePointInto for each i < n with found[i] (out[i] of the others is left alone): with the
// pbrt error-bound offset, sixteen points at a time in SoA lanes (precise spheres one at a
// time); bit for bit the same points.
void surfacePointsInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                       const Ray* rays, const Hit* hits, const bool* found, int n,
                       SurfacePoint* out);

}  // namespace tt
