#include "render/surfaces.h"

#include <bit>
#include <cmath>

namespace tt {

void surfaceAtInto(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  sp.p = ray.org + hit.t * ray.dir;
  sp.object = hit.object;
  if (scene.isPlane(hit.object)) {
    sp.normal = scene.plane(hit.object).normal;
  } else {
    const Sphere& s = scene.spheres[hit.object];
    sp.normal = (sp.p - s.center) / s.radius;
  }
  if (glm::dot(sp.normal, ray.dir) > 0.0f) sp.normal = -sp.normal;
  sp.material = &scene.materials[scene.materialOf(hit.object)];
}

// offsetHitOrigin, told the surface so pbrt's error bound can reproject sphere points (issue 5
// stress study), or offsetPlaneOrigin, told the ray so the bound carries its origin's and t's
// error (issue 12); a precise sphere's hit (tested in double) as a plane's without the plane test.
void surfacePointInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                      const Ray& ray, const Hit& hit, SurfacePoint& sp) {
  surfaceAtInto(scene, ray, hit, sp);
  if (scene.isPlane(sp.object)) {
    sp.leave =
        offsetPlaneOrigin(m, sp.p, sp.normal, epsilon, scene.plane(sp.object).point, ray, hit.t);
    return;
  }
  const Sphere& sphere = scene.spheres[sp.object];
  if (testedInDouble(sphere, sm)) [[unlikely]] {
    sp.leave = offsetPreciseSphereOrigin(m, sp.p, sp.normal, epsilon, ray, hit.t);
    return;
  }
  sp.leave = offsetHitOrigin(m, sp.p, sp.normal, epsilon, sphere.center, sphere.radius);
}

namespace {

constexpr int kLanes = kSurfaceLanes;

// pbrt's offsetRayOriginErrorBound(p, err, n) per lane: p = (bx, by, bz), the refined sphere
// point or the plane's hit point (restrict parameters, so the loop vectorizes without alias
// checks).
void offsetLanes(const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
                 const float* __restrict ex, const float* __restrict ey, const float* __restrict ez,
                 const float* __restrict bx, const float* __restrict by, const float* __restrict bz,
                 float* __restrict lx, float* __restrict ly, float* __restrict lz) {
  for (int k = 0; k < kLanes; ++k) {
    const float d = std::fabs(nx[k]) * ex[k] + std::fabs(ny[k]) * ey[k] + std::fabs(nz[k]) * ez[k];
    const float ofx = d * nx[k], ofy = d * ny[k], ofz = d * nz[k];
    const float x = bx[k] + ofx, y = by[k] + ofy, z = bz[k] + ofz;
    lx[k] = stepAway(x, ofx);
    ly[k] = stepAway(y, ofy);
    lz[k] = stepAway(z, ofz);
  }
}

void scatterLanes(const Scene& scene, const HitLanes& L, const Hit* hits, SurfacePoint* out) {
  for (int k = 0; k < L.n; ++k) {
    SurfacePoint& sp = out[L.index[k]];
    const uint32_t object = hits[L.index[k]].object;
    sp.p = vec3(L.px[k], L.py[k], L.pz[k]);
    sp.normal = vec3(L.nx[k], L.ny[k], L.nz[k]);
    sp.leave = vec3(L.lx[k], L.ly[k], L.lz[k]);
    sp.object = object;
    sp.material = &scene.materials[scene.materialOf(object)];
  }
}

}  // namespace

