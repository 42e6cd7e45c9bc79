#include "render/tracer.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/intersect.h"

namespace tt {

// The origin of a shadow or reflection ray leaving sp: offset.h's offsetHitOrigin, told the
// surface so pbrt's error bound can reproject sphere points (issue 5 stress study).
static vec3 secondaryOrigin(const Scene& scene, const RenderSettings& s, const SurfacePoint& sp) {
  if (scene.isPlane(sp.object))
    return offsetHitOrigin(s.offset, sp.p, sp.normal, s.offsetEpsilon, scene.plane(sp.object).point, 0.0f);
  const Sphere& sphere = scene.spheres[sp.object];
  return offsetHitOrigin(s.offset, sp.p, sp.normal, s.offsetEpsilon, sphere.center, sphere.radius);
}

// Written in place (see Tracer::surfaceInto).
static void surfaceAtInto(const Scene& scene, const Ray& ray, const Hit& hit, SurfacePoint& sp) {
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

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit) {
  SurfacePoint sp;
  surfaceAtInto(scene, ray, hit, sp);
  return sp;
}

static bool receivesShadow(const Scene& scene, uint32_t object) {
  return scene.isPlane(object) ? scene.plane(object).receiveShadow
                               : scene.spheres[object].receiveShadow;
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
  return intersectSphere(m, r.org, r.dir, s.center, s.radius, r.tMin, r.tMax) < kInf;
}

// The surface data of a hit, with the origin its secondary rays share (computed once, not once
// per light and again for the reflection).
SurfacePoint Tracer::surface(const Ray& ray, const Hit& hit) const {
  SurfacePoint sp;
  surfaceInto(ray, hit, sp);
  return sp;
}

// The same, written straight into a tile buffer: a SurfacePoint built on the stack and copied
// costs a store-forwarding stall per point (its wide loads wait on the narrow stores).
void Tracer::surfaceInto(const Ray& ray, const Hit& hit, SurfacePoint& sp) const {
  surfaceAtInto(f_.scene, ray, hit, sp);
  sp.leave = secondaryOrigin(f_.scene, f_.settings, sp);
}

Tracer::Tracer(const FrameShared& frame) : f_(frame), cache_(frame.scene.lights.size()) {}

void Tracer::takeCounters() {
  stats_.objectTests += counters_.objectTests;  // RenderStats keeps its own plain counters
  stats_.boundTests += counters_.boundTests;
  counters_ = {};
}

Color Tracer::trace(const Ray& ray, int depth, float travelled) {
  Hit hit;
  const bool found = f_.backend.intersect(ray, hit, &counters_);
  takeCounters();
  if (!found) return f_.scene.background;
  return shade(ray, surface(ray, hit), depth, travelled + hit.t);
}

void Tracer::tracePrimary(const Ray* rays, Hit* hits, bool* found, int n) {
  f_.backend.intersectPrimary(rays, hits, found, n, &counters_);
  takeCounters();
  stats_.primaryRays += uint64_t(n);
}

Color Tracer::shadePrimary(const Ray& ray, const Hit& hit, bool found) {
  shadowed_ = false;
  if (!found) return f_.scene.background;
  return shade(ray, surface(ray, hit), 0, hit.t);
}

Color Tracer::tracePixel(const Ray& ray, uint32_t& object) {
  Hit hit;
  bool found = false;
  tracePrimary(&ray, &hit, &found, 1);
  object = found ? hit.object : UINT32_MAX;
  return shadePrimary(ray, hit, found);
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
  if (c.size() > size_t(f_.settings.shadowCache)) c.pop_back();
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
  if (pixelSlots_) {  // answered by the tile's batch
    const int s = pixelSlots_[light];
    assert(s >= 0);
    ++stats_.shadowRays;
    const bool blocked = pixelBlocked_[size_t(s)];
    stats_.shadowBlocked += blocked;
    return blocked;
  }
  Ray r;
  r.org = sp.leave;
  r.dir = toLight;
  r.tMin = 0.0f;
  r.tMax = distance;
  ++stats_.shadowRays;
  if (f_.settings.shadowCache > 0 && cachedOccluder(light, r)) return ++stats_.shadowBlocked, true;
  uint32_t object = UINT32_MAX;
  const bool blocked = f_.settings.shadowCache > 0 ? f_.backend.occluder(r, object, &counters_)
                                                   : f_.backend.occluded(r, &counters_);
  if (blocked && f_.settings.shadowCache > 0) {
    if (object == UINT32_MAX) object = findOccluder(f_, r, &counters_);
    if (object != UINT32_MAX) remember(light, object);
  }
  takeCounters();
  stats_.shadowBlocked += blocked;
  return blocked;
}

// What light `index` does at sp (lights() has already applied range checking): adds only its
// ambient term, lights it without a shadow test, or needs a shadow ray towards l over d.
Tracer::LightCase Tracer::lightCase(size_t index, const SurfacePoint& sp, vec3& l, float& d,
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

Color Tracer::lightContribution(size_t index, const Ray& ray, const SurfacePoint& sp) {
  const Light& light = f_.scene.lights[index];
  const Material& m = *sp.material;
  Color c = light.ambient * m.ambient;
  vec3 l(0.0f);
  float d = 0.0f, nl = 0.0f;
  LightCase k;
  if (pixelTerms_) {  // computed by the tile's gather (gatherShadowRays): the same values
    const LightTerm& t = pixelTerms_[index];
    k = t.k;
    l = t.l;
    d = t.d;
    nl = t.nl;
  } else {
    k = lightCase(index, sp, l, d, nl);
  }
  if (k == LightCase::AmbientOnly) return c;
  if (k == LightCase::NeedsShadowRay && inShadow(index, sp, l, d)) {
    blocked_ = true;
    return c;
  }
  const float att = 1.0f / (light.attConstant + light.attLinear * d + light.attQuadric * d * d);
  const vec3 r = glm::reflect(-l, sp.normal);
  const float rv = std::max(0.0f, glm::dot(r, -ray.dir));
  const Color spec = rv > 0.0f ? light.specular * m.specular * std::pow(rv, m.shininess) : Color(0);
  return c + att * (light.diffuse * m.diffuse * nl + spec);
}

Color Tracer::lights(const Ray& ray, const SurfacePoint& sp) {
  const Material& m = *sp.material;
  const bool ranged = f_.settings.lightRangeChecking && f_.reach.enabled();
  if (ranged && !f_.reach.anyLight(sp.object)) return f_.reach.ambientOnly(sp.object);
  Color c(0.0f);
  for (size_t i = 0; i < f_.scene.lights.size(); ++i) {
    if (ranged && !f_.reach.reaches(sp.object, i))
      c += f_.scene.lights[i].ambient * m.ambient;  // what lightContribution returns out of range
    else
      c += lightContribution(i, ray, sp);
  }
  return c;
}

Color Tracer::shade(const Ray& ray, const SurfacePoint& sp, int depth, float travelled) {
  const Material& m = *sp.material;
  if (!f_.settings.shading) return m.diffuse;
  blocked_ = false;
  Color c = lights(ray, sp);
  pixelSlots_ = nullptr;  // a batch answers only the primary point's shadow rays
  pixelTerms_ = nullptr;
  if (depth == 0) shadowed_ = blocked_;
  const float limit = f_.settings.reflectionDistance;
  const int batched = depth == 0 ? pixelRefl_ : -2;
  pixelRefl_ = -2;  // a batch answers only the primary point's reflection ray
  if (m.reflection > 0.0f && depth < f_.settings.reflectionDepth && (limit <= 0.0f || travelled < limit)) {
    if (batched != -2) {  // traced by the tile's batch (traceTile): the same ray
      assert(batched >= 0);
      ++stats_.reflectionRays;
      const size_t k = size_t(batched);
      if (!reflFound_[k]) return c + m.reflection * f_.scene.background;
      if (batchesReflectedShadows()) {  // the reflected point's shadow rays: the second batch
        pixelSlots_ = reflShadowSlot_.data() + k * f_.scene.lights.size();
        pixelTerms_ = reflTerms_.data() + k * f_.scene.lights.size();
        pixelBlocked_ = reflBlocked_.get();
      }
      c += m.reflection * shade(reflRays_[k], reflSp_[k], depth + 1, travelled + reflHits_[k].t);
      pixelSlots_ = nullptr;
      pixelTerms_ = nullptr;
      return c;
    }
    Ray r;
    r.org = sp.leave;
    r.dir = glm::normalize(glm::reflect(ray.dir, sp.normal));
    r.tMin = 0.0f;
    r.tMax = kInf;
    ++stats_.reflectionRays;
    c += m.reflection * trace(r, depth + 1, travelled);
  }
  return c;
}

bool Tracer::batchesReflections() const {
  const RenderSettings& s = f_.settings;
  return s.reflectionBatch && s.shading && s.reflectionDepth > 0 && !s.skipPixels;
}

bool Tracer::batchesReflectedShadows() const {
  return f_.settings.reflectedShadowBatch && batchesShadows() && batchesReflections();
}

bool Tracer::batchesShadows() const {
  const RenderSettings& s = f_.settings;
  return s.shadowBatch && s.shading && s.shadows && s.shadowCache == 0 && !s.skipPixels &&
         !f_.scene.lights.empty();
}

void Tracer::traceTile(const Ray* rays, const Hit* hits, const bool* found, int n) {
  tileSp_.resize(size_t(n));
  for (int i = 0; i < n; ++i)
    if (found[i]) surfaceInto(rays[i], hits[i], tileSp_[size_t(i)]);
  if (batchesShadows()) traceTileShadows(found, n);
  if (batchesReflections()) traceTileReflections(rays, hits, found, n);
}

// The reflection rays shade() would trace at the tile's primary points, by the same condition
// and formula, traced with one intersectMany.
void Tracer::traceTileReflections(const Ray* rays, const Hit* hits, const bool* found, int n) {
  const float limit = f_.settings.reflectionDistance;
  reflSlot_.assign(size_t(n), -1);
  reflRays_.clear();
  for (int i = 0; i < n; ++i) {
    if (!found[i]) continue;
    const SurfacePoint& sp = tileSp_[size_t(i)];
    if (!(sp.material->reflection > 0.0f && (limit <= 0.0f || hits[i].t < limit))) continue;
    reflSlot_[size_t(i)] = int(reflRays_.size());
    Ray& r = reflRays_.emplace_back();  // in place: no stack copy (store-forwarding stall)
    r.org = sp.leave;
    r.dir = glm::normalize(glm::reflect(rays[i].dir, sp.normal));
    r.tMin = 0.0f;
    r.tMax = kInf;
  }
  const size_t m = reflRays_.size();
  if (m > reflCapacity_) {
    reflCapacity_ = m;
    reflFound_ = std::make_unique<bool[]>(m);
  }
  reflHits_.resize(m);
  if (m > 0) f_.backend.intersectMany(reflRays_.data(), reflHits_.data(), reflFound_.get(), int(m), &counters_);
  takeCounters();
  reflSp_.resize(m);
  for (size_t k = 0; k < m; ++k)
    if (reflFound_[k]) surfaceInto(reflRays_[k], reflHits_[k], reflSp_[k]);
  if (!batchesReflectedShadows()) return;
  // The shadow rays lights() would trace at the reflected points (depth 1), as one more batch.
  gatherShadowRays(reflSp_.data(), reflFound_.get(), int(m), reflShadowSlot_, reflTerms_,
                   reflShadowRays_);
  const size_t nr = reflShadowRays_.size();
  if (nr > reflBlockedCapacity_) {
    reflBlockedCapacity_ = nr;
    reflBlocked_ = std::make_unique<bool[]>(nr);
  }
  if (nr > 0)
    f_.backend.occludedMany(reflShadowRays_.data(), reflBlocked_.get(), int(nr), &counters_);
  takeCounters();
}

// The rays lights() would trace at the points sp[i] with found[i], in the same order of tests,
// light by light so that neighbouring rays of the batch go to the same light (coherent packets);
// slot[i * lights + light] is the index of a ray in rays, -1 for none.
void Tracer::gatherShadowRays(const SurfacePoint* sps, const bool* found, int n,
                              std::vector<int>& slot, std::vector<LightTerm>& terms,
                              std::vector<Ray>& rays) const {
  const size_t nl = f_.scene.lights.size();
  slot.assign(size_t(n) * nl, -1);
  terms.resize(size_t(n) * nl);
  rays.clear();
  const bool ranged = f_.settings.lightRangeChecking && f_.reach.enabled();
  // (4x4 pixel blocks per packet instead of tile rows: no faster on 100k spheres.)
  for (size_t li = 0; li < nl; ++li) {
    for (int i = 0; i < n; ++i) {
      if (!found[i]) continue;
      const SurfacePoint& sp = sps[i];
      if (ranged && (!f_.reach.anyLight(sp.object) || !f_.reach.reaches(sp.object, li))) continue;
      LightTerm& t = terms[size_t(i) * nl + li];  // kept for lightContribution
      t.l = vec3(0.0f);
      t.d = 0.0f;
      t.nl = 0.0f;
      t.k = lightCase(li, sp, t.l, t.d, t.nl);
      if (t.k != LightCase::NeedsShadowRay) continue;
      slot[size_t(i) * nl + li] = int(rays.size());
      Ray& r = rays.emplace_back();  // in place: no stack copy (store-forwarding stall)
      r.org = sp.leave;
      r.dir = t.l;
      r.tMin = 0.0f;
      r.tMax = t.d;
    }
  }
}

void Tracer::traceTileShadows(const bool* found, int n) {
  gatherShadowRays(tileSp_.data(), found, n, slot_, terms_, batchRays_);
  if (batchRays_.size() > batchCapacity_) {
    batchCapacity_ = batchRays_.size();
    batchBlocked_ = std::make_unique<bool[]>(batchCapacity_);
  }
  if (!batchRays_.empty())
    f_.backend.occludedMany(batchRays_.data(), batchBlocked_.get(), int(batchRays_.size()), &counters_);
  takeCounters();
}

Color Tracer::shadeBatched(int i, const Ray& ray, const Hit& hit, bool found) {
  shadowed_ = false;
  if (!found) return f_.scene.background;
  pixelSlots_ = batchesShadows() ? slot_.data() + size_t(i) * f_.scene.lights.size() : nullptr;
  pixelBlocked_ = batchBlocked_.get();
  pixelTerms_ = pixelSlots_ ? terms_.data() + size_t(i) * f_.scene.lights.size() : nullptr;
  pixelRefl_ = batchesReflections() ? reflSlot_[size_t(i)] : -2;
  const Color c = shade(ray, tileSp_[size_t(i)], 0, hit.t);
  pixelSlots_ = nullptr;
  pixelTerms_ = nullptr;
  pixelRefl_ = -2;
  return c;
}

}  // namespace tt
