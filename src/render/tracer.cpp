#include "render/tracer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "backends/common/simd_records.h"
#include "core/intersect.h"
#include "core/pow.h"

namespace tt {

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit) {
  SurfacePoint sp;
  surfaceAtInto(scene, ray, hit, sp);
  return sp;
}

static bool castsShadow(const Scene& scene, uint32_t object) {
  return scene.isPlane(object) ? scene.plane(object).castShadow : scene.spheres[object].castShadow;
}

// The one-object test of the shadow cache: the same functions the backends call.
static bool objectBlocks(const Scene& scene, SphereMethod m, uint32_t object, const Ray& r) {
  if (scene.isPlane(object)) {
    const Plane& p = scene.plane(object);
    return intersectPlane(r.org, r.dir, p.point, p.normal, r.tMin, r.tMax) < kInf;
  }
  const Sphere& s = scene.spheres[object];
  if (testedInDouble(s, m)) [[unlikely]]
    return intersectSphereDouble(r.org, r.dir, exactPosition(s.center, s.centerExact),
                                 double(s.radius), r.tMin, r.tMax) < kInf;
  return intersectSphere(m, r.org, r.dir, s.center, s.radius, r.tMin, r.tMax) < kInf;
}

// The surface data of a hit, with the origin its secondary rays share (computed once, not once
// per light and again for the reflection), written straight into its buffer: a SurfacePoint
// built on the stack and copied costs a store-forwarding stall per point.
void Tracer::surfaceInto(const Ray& ray, const Hit& hit, SurfacePoint& sp) const {
  surfacePointInto(f_.scene, f_.settings.sphereMethod, f_.settings.offset,
                   f_.settings.offsetEpsilon, ray, hit, sp);
}

static TileBatch batchFor(const Scene& scene, const RenderOptions& s) {
  TileBatch b;
  b.shadows = s.shadowBatch && s.shading && s.shadows && s.shadowCache() == 0 && !s.skipPixels &&
              !scene.lights.empty();
  b.reflections = s.reflectionBatch && s.shading && s.reflectionDepth > 0 && !s.skipPixels;
  b.reflectedShadows = s.reflectedShadowBatch && b.shadows && b.reflections;
  // Shaded in SoA lanes when every batch that applies is on (no ray of depth 0 or 1's lights
  // traced one point at a time, where shadow caching's or skip pixels' order would matter), unless
  // a test asks for the lanes' oracle (RenderOptions::shadeTilesPerPixel, the retired switch
  // shading.batch=0: slower everywhere measured, issue 21).
  b.lanes = !s.shadeTilesPerPixel && s.shading && s.shadowCache() == 0 && !s.skipPixels &&
            (b.shadows || !s.shadows || scene.lights.empty()) &&
            (b.reflections || s.reflectionDepth == 0);
  if (b.lanes) {
    b.lane = std::make_unique<TileBatch::Lanes>();
    b.lane->terms.resize(scene.lights.size());
    b.lane->reflTerms.resize(scene.lights.size());
  }
  return b;
}

Tracer::Tracer(const FrameShared& frame)
    : f_(frame), cache_(frame.scene.lights.size()), batch_(batchFor(frame.scene, frame.settings)) {}

void Tracer::takeCounters() {
  stats_.objectTests += counters_.objectTests;  // RenderStats keeps its own plain counters
  stats_.boundTests += counters_.boundTests;
  counters_ = {};
}

// A clock read only when `on`: the time split (timesSplit) for the batched calls, render
// --profile (RenderOptions::profile) for the rays traced one at a time.
static std::chrono::steady_clock::time_point profileStart(bool on) {
  return on ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
}

