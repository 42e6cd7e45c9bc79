// Phong over a tile's points at once (Tracer's tile lanes): the points in SoA lanes, light by
// light, each lane computing Tracer::lightCase and Tracer::lightContribution with the same float
// operations in the same order (the build has no FMA contraction), so the same colours bit for
// bit; the highlight's x^y is core/pow.h's powPositive on both paths.
#pragma once

#include <cstdint>
#include <vector>

#include "render/lighting.h"
#include "render/renderer.h"
#include "render/surfaces.h"

namespace tt {

constexpr int kShadeLanes = 16;       // the lane loops run over a multiple of this
constexpr int kMaxShadePoints = 256;  // points of one batch at most (a 16x16 tile)

// What light li does at lane k (LightLanes::state): the lightCase cases, then, once the shadow
// ray is answered, NeedsShadowRay becomes Lit or (blocked) AmbientOnly.
enum : int32_t { kLaneAmbientOnly = 0, kLaneLit = 1, kLaneNeedsShadowRay = 2 };

// The points of a batch that hit something, one per lane (index: the point's row in its batch),
// with their ray direction and material; cr, cg, cb receive the lights' sum (Tracer::lights).
struct ShadePoints {
  int n = 0, padded = 0;  // lanes used; rounded up to kShadeLanes (the extra lanes are zeros)
  alignas(64) int index[kMaxShadePoints];
  alignas(64) uint32_t object[kMaxShadePoints];
  alignas(64) int32_t receive[kMaxShadePoints];  // shadows on and the object receives them
  alignas(64) float px[kMaxShadePoints], py[kMaxShadePoints], pz[kMaxShadePoints];
  alignas(64) float nx[kMaxShadePoints], ny[kMaxShadePoints], nz[kMaxShadePoints];
  alignas(64) float vx[kMaxShadePoints], vy[kMaxShadePoints], vz[kMaxShadePoints];
  alignas(64) float ar[kMaxShadePoints], ag[kMaxShadePoints], ab[kMaxShadePoints];
  alignas(64) float dr[kMaxShadePoints], dg[kMaxShadePoints], db[kMaxShadePoints];
  alignas(64) float sr[kMaxShadePoints], sg[kMaxShadePoints], sb[kMaxShadePoints];
  alignas(64) float ox[kMaxShadePoints], oy[kMaxShadePoints], oz[kMaxShadePoints];  // leave
  alignas(64) float shininess[kMaxShadePoints], reflection[kMaxShadePoints];
  alignas(64) float cr[kMaxShadePoints], cg[kMaxShadePoints], cb[kMaxShadePoints];
};

// Per light li and lane k, at [li * kMaxShadePoints + k]: the distance d, the unit direction l
// and N·l of lightCase, and the state.
struct LightLanes {
  std::vector<float> d, lx, ly, lz, nl;
  std::vector<int32_t> state;
  void resize(size_t lights);
};

bool receivesShadow(const Scene& scene, uint32_t object);

// The points i < n <= kMaxShadePoints with found[i], hit by rays[i] at hits[i], into lanes: their
// surface points as surfacePointInto computes them, in lanes of kSurfaceLanes with the
// error-bound offset (surfaceLanes; precise spheres and the other offsets point by point).
void loadShadePoints(const Scene& scene, const RenderOptions& s, const Ray* rays, const Hit* hits,
                     const bool* found, int n, ShadePoints& out);
// Every light's case at every lane (Tracer::lights' range check, then lightCase).
void lightLanes(const Scene& scene, const RenderOptions& s, const LightReach& reach,
                const ShadePoints& pts, LightLanes& out);
// The lights' sum into pts.cr/cg/cb (no lane may be left NeedsShadowRay).
void phongLanes(const Scene& scene, const LightLanes& terms, ShadePoints& pts);
// shade()'s reflection term: at each lane k with has[k], c += reflection * (rr, rg, rb)[k] (the
// same float operations as Color's), where (rr, rg, rb) is the colour its reflection ray brought.
void addReflectionLanes(const int32_t* has, const float* rr, const float* rg, const float* rb,
                        ShadePoints& pts);
// The direction of each lane's reflection ray (Tracer::traceReflection's
// normalize(reflect(v, N))) into rx, ry, rz.
void reflectLanes(const ShadePoints& pts, float* rx, float* ry, float* rz);

}  // namespace tt
