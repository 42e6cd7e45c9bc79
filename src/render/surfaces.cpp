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

constexpr int kLanes = 16;

// One chunk of up to kLanes hits in SoA: the inputs gathered, the outputs scattered back.
// Every line below is the scalar path's expression (surfaceAtInto, refineSpherePoint,
// planeHitErrorBound, offsetRayOriginErrorBound) per lane, in its order of operations.
struct Lanes {
  alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes],
      t[kLanes];
  alignas(64) float cx[kLanes], cy[kLanes], cz[kLanes], r[kLanes];  // sphere centre, radius
  alignas(64) float qx[kLanes], qy[kLanes], qz[kLanes];             // plane normal (planes)
  alignas(64) float px[kLanes], py[kLanes], pz[kLanes], nx[kLanes], ny[kLanes], nz[kLanes];
  alignas(64) float lx[kLanes], ly[kLanes], lz[kLanes];  // the offset origin
  alignas(64) float ex[kLanes], ey[kLanes], ez[kLanes];  // its error bound
  int index[kLanes];
  int n = 0;
};

// offsetRayOriginErrorBound's last step on one component, without branches (so the lanes
// vectorize): nextFloatUp(v) if the offset is > 0, nextFloatDown(v) if < 0, else v; the same
// bits as offset.h's functions, their special cases (NaN, infinities, signed zeros) included.
inline float stepAway(float v, float offset) {
  const uint32_t b = std::bit_cast<uint32_t>(v);
  const bool neg = (b & 0x80000000u) != 0;
  const bool nonFinite = (b & 0x7fffffffu) >= 0x7f800000u;
  uint32_t up = neg ? b - 1 : b + 1;  // selects, not branches (& rather than &&)
  up = b == 0x80000000u ? 1u : up;
  up = nonFinite & (b != 0xff800000u) ? b : up;
  uint32_t down = neg ? b + 1 : b - 1;
  down = b == 0u ? 0x80000001u : down;
  down = nonFinite & (b != 0x7f800000u) ? b : down;
  uint32_t r = offset < 0.0f ? down : b;
  r = offset > 0.0f ? up : r;
  return std::bit_cast<float>(r);
}

// pbrt's offsetRayOriginErrorBound(p, err, n) per lane: p = (px..) or the refined (lx..) point
// (restrict parameters, so the loop vectorizes without alias checks).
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

void offsetLanes(Lanes& L, const float* bx, const float* by, const float* bz) {
  offsetLanes(L.nx, L.ny, L.nz, L.ex, L.ey, L.ez, bx, by, bz, L.lx, L.ly, L.lz);
}

void sphereLanes(Lanes& L) {
  constexpr float g5 = errorGamma(5), g2 = errorGamma(2);
  alignas(64) float rx[kLanes], ry[kLanes], rz[kLanes];
  for (int k = 0; k < kLanes; ++k) {
    // surfaceAtInto
    const float px = L.ox[k] + L.t[k] * L.dx[k], py = L.oy[k] + L.t[k] * L.dy[k],
                pz = L.oz[k] + L.t[k] * L.dz[k];
    float nx = (px - L.cx[k]) / L.r[k], ny = (py - L.cy[k]) / L.r[k], nz = (pz - L.cz[k]) / L.r[k];
    const bool flip = nx * L.dx[k] + ny * L.dy[k] + nz * L.dz[k] > 0.0f;
    nx = flip ? -nx : nx, ny = flip ? -ny : ny, nz = flip ? -nz : nz;
    L.px[k] = px, L.py[k] = py, L.pz[k] = pz, L.nx[k] = nx, L.ny[k] = ny, L.nz[k] = nz;
    // refineSpherePoint
    float qx = px - L.cx[k], qy = py - L.cy[k], qz = pz - L.cz[k];
    const float len = std::sqrt(qx * qx + qy * qy + qz * qz);
    const float s = len > 0.0f ? L.r[k] / len : 1.0f;
    if (len > 0.0f) qx *= s, qy *= s, qz *= s;
    rx[k] = L.cx[k] + qx, ry[k] = L.cy[k] + qy, rz[k] = L.cz[k] + qz;
    L.ex[k] = g5 * std::fabs(qx) + g2 * (std::fabs(L.cx[k]) + std::fabs(qx));
    L.ey[k] = g5 * std::fabs(qy) + g2 * (std::fabs(L.cy[k]) + std::fabs(qy));
    L.ez[k] = g5 * std::fabs(qz) + g2 * (std::fabs(L.cz[k]) + std::fabs(qz));
  }
  offsetLanes(L, rx, ry, rz);
}