Color Tracer::trace(const Ray& ray, int depth, float travelled) {
  Hit hit;
  const auto t0 = profileStart(f_.settings.profile);
  const bool found = f_.backend.intersect(ray, hit, &counters_);
  if (f_.settings.profile) stats_.reflectionSeconds += secondsSince(t0);  // trace() is reflection's
  takeCounters();
  if (!found) return f_.scene.background;
  SurfacePoint sp;
  surfaceInto(ray, hit, sp);
  bool blocked = false;
  return shade(ray, sp, depth, travelled + hit.t, PointAnswers{}, nullptr, blocked);
}

void Tracer::tracePrimary(const Ray* rays, Hit* hits, bool* found, int n) {
  const RayBatch batch{RayBatch::Kind::PrimaryTile, &f_.frame};
  const bool split = timesSplit(f_.settings);
  const auto t0 = profileStart(split);
  f_.backend.intersectMany(rays, hits, found, n, batch, &counters_);
  if (split) stats_.primarySeconds += secondsSince(t0);
  takeCounters();
  stats_.primaryRays += uint64_t(n);
}

Color Tracer::shadePrimary(const Ray& ray, const Hit& hit, bool found, bool& shadowed) {
  shadowed = false;
  if (!found) return f_.scene.background;
  SurfacePoint sp;
  surfaceInto(ray, hit, sp);
  return shade(ray, sp, 0, hit.t, PointAnswers{}, nullptr, shadowed);
}

Color Tracer::tracePixel(const Ray& ray, uint32_t& object) {
  Hit hit;
  bool found = false, shadowed = false;
  tracePrimary(&ray, &hit, &found, 1);
  object = found ? hit.object : UINT32_MAX;
  return shadePrimary(ray, hit, found, shadowed);
}

bool Tracer::cachedOccluder(size_t light, const Ray& ray) {
  std::vector<uint32_t>& c = cache_[light];
  for (size_t i = 0; i < c.size(); ++i) {
    ++stats_.shadowCacheTests;
    if (!objectBlocks(f_.scene, f_.settings.sphereMethod, c[i], ray)) continue;
    std::rotate(c.begin(), c.begin() + long(i), c.begin() + long(i) + 1);  // most recent first
    ++stats_.shadowCacheHits;
    return true;
  }
  return false;
}

void Tracer::remember(size_t light, uint32_t object) {
  std::vector<uint32_t>& c = cache_[light];
  c.insert(c.begin(), object);
  if (c.size() > size_t(f_.settings.shadowCache())) c.pop_back();
}

// The blocking object, found by closest hits that step past objects casting no shadow.
static uint32_t findOccluder(const FrameShared& f, Ray r, TraceCounters* counters) {
  Hit h;
  while (f.backend.intersect(r, h, counters)) {
    if (castsShadow(f.scene, h.object)) return h.object;
    r.tMin = h.t;
  }
  return UINT32_MAX;
}

bool Tracer::inShadow(size_t light, const SurfacePoint& sp, const vec3& toLight, float distance) {
  Ray r;
  r.org = sp.leave;
  r.dir = toLight;
  r.tMin = 0.0f;
  r.tMax = distance;
  ++stats_.shadowRays;
  const auto t0 = profileStart(f_.settings.profile);
  if (f_.settings.shadowCache() > 0 && cachedOccluder(light, r)) {
    if (f_.settings.profile) stats_.shadowSeconds += secondsSince(t0);
    return ++stats_.shadowBlocked, true;
  }
  uint32_t object = UINT32_MAX;
  const bool blocked = f_.settings.shadowCache() > 0 ? f_.backend.occluder(r, object, &counters_)
                                                     : f_.backend.occluded(r, &counters_);
  if (blocked && f_.settings.shadowCache() > 0) {
    if (object == UINT32_MAX) object = findOccluder(f_, r, &counters_);
    if (object != UINT32_MAX) remember(light, object);
  }
  if (f_.settings.profile) stats_.shadowSeconds += secondsSince(t0);
  takeCounters();
  stats_.shadowBlocked += blocked;
  return blocked;
}