// Every line below is the scalar path's expression (surfaceAtInto, refineSpherePoint,
// planeHitErrorBound, offsetRayOriginErrorBound) per lane, in its order of operations. Both
// shapes' formulas run where the lanes mix shapes and the lane's shape selects (the other's
// values, even NaN, are dropped); lanes of one shape (the common case: neighbouring hits are
// mostly one object) run only that shape's formulas, which are the same selected values. Each
// formula stores its results before a select reads them, so that no division is sunk into a
// branch (which would keep the loops from vectorizing).
void surfaceLanes(HitLanes& L) {
  constexpr float g5 = errorGamma(5), g2 = errorGamma(2), g7 = errorGamma(7);
  alignas(64) float bx[kLanes], by[kLanes], bz[kLanes], snx[kLanes], sny[kLanes], snz[kLanes];
  alignas(64) float e[kLanes], len[kLanes], den[kLanes];
  int32_t anyPlane = 0, allPlane = 1;  // plane is 0 or 1 (the padding lanes are spheres)
  for (int k = 0; k < kLanes; ++k) anyPlane |= L.plane[k], allPlane &= L.plane[k];
  for (int k = 0; k < kLanes; ++k) {  // surfaceAtInto's point
    L.px[k] = L.ox[k] + L.t[k] * L.dx[k], L.py[k] = L.oy[k] + L.t[k] * L.dy[k];
    L.pz[k] = L.oz[k] + L.t[k] * L.dz[k];
  }
  if (allPlane) {  // a plane's normal
    for (int k = 0; k < kLanes; ++k) snx[k] = L.qx[k], sny[k] = L.qy[k], snz[k] = L.qz[k];
  } else {
    for (int k = 0; k < kLanes; ++k) {  // a sphere's normal
      const float px = L.px[k], py = L.py[k], pz = L.pz[k];
      snx[k] = (px - L.cx[k]) / L.r[k], sny[k] = (py - L.cy[k]) / L.r[k];
      snz[k] = (pz - L.cz[k]) / L.r[k];
      const float qx = px - L.cx[k], qy = py - L.cy[k], qz = pz - L.cz[k];
      len[k] = qx * qx + qy * qy + qz * qz;
    }
    // refineSpherePoint's length (its own loops, so that neither sqrt's errno path nor the
    // division by it becomes a branch of the loops around: they stay vectorized).
    for (int k = 0; k < kLanes; ++k) len[k] = std::sqrt(len[k]);  // (scalar: errno's branch)
    for (int k = 0; k < kLanes; ++k) den[k] = L.r[k] / blend(len[k] > 0.0f, len[k], 1.0f);
    for (int k = 0; k < kLanes; ++k) {  // refineSpherePoint: q scaled to the radius
      float qx = L.px[k] - L.cx[k], qy = L.py[k] - L.cy[k], qz = L.pz[k] - L.cz[k];
      const float s = blend(len[k] > 0.0f, den[k], 1.0f);
      qx *= s, qy *= s, qz *= s;  // times 1 where len is not > 0: the same bits as not scaling
      bx[k] = L.cx[k] + qx, by[k] = L.cy[k] + qy, bz[k] = L.cz[k] + qz;
      L.ex[k] = g5 * std::fabs(qx) + g2 * (std::fabs(L.cx[k]) + std::fabs(qx));
      L.ey[k] = g5 * std::fabs(qy) + g2 * (std::fabs(L.cy[k]) + std::fabs(qy));
      L.ez[k] = g5 * std::fabs(qz) + g2 * (std::fabs(L.cz[k]) + std::fabs(qz));
    }
    if (anyPlane)
      for (int k = 0; k < kLanes; ++k) {     // the lane's shape selects its normal (blend: at
        const bool plane = L.plane[k] != 0;  // -march=x86-64-v2 GCC branched on a ?:)
        snx[k] = blend(plane, L.qx[k], snx[k]), sny[k] = blend(plane, L.qy[k], sny[k]);
        snz[k] = blend(plane, L.qz[k], snz[k]);
      }
  }
  for (int k = 0; k < kLanes; ++k) {  // the normal facing the ray
    float nx = snx[k], ny = sny[k], nz = snz[k];
    const bool flip = nx * L.dx[k] + ny * L.dy[k] + nz * L.dz[k] > 0.0f;
    nx = flip ? -nx : nx, ny = flip ? -ny : ny, nz = flip ? -nz : nz;
    L.nx[k] = nx, L.ny[k] = ny, L.nz[k] = nz;
  }
  if (anyPlane) {
    for (int k = 0; k < kLanes; ++k) {  // offsetPlaneOrigin + planeHitErrorBound
      // ((cx, cy, cz) is the plane's point)
      const float nx = L.nx[k], ny = L.ny[k], nz = L.nz[k];
      const float px = L.px[k], py = L.py[k], pz = L.pz[k];
      const float ax = std::fabs(nx), ay = std::fabs(ny), az = std::fabs(nz);
      const float sum = ax + ay + az;
      const float points = ax * ((std::fabs(L.cx[k]) + 2.0f * std::fabs(L.ox[k])) + std::fabs(px)) +
                           ay * ((std::fabs(L.cy[k]) + 2.0f * std::fabs(L.oy[k])) + std::fabs(py)) +
                           az * ((std::fabs(L.cz[k]) + 2.0f * std::fabs(L.oz[k])) + std::fabs(pz));
      const float along =
          2.0f * std::fabs(L.t[k]) *
          (ax * std::fabs(L.dx[k]) + ay * std::fabs(L.dy[k]) + az * std::fabs(L.dz[k]));
      e[k] = (g7 * (points + along) + 1e-9f) / sum;
    }
    if (allPlane) {
      for (int k = 0; k < kLanes; ++k) {  // a plane's offset starts at its hit point
        L.ex[k] = L.ey[k] = L.ez[k] = e[k];
        bx[k] = L.px[k], by[k] = L.py[k], bz[k] = L.pz[k];
      }
    } else {
      for (int k = 0; k < kLanes; ++k) {  // a plane's offset starts at its hit point
        const bool plane = L.plane[k] != 0;
        L.ex[k] = blend(plane, e[k], L.ex[k]), L.ey[k] = blend(plane, e[k], L.ey[k]);
        L.ez[k] = blend(plane, e[k], L.ez[k]);
        bx[k] = blend(plane, L.px[k], bx[k]), by[k] = blend(plane, L.py[k], by[k]);
        bz[k] = blend(plane, L.pz[k], bz[k]);
      }
    }
  }
  offsetLanes(L.nx, L.ny, L.nz, L.ex, L.ey, L.ez, bx, by, bz, L.lx, L.ly, L.lz);
}

