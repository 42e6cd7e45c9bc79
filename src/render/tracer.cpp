#include "render/tracer.h"

#include <algorithm>
#include <cmath>

namespace tt {

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit) {
  SurfacePoint sp;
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
  return sp;
}

void Tracer::takeCounters() {
  stats_.objectTests += counters_.objectTests;
  stats_.boundTests += counters_.boundTests;
  counters_ = {};
}

Color Tracer::trace(const Ray& ray, int depth) {
  Hit hit;
  const bool found = backend_.intersect(ray, hit, &counters_);
  takeCounters();
  if (!found) return scene_.background;
  return shade(ray, surfaceAt(scene_, ray, hit), depth);
}

void Tracer::tracePrimary(const Ray* rays, Hit* hits, bool* found, int n) {
  backend_.intersectPrimary(rays, hits, found, n, &counters_);
  takeCounters();
  stats_.primaryRays += uint64_t(n);
}

Color Tracer::shadePrimary(const Ray& ray, const Hit& hit, bool found) {
  if (!found) return scene_.background;
  return shade(ray, surfaceAt(scene_, ray, hit), 0);
}

static bool receivesShadow(const Scene& scene, uint32_t object) {
  return scene.isPlane(object) ? scene.plane(object).receiveShadow
                               : scene.spheres[object].receiveShadow;
}

bool Tracer::inShadow(const SurfacePoint& sp, const vec3& toLight, float distance) {
  if (!settings_.shadows || !receivesShadow(scene_, sp.object)) return false;
  Ray r;
  r.org = offsetRayOrigin(settings_.offset, sp.p, sp.normal, settings_.offsetEpsilon);
  r.dir = toLight;
  r.tMin = 0.0f;
  r.tMax = distance;
  ++stats_.shadowRays;
  const bool blocked = backend_.occluded(r, &counters_);
  takeCounters();
  return blocked;
}

Color Tracer::lightContribution(const Light& light, const Ray& ray, const SurfacePoint& sp) {
  const Material& m = *sp.material;
  Color c = light.ambient * m.ambient;
  const vec3 toLight = light.position - sp.p;
  const float d = glm::length(toLight);
  if (d > light.range || d == 0.0f) return c;
  const vec3 l = toLight / d;
  const float nl = glm::dot(sp.normal, l);
  if (nl <= 0.0f || inShadow(sp, l, d)) return c;
  const float att = 1.0f / (light.attConstant + light.attLinear * d + light.attQuadric * d * d);
  const vec3 r = glm::reflect(-l, sp.normal);
  const float rv = std::max(0.0f, glm::dot(r, -ray.dir));
  const Color spec = rv > 0.0f ? light.specular * m.specular * std::pow(rv, m.shininess) : Color(0);
  return c + att * (light.diffuse * m.diffuse * nl + spec);
}

Color Tracer::shade(const Ray& ray, const SurfacePoint& sp, int depth) {
  const Material& m = *sp.material;
  if (!settings_.shading) return m.diffuse;
  Color c(0.0f);
  for (const Light& light : scene_.lights) c += lightContribution(light, ray, sp);
  if (m.reflection > 0.0f && depth < settings_.reflectionDepth) {
    Ray r;
    r.org = offsetRayOrigin(settings_.offset, sp.p, sp.normal, settings_.offsetEpsilon);
    r.dir = glm::normalize(glm::reflect(ray.dir, sp.normal));
    r.tMin = 0.0f;
    r.tMax = kInf;
    ++stats_.reflectionRays;
    c += m.reflection * trace(r, depth + 1);
  }
  return c;
}

}  // namespace tt