// The answer of the point's shadow ray towards `light` from its batch.
bool Tracer::batchedShadow(const PointAnswers& a, size_t light) {
  const int s = a.shadows->slot[a.first + light];
  assert(s >= 0);
  ++stats_.shadowRays;
  const bool blocked = a.shadows->blocked[size_t(s)];
  stats_.shadowBlocked += blocked;
  return blocked;
}

// What light `index` does at sp (lights() has already applied range checking).
LightCase Tracer::lightCase(size_t index, const SurfacePoint& sp, vec3& l, float& d,
                            float& nl) const {
  const Light& light = f_.scene.lights[index];
  const vec3 toLight = light.position - sp.p;
  d = glm::length(toLight);
  if (d > light.range || d == 0.0f) return LightCase::AmbientOnly;
  l = toLight / d;
  nl = glm::dot(sp.normal, l);
  if (nl <= 0.0f) return LightCase::AmbientOnly;
  if (f_.settings.skipDarkLights && light.diffuse == Color(0.0f) && light.specular == Color(0.0f))
    return LightCase::AmbientOnly;  // the full path adds att * (0 + 0): same colour, no shadow ray
  if (f_.settings.shadows && receivesShadow(f_.scene, sp.object)) return LightCase::NeedsShadowRay;
  return LightCase::Lit;
}

Color Tracer::lightContribution(size_t index, const Ray& ray, const SurfacePoint& sp,
                                const PointAnswers& answers, bool& blocked) {
  const Light& light = f_.scene.lights[index];
  const Material& m = *sp.material;
  Color c = light.ambient * m.ambient;
  LightTerm own{vec3(0.0f), 0.0f, 0.0f, LightCase::AmbientOnly};
  const LightTerm* term = &own;  // read in place from a batch: no copy per point and light
  if (answers.shadows)  // computed by the batch's gather (gatherShadowRays): the same values
    term = &answers.shadows->terms[answers.first + index];
  else
    own.k = lightCase(index, sp, own.l, own.d, own.nl);
  const LightTerm& t = *term;
  if (t.k == LightCase::AmbientOnly) return c;
  if (t.k == LightCase::NeedsShadowRay &&
      (answers.shadows ? batchedShadow(answers, index) : inShadow(index, sp, t.l, t.d))) {
    blocked = true;
    return c;
  }
  const float att =
      1.0f / (light.attConstant + light.attLinear * t.d + light.attQuadric * t.d * t.d);
  const vec3 r = glm::reflect(-t.l, sp.normal);
  const float rv = std::max(0.0f, glm::dot(r, -ray.dir));
  const Color spec =
      rv > 0.0f ? light.specular * m.specular * powPositive(rv, m.shininess) : Color(0);
  return c + att * (light.diffuse * m.diffuse * t.nl + spec);
}

Color Tracer::lights(const Ray& ray, const SurfacePoint& sp, const PointAnswers& answers,
                     bool& blocked) {
  const Material& m = *sp.material;
  const bool ranged = f_.settings.lightRangeChecking && f_.reach.enabled();
  if (ranged && !f_.reach.anyLight(sp.object)) return f_.reach.ambientOnly(sp.object);
  Color c(0.0f);
  for (size_t i = 0; i < f_.scene.lights.size(); ++i) {
    if (ranged && !f_.reach.reaches(sp.object, i))
      c += f_.scene.lights[i].ambient * m.ambient;  // what lightContribution returns out of range
    else
      c += lightContribution(i, ray, sp, answers, blocked);
  }
  return c;
}