// Planes: (cx, cy, cz) is the plane's point, (qx, qy, qz) its normal.
void planeLanes(Lanes& L) {
  constexpr float g7 = errorGamma(7);
  for (int k = 0; k < kLanes; ++k) {
    const float px = L.ox[k] + L.t[k] * L.dx[k], py = L.oy[k] + L.t[k] * L.dy[k],
                pz = L.oz[k] + L.t[k] * L.dz[k];
    float nx = L.qx[k], ny = L.qy[k], nz = L.qz[k];
    const bool flip = nx * L.dx[k] + ny * L.dy[k] + nz * L.dz[k] > 0.0f;
    nx = flip ? -nx : nx, ny = flip ? -ny : ny, nz = flip ? -nz : nz;
    L.px[k] = px, L.py[k] = py, L.pz[k] = pz, L.nx[k] = nx, L.ny[k] = ny, L.nz[k] = nz;
    // offsetPlaneOrigin + planeHitErrorBound
    const float ax = std::fabs(nx), ay = std::fabs(ny), az = std::fabs(nz);
    const float sum = ax + ay + az;
    const float points = ax * ((std::fabs(L.cx[k]) + 2.0f * std::fabs(L.ox[k])) + std::fabs(px)) +
                         ay * ((std::fabs(L.cy[k]) + 2.0f * std::fabs(L.oy[k])) + std::fabs(py)) +
                         az * ((std::fabs(L.cz[k]) + 2.0f * std::fabs(L.oz[k])) + std::fabs(pz));
    const float along =
        2.0f * std::fabs(L.t[k]) *
        (ax * std::fabs(L.dx[k]) + ay * std::fabs(L.dy[k]) + az * std::fabs(L.dz[k]));
    const float e = (g7 * (points + along) + 1e-9f) / sum;
    L.ex[k] = e, L.ey[k] = e, L.ez[k] = e;
  }
  offsetLanes(L, L.px, L.py, L.pz);
}

void addLane(Lanes& L, int i, const Ray& ray, const Hit& hit) {
  const int k = L.n++;
  L.index[k] = i;
  L.ox[k] = ray.org.x, L.oy[k] = ray.org.y, L.oz[k] = ray.org.z;
  L.dx[k] = ray.dir.x, L.dy[k] = ray.dir.y, L.dz[k] = ray.dir.z;
  L.t[k] = hit.t;
}

// Unused lanes repeat lane 0 (finite inputs, results dropped).
void padLanes(Lanes& L) {
  for (int k = L.n; k < kLanes; ++k) {
    L.ox[k] = L.ox[0], L.oy[k] = L.oy[0], L.oz[k] = L.oz[0], L.dx[k] = L.dx[0], L.dy[k] = L.dy[0];
    L.dz[k] = L.dz[0], L.t[k] = L.t[0], L.cx[k] = L.cx[0], L.cy[k] = L.cy[0], L.cz[k] = L.cz[0];
    L.r[k] = L.r[0], L.qx[k] = L.qx[0], L.qy[k] = L.qy[0], L.qz[k] = L.qz[0];
  }
}

void scatterLanes(const Scene& scene, const Lanes& L, const Hit* hits, SurfacePoint* out) {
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

void surfacePointsInto(const Scene& scene, SphereMethod sm, OffsetMethod m, float epsilon,
                       const Ray* rays, const Hit* hits, const bool* found, int n,
                       SurfacePoint* out) {
  if (m != OffsetMethod::ErrorBound) {
    for (int i = 0; i < n; ++i)
      if (found[i]) surfacePointInto(scene, sm, m, epsilon, rays[i], hits[i], out[i]);
    return;
  }
  Lanes spheres, planes;
  const auto flushSpheres = [&] {
    padLanes(spheres);
    sphereLanes(spheres);
    scatterLanes(scene, spheres, hits, out);
    spheres.n = 0;
  };
  const auto flushPlanes = [&] {
    padLanes(planes);
    planeLanes(planes);
    scatterLanes(scene, planes, hits, out);
    planes.n = 0;
  };
  for (int i = 0; i < n; ++i) {
    if (!found[i]) continue;
    const uint32_t object = hits[i].object;
    if (scene.isPlane(object)) {
      const Plane& pl = scene.plane(object);
      const int k = planes.n;
      addLane(planes, i, rays[i], hits[i]);
      planes.cx[k] = pl.point.x, planes.cy[k] = pl.point.y, planes.cz[k] = pl.point.z;
      planes.qx[k] = pl.normal.x, planes.qy[k] = pl.normal.y, planes.qz[k] = pl.normal.z;
      planes.r[k] = 0.0f;
      if (planes.n == kLanes) flushPlanes();
    } else {
      const Sphere& s = scene.spheres[object];
      if (testedInDouble(s, sm)) [[unlikely]] {
        surfacePointInto(scene, sm, m, epsilon, rays[i], hits[i], out[i]);
        continue;
      }
      const int k = spheres.n;
      addLane(spheres, i, rays[i], hits[i]);
      spheres.cx[k] = s.center.x, spheres.cy[k] = s.center.y, spheres.cz[k] = s.center.z;
      spheres.r[k] = s.radius;
      spheres.qx[k] = spheres.qy[k] = spheres.qz[k] = 0.0f;
      if (spheres.n == kLanes) flushSpheres();
    }
  }
  if (spheres.n) flushSpheres();
  if (planes.n) flushPlanes();
}

}  // namespace tt