void padHitLanes(HitLanes& L) {
  for (int k = L.n; k < kLanes; ++k) {
    L.ox[k] = L.oy[k] = L.oz[k] = L.dx[k] = L.dy[k] = L.dz[k] = L.t[k] = 0.0f;
    L.cx[k] = L.cy[k] = L.cz[k] = L.qx[k] = L.qy[k] = L.qz[k] = 0.0f;
    L.r[k] = 1.0f, L.plane[k] = 0;
  }
}

void surfacePointsInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                       const Ray* rays, const Hit* hits, const bool* found, int n,
                       SurfacePoint* out) {
  if (m != OffsetMethod::ErrorBound) {
    for (int i = 0; i < n; ++i)
      if (found[i]) surfacePointInto(scene, sm, m, epsilon, rays[i], hits[i], out[i]);
    return;
  }
  HitLanes lanes;
  const auto flush = [&] {
    padHitLanes(lanes);
    surfaceLanes(lanes);
    scatterLanes(scene, lanes, hits, out);
    lanes.n = 0;
  };
  for (int i = 0; i < n; ++i) {
    if (!found[i]) continue;
    const HitShape shape = hitShape(scene, sm, hits[i].object);
    if (!shape.lanes) [[unlikely]] {  // a precise sphere: one at a time
      surfacePointInto(scene, sm, m, epsilon, rays[i], hits[i], out[i]);
      continue;
    }
    lanes.index[lanes.n] = i;
    addHitLane(lanes, rays[i], hits[i], shape);
    if (lanes.n == kLanes) flush();
  }
  if (lanes.n) flush();
}

}  // namespace tt