// Shades sp: its lights (answered by `answers` where batched), then its reflection, traced
// singly or, for a primary point of a batched tile (`tile` set), taken from the tile's batch.
// `blocked` is set when a shadow ray of this point was blocked.
Color Tracer::shade(const Ray& ray, const SurfacePoint& sp, int depth, float travelled,
                    const PointAnswers& answers, const TileBatch* tile, bool& blocked) {
  const Material& m = *sp.material;
  if (!f_.settings.shading) return m.diffuse;
  Color c = lights(ray, sp, answers, blocked);
  if (reflects(m.reflection, depth, travelled)) {
    if (tile)  // traced by the tile's batch (traceTile): the same ray
      c += m.reflection * reflectBatched(*tile, answers.reflection, depth, travelled);
    else
      c += m.reflection * traceReflection(ray, sp, depth, travelled);
  }
  return c;
}

// Whether shade() adds a reflection at a point whose material reflects `reflection`.
bool Tracer::reflects(float reflection, int depth, float travelled) const {
  const float limit = f_.settings.reflectionDistance;
  return reflection > 0.0f && depth < f_.settings.reflectionDepth &&
         (limit <= 0.0f || travelled < limit);
}

// The colour the reflection ray at sp (hit by `ray`) brings back, traced singly.
Color Tracer::traceReflection(const Ray& ray, const SurfacePoint& sp, int depth, float travelled) {
  Ray r;
  r.org = sp.leave;
  r.dir = glm::normalize(glm::reflect(ray.dir, sp.normal));
  r.tMin = 0.0f;
  r.tMax = kInf;
  ++stats_.reflectionRays;
  return trace(r, depth + 1, travelled);
}

// The colour the reflection ray k of a tile batch brings back, as trace() would.
Color Tracer::reflectBatched(const TileBatch& tile, int k, int depth, float travelled) {
  assert(k >= 0);
  ++stats_.reflectionRays;
  const size_t i = size_t(k);
  if (!tile.reflFound[i]) return f_.scene.background;
  PointAnswers answers;  // the reflected point's shadow rays: the second batch, if traced
  if (tile.reflectedShadows) answers = {&tile.reflShadow, i * f_.scene.lights.size(), -1};
  bool blocked = false;
  return shade(tile.reflRays[i], tile.reflSp[i], depth + 1, travelled + tile.reflHits[i].t, answers,
               nullptr, blocked);
}

void Tracer::traceTile(const Ray* rays, const Hit* hits, const bool* found, int n, TileBatch& b) {
  b.shaded = b.lanes && n <= kMaxShadePoints;
  if (b.shaded) return shadeTileLanes(rays, hits, found, n, b);  // surface points in lanes
  b.sp.resize(size_t(n));
  surfacePointsInto(f_.scene, f_.settings.sphereMethod, f_.settings.offset,
                    f_.settings.offsetEpsilon, rays, hits, found, n, b.sp.data());
  if (b.shadows) {
    gatherShadowRays(b.sp.data(), found, n, b.shadow);
    traceShadows(b.shadow);
  }
  if (b.reflections) traceTileReflections(rays, hits, found, n, b, b.reflectedShadows);
}

// The reflection rays shade() would trace at the tile's primary points, by the same condition
// and formula, traced with one intersectMany.
void Tracer::traceTileReflections(const Ray* rays, const Hit* hits, const bool* found, int n,
                                  TileBatch& b, bool reflectedShadows) {
  b.reflSlot.assign(size_t(n), -1);
  b.reflRays.clear();
  for (int i = 0; i < n; ++i) {
    if (!found[i]) continue;
    const SurfacePoint& sp = b.sp[size_t(i)];
    if (!reflects(sp.material->reflection, 0, hits[i].t)) continue;
    b.reflSlot[size_t(i)] = int(b.reflRays.size());
    Ray& r = b.reflRays.emplace_back();  // in place: no stack copy (store-forwarding stall)
    r.org = sp.leave;
    r.dir = glm::normalize(glm::reflect(rays[i].dir, sp.normal));
    r.tMin = 0.0f;
    r.tMax = kInf;
  }
  traceReflectionBatch(b);
  b.reflSp.resize(b.reflRays.size());
  surfacePointsInto(f_.scene, f_.settings.sphereMethod, f_.settings.offset,
                    f_.settings.offsetEpsilon, b.reflRays.data(), b.reflHits.data(),
                    b.reflFound.data.get(), int(b.reflRays.size()), b.reflSp.data());
  if (!reflectedShadows) return;
  // The shadow rays lights() would trace at the reflected points (depth 1), as one more batch.
  gatherShadowRays(b.reflSp.data(), b.reflFound.data.get(), int(b.reflRays.size()), b.reflShadow);
  traceShadows(b.reflShadow);
}

