// The surface data of closest hits, shared by every backend: the hit point, the normal facing the
// ray, and the origin its shadow and reflection rays leave from. One at a time, or a tile's hits
// at once in SoA lanes (the same operations in the same order per lane, so the same floats).
#pragma once

#include <bit>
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
// Sixteen hits in SoA lanes: per lane its ray, t and shape (a sphere's centre c and radius r, or
// with `plane` a plane's point c and normal q); surfaceLanes fills p, normal and the offset
// origin l, with the pbrt error-bound offset (ex, ey, ez: its error bound).
constexpr int kSurfaceLanes = 16;
struct HitLanes {
  alignas(64) float ox[kSurfaceLanes], oy[kSurfaceLanes], oz[kSurfaceLanes];
  alignas(64) float dx[kSurfaceLanes], dy[kSurfaceLanes], dz[kSurfaceLanes], t[kSurfaceLanes];
  alignas(64) float cx[kSurfaceLanes], cy[kSurfaceLanes], cz[kSurfaceLanes], r[kSurfaceLanes];
  alignas(64) float qx[kSurfaceLanes], qy[kSurfaceLanes], qz[kSurfaceLanes];
  alignas(64) int32_t plane[kSurfaceLanes];
  alignas(64) float px[kSurfaceLanes], py[kSurfaceLanes], pz[kSurfaceLanes];
  alignas(64) float nx[kSurfaceLanes], ny[kSurfaceLanes], nz[kSurfaceLanes];
  alignas(64) float lx[kSurfaceLanes], ly[kSurfaceLanes], lz[kSurfaceLanes];
  alignas(64) float ex[kSurfaceLanes], ey[kSurfaceLanes], ez[kSurfaceLanes];
  int index[kSurfaceLanes];  // the caller's: which point each lane is
  int n = 0;                 // lanes filled
};
// A hit object's shape as the lanes take it: a sphere's centre c and radius r, or a plane's
// point c and normal q; `lanes` false for a sphere tested in double (surfacePointInto's precise
// offset, not the lanes').
struct HitShape {
  float cx, cy, cz, r, qx, qy, qz;
  int32_t plane;
  bool lanes;
};
inline HitShape hitShape(const Scene& scene, SphereMethod sm, uint32_t object) {
  if (scene.isPlane(object)) {
    const Plane& pl = scene.plane(object);
    return {pl.point.x,  pl.point.y,  pl.point.z, 0.0f, pl.normal.x,
            pl.normal.y, pl.normal.z, 1,          true};
  }
  const Sphere& s = scene.spheres[object];
  return {
      s.center.x, s.center.y, s.center.z, s.radius, 0.0f, 0.0f, 0.0f, 0, !testedInDouble(s, sm)};
}
// Appends lane n: the ray, t and the hit object's shape.
inline void addHitLane(HitLanes& L, const Ray& ray, const Hit& hit, const HitShape& s) {
  const int k = L.n++;
  L.ox[k] = ray.org.x, L.oy[k] = ray.org.y, L.oz[k] = ray.org.z;
  L.dx[k] = ray.dir.x, L.dy[k] = ray.dir.y, L.dz[k] = ray.dir.z;
  L.t[k] = hit.t;
  L.cx[k] = s.cx, L.cy[k] = s.cy, L.cz[k] = s.cz, L.r[k] = s.r;
  L.qx[k] = s.qx, L.qy[k] = s.qy, L.qz[k] = s.qz, L.plane[k] = s.plane;
}

// Lanes n.. as zeros (a unit sphere at the origin: finite results, dropped).
void padHitLanes(HitLanes& L);
// surfacePointInto's p, normal and leave (OffsetMethod::ErrorBound) in every lane, bit for bit.
void surfaceLanes(HitLanes& L);

// surfacePointInto for each i < n with found[i] (out[i] of the others is left alone): with the
// pbrt error-bound offset, sixteen points at a time in SoA lanes (precise spheres one at a
// time); bit for bit the same points.
void surfacePointsInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                       const Ray* rays, const Hit* hits, const bool* found, int n,
                       SurfacePoint* out);

}  // namespace tt