// The tile's reflection rays (b.reflRays) through one intersectMany.
void Tracer::traceReflectionBatch(TileBatch& b) {
  const size_t m = b.reflRays.size();
  bool* reflFound = b.reflFound.reserve(m);
  b.reflHits.resize(m);
  if (m > 0) {
    const bool split = timesSplit(f_.settings);
    const auto t0 = profileStart(split);
    f_.backend.intersectMany(b.reflRays.data(), b.reflHits.data(), reflFound, int(m), RayBatch{},
                             &counters_);
    if (split) stats_.reflectionSeconds += secondsSince(t0);
  }
  takeCounters();
}

// The rays lights() would trace at the points sps[i] with found[i], in the same order of tests,
// light by light so that neighbouring rays of the batch go to the same light (coherent packets).
void Tracer::gatherShadowRays(const SurfacePoint* sps, const bool* found, int n,
                              ShadowBatch& out) const {
  const size_t nl = f_.scene.lights.size();
  out.slot.assign(size_t(n) * nl, -1);
  out.terms.resize(size_t(n) * nl);
  out.rays.clear();
  const bool ranged = f_.settings.lightRangeChecking && f_.reach.enabled();
  // (4x4 pixel blocks per packet instead of tile rows: no faster on 100k spheres.)
  for (size_t li = 0; li < nl; ++li) {
    for (int i = 0; i < n; ++i) {
      if (!found[i]) continue;
      const SurfacePoint& sp = sps[i];
      if (ranged && (!f_.reach.anyLight(sp.object) || !f_.reach.reaches(sp.object, li))) continue;
      LightTerm& t = out.terms[size_t(i) * nl + li];  // kept for lightContribution
      t.l = vec3(0.0f);
      t.d = 0.0f;
      t.nl = 0.0f;
      t.k = lightCase(li, sp, t.l, t.d, t.nl);
      if (t.k != LightCase::NeedsShadowRay) continue;
      out.slot[size_t(i) * nl + li] = int(out.rays.size());
      Ray& r = out.rays.emplace_back();  // in place: no stack copy (store-forwarding stall)
      r.org = sp.leave;
      r.dir = t.l;
      r.tMin = 0.0f;
      r.tMax = t.d;
    }
  }
}

void Tracer::traceShadows(ShadowBatch& batch) {
  traceShadows(batch, batch.rays.size());
}

void Tracer::traceShadows(ShadowBatch& batch, size_t count) {
  bool* blocked = batch.blocked.reserve(count);
  if (count > 0) {
    const bool split = timesSplit(f_.settings);
    const auto t0 = profileStart(split);
    f_.backend.occludedMany(batch.rays.data(), blocked, int(count), &counters_);
    if (split) stats_.shadowSeconds += secondsSince(t0);
  }
  takeCounters();
}

Color Tracer::shadeTile(const TileBatch& b, int i, const Ray& ray, const Hit& hit, bool found) {
  if (b.shaded) return b.lane->color[size_t(i)];
  if (!found) return f_.scene.background;
  PointAnswers answers;
  if (b.shadows) answers.shadows = &b.shadow, answers.first = size_t(i) * f_.scene.lights.size();
  if (b.reflections) answers.reflection = b.reflSlot[size_t(i)];
  bool blocked = false;
  return shade(ray, b.sp[size_t(i)], 0, hit.t, answers, b.reflections ? &b : nullptr, blocked);
}

// The shadow rays of lanes pts, light by light as gatherShadowRays orders them,
// traced as one batch or (batched false) one at a time as inShadow would, their answers folded
// into the lanes' states.
void Tracer::laneShadows(const ShadePoints& pts, LightLanes& terms, ShadowBatch& batch,
                         bool batched) {
  const size_t nl = f_.scene.lights.size();
  // Whether light li has a lane that needs a shadow ray (one pass without branches).
  const auto needs = [&](size_t li) {
    const int32_t* state = terms.state.data() + li * size_t(kMaxShadePoints);
    int32_t any = 0;
    for (int k = 0; k < pts.padded; ++k) any |= int32_t(state[k] == kLaneNeedsShadowRay);
    return any != 0;
  };
  // The rays in batch.rays[0, count): each lane's ray is written and kept only if the lane needs
  // it (no branch per lane); the vector is sized once for every light's lanes.
  if (batch.rays.size() < nl * size_t(kMaxShadePoints)) {
    batch.rays.resize(nl * size_t(kMaxShadePoints));
    batch.lane.resize(nl * size_t(kMaxShadePoints));
  }
  Ray* __restrict rays = batch.rays.data();
  int* __restrict lane = batch.lane.data();
  size_t count = 0;
  for (size_t li = 0; li < nl; ++li) {
    if (!needs(li)) continue;
    const size_t base = li * size_t(kMaxShadePoints);
    const int32_t* state = terms.state.data() + base;
    for (int k0 = 0; k0 < pts.n; k0 += kShadeLanes) {  // sixteen rays transposed at a time
      using namespace simd;
      const size_t at = base + size_t(k0);
      const f16 c[8] = {load16(pts.ox + k0),    load16(pts.oy + k0),    load16(pts.oz + k0),
                        loadu16(&terms.lx[at]), loadu16(&terms.ly[at]), loadu16(&terms.lz[at]),
                        splat16(0.0f),          loadu16(&terms.d[at])};
      alignas(64) Ray sixteen[kShadeLanes];
      storeRecords16(c, &sixteen[0].org.x);
      const int m = std::min(kShadeLanes, pts.n - k0);
      for (int j = 0; j < m; ++j) {
        rays[count] = sixteen[j];
        lane[count] = int(at) + j;
        count += size_t(state[k0 + j] == kLaneNeedsShadowRay);
      }
    }
  }
  if (batched) {
    traceShadows(batch, count);
  } else {
    bool* blocked = batch.blocked.reserve(count);
    const auto t0 = profileStart(f_.settings.profile);
    for (size_t j = 0; j < count; ++j) blocked[j] = f_.backend.occluded(rays[j], &counters_);
    if (f_.settings.profile) stats_.shadowSeconds += secondsSince(t0);
    takeCounters();
  }
  stats_.shadowRays += count;
  uint64_t blockedCount = 0;  // each ray's answer into its lane's state
  const bool* blocked = batch.blocked.data.get();
  int32_t* __restrict states = terms.state.data();
  for (size_t j = 0; j < count; ++j) {
    const bool b = blocked[j];
    blockedCount += uint64_t(b);
    states[lane[j]] = b ? kLaneAmbientOnly : kLaneLit;
  }
  stats_.shadowBlocked += blockedCount;
}

// The lanes: the whole tile's colours, as shadeTile would shade pixel after pixel (the same
// rays, counters and floats): the primary points' shadow batch, the reflection batch, the
// reflected points' shadow rays (batched or one at a time), Phong in lanes for both sets of
// points, reflections deeper than 1 traced singly.
void Tracer::shadeTileLanes(const Ray* rays, const Hit* hits, const bool* found, int n,
                            TileBatch& b) {
  TileBatch::Lanes& L = *b.lane;
  const Scene& scene = f_.scene;
  loadShadePoints(scene, f_.settings, rays, hits, found, n, L.points);
  lightLanes(scene, f_.settings, f_.reach, L.points, L.terms);
  if (b.shadows) laneShadows(L.points, L.terms, b.shadow, true);
  size_t m = 0;
  const ShadePoints& P = L.points;
  // Per primary lane: whether it has a reflection ray and the colour that ray brings back
  // (reflectBatched's: the background where it hits nothing).
  int32_t* __restrict has = L.hasReflection;
  float* __restrict rcr = L.rr;
  float* __restrict rcg = L.rg;
  float* __restrict rcb = L.rb;
  std::fill_n(has, P.padded, 0);
  if (b.reflections) {  // traceTileReflections' rays, their directions in lanes
    alignas(64) float rx[kMaxShadePoints], ry[kMaxShadePoints], rz[kMaxShadePoints];
    alignas(64) int lane[kMaxShadePoints];  // per reflection ray: its primary lane
    reflectLanes(P, rx, ry, rz);
    b.reflRays.resize(size_t(P.n));  // at most
    for (int k = 0; k < P.n; ++k) {
      const int i = P.index[k];
      if (!reflects(P.reflection[k], 0, hits[i].t)) continue;
      has[k] = 1;
      lane[m] = k;
      Ray& r = b.reflRays[m++];
      r.org = vec3(P.ox[k], P.oy[k], P.oz[k]);
      r.dir = vec3(rx[k], ry[k], rz[k]);
      r.tMin = 0.0f;
      r.tMax = kInf;
    }
    b.reflRays.resize(m);
    traceReflectionBatch(b);
    stats_.reflectionRays += m;
    loadShadePoints(scene, f_.settings, b.reflRays.data(), b.reflHits.data(),
                    b.reflFound.data.get(), int(m), L.reflPoints);
    lightLanes(scene, f_.settings, f_.reach, L.reflPoints, L.reflTerms);
    if (b.shadows) laneShadows(L.reflPoints, L.reflTerms, b.reflShadow, b.reflectedShadows);
    phongLanes(scene, L.reflTerms, L.reflPoints);
    std::fill_n(rcr, P.padded, scene.background.r);
    std::fill_n(rcg, P.padded, scene.background.g);
    std::fill_n(rcb, P.padded, scene.background.b);
    const ShadePoints& R = L.reflPoints;
    const bool deeper = f_.settings.reflectionDepth > 1;
    for (int r = 0; r < R.n; ++r) {  // the reflected points' colours into their primary lanes
      const int j = R.index[r], k = lane[j];
      Color rc(R.cr[r], R.cg[r], R.cb[r]);
      const float travelled = hits[P.index[k]].t + b.reflHits[size_t(j)].t;
      if (deeper && reflects(R.reflection[r], 1, travelled)) {  // its own reflection, singly
        SurfacePoint rsp;  // what traceReflection reads of it: the normal and the origin
        rsp.normal = vec3(R.nx[r], R.ny[r], R.nz[r]);
        rsp.leave = vec3(R.ox[r], R.oy[r], R.oz[r]);
        rc += R.reflection[r] * traceReflection(b.reflRays[size_t(j)], rsp, 1, travelled);
      }
      rcr[k] = rc.r, rcg[k] = rc.g, rcb[k] = rc.b;
    }
  }
  phongLanes(scene, L.terms, L.points);
  addReflectionLanes(L.hasReflection, L.rr, L.rg, L.rb, L.points);  // shade()'s c += r * rc
  L.color.resize(size_t(n));
  Color* color = L.color.data();
  if (P.n == n) {  // every ray hit: lane k is pixel k
    for (int k = 0; k < n; ++k) color[k] = Color(P.cr[k], P.cg[k], P.cb[k]);
    return;
  }
  std::fill_n(color, n, scene.background);
  for (int k = 0; k < P.n; ++k) color[P.index[k]] = Color(P.cr[k], P.cg[k], P.cb[k]);
}

}  // namespace tt
