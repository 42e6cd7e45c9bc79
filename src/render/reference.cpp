#include "render/reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>


#include "backends/common/exact_scene.h"
#include "render/parallel.h"

namespace tt {

namespace {

using dcolor = dvec3;

struct ExactCamera {
  dvec3 eye, u, v, n;
  double tanX, tanY, nearPlane, farPlane;
  int width, height;
};

ExactCamera exactCamera(const Camera& cam, int width, int height) {
  ExactCamera c;
  c.eye = exactPosition(cam.eye, cam.eyeExact);
  c.n = glm::normalize(c.eye - exactPosition(cam.target, cam.targetExact));
  c.u = glm::normalize(glm::cross(dvec3(cam.up), c.n));
  c.v = glm::cross(c.n, c.u);
  c.tanX = std::tan(double(cam.fovDegrees) * M_PI / 360.0);
  c.tanY = c.tanX * height / width;
  c.nearPlane = cam.nearPlane, c.farPlane = cam.farPlane;
  c.width = width, c.height = height;
  return c;
}

struct ExactLight {
  dvec3 position;
  dcolor ambient, diffuse, specular;
  double c, l, q, range;
};

struct ExactMaterial {
  dcolor ambient, diffuse, specular;
  double shininess, reflection;
};

// A hit being shaded: where, its normal facing the ray, what it is made of.
struct ExactPoint {
  dvec3 p, normal;
  uint32_t object;
  const ExactMaterial* material;
  bool receives;
};

class ExactTracer {
 public:
  ExactTracer(const Scene& scene, const RenderOptions& s) : scene_(scene), s_(s), exact_(scene) {
    for (const Light& l : scene.lights)
      lights_.push_back({exactPosition(l.position, l.positionExact), dcolor(l.ambient), dcolor(l.diffuse),
                         dcolor(l.specular), l.attConstant, l.attLinear, l.attQuadric, l.range});
    for (const Material& m : scene.materials)
      materials_.push_back(
          {dcolor(m.ambient), dcolor(m.diffuse), dcolor(m.specular), m.shininess, m.reflection});
  }

  dcolor trace(const dvec3& o, const dvec3& d, double tMin, double tMax, uint32_t self, int depth,
               double travelled) const {
    ExactHit h;
    if (!exact_.closest(o, d, tMin, tMax, self, h)) return dcolor(scene_.background);
    return shade(pointAt(o, d, h), d, depth, travelled + h.t);
  }

 private:
  ExactPoint pointAt(const dvec3& o, const dvec3& d, const ExactHit& h) const {
    ExactPoint e;
    e.p = o + h.t * d;
    e.object = h.object;
    if (exact_.isPlane(h.object)) {
      e.normal = exact_.planes[h.object - exact_.spheres.size()].normal;
      e.receives = scene_.plane(h.object).receiveShadow;
    } else {
      const ExactScene::Ball& b = exact_.spheres[h.object];
      e.normal = glm::normalize(e.p - b.center);
      e.receives = scene_.spheres[h.object].receiveShadow;
    }
    if (glm::dot(e.normal, d) > 0.0) e.normal = -e.normal;
    e.material = &materials_[scene_.materialOf(h.object)];
    return e;
  }

  dcolor light(const ExactLight& light, const ExactPoint& e, const dvec3& dir) const {
    const ExactMaterial& m = *e.material;
    const dcolor ambient = light.ambient * m.ambient;
    const dvec3 toLight = light.position - e.p;
    const double d = glm::length(toLight);
    if (d > light.range || d == 0.0) return ambient;
    const dvec3 l = toLight / d;
    const double nl = glm::dot(e.normal, l);
    if (nl <= 0.0) return ambient;
    if (s_.shadows && e.receives && exact_.occluded(e.p, l, 0.0, d, e.object)) return ambient;
    const double att = 1.0 / (light.c + light.l * d + light.q * d * d);
    const double rv = std::max(0.0, glm::dot(glm::reflect(-l, e.normal), -dir));
    const dcolor spec = rv > 0.0 ? light.specular * m.specular * std::pow(rv, m.shininess) : dcolor(0.0);
    return ambient + att * (light.diffuse * m.diffuse * nl + spec);
  }

  dcolor shade(const ExactPoint& e, const dvec3& dir, int depth, double travelled) const {
    const ExactMaterial& m = *e.material;
    if (!s_.shading) return m.diffuse;
    dcolor c(0.0);
    for (const ExactLight& l : lights_) c += light(l, e, dir);
    const double limit = s_.reflectionDistance;
    if (m.reflection > 0.0 && depth < s_.reflectionDepth && (limit <= 0.0 || travelled < limit)) {
      const dvec3 r = glm::normalize(glm::reflect(dir, e.normal));
      c += m.reflection * trace(e.p, r, 0.0, exact::kNone, e.object, depth + 1, travelled);
    }
    return c;
  }

  const Scene& scene_;
  const RenderOptions& s_;
  ExactScene exact_;
  std::vector<ExactLight> lights_;
  std::vector<ExactMaterial> materials_;
};

// The primary ray of pixel (x, y) by DESIGN.md's camera, limited to [near, far] along the view.
dcolor tracePixel(const ExactTracer& tracer, const ExactCamera& c, int x, int y) {
  const double sx = (2.0 * (x + 0.5) / c.width - 1.0) * c.tanX;
  const double sy = (1.0 - 2.0 * (y + 0.5) / c.height) * c.tanY;
  const dvec3 d = glm::normalize(-c.n + sx * c.u + sy * c.v);
  const double along = -glm::dot(d, c.n);
  return tracer.trace(c.eye, d, c.nearPlane / along, c.farPlane / along, UINT32_MAX, 0, 0.0);
}

}  // namespace

Image renderReference(const Scene& scene, const Camera& camera, const RenderOptions& s, RenderStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  Image img(s.width, s.height);
  const ExactCamera cam = exactCamera(camera, s.width, s.height);
  const ExactTracer tracer(scene, s);
  std::atomic<uint64_t> nonFinite{0};
  parallelFor(s.threads, s.height, [&](int y) {
    for (int x = 0; x < s.width; ++x) {
      const dcolor c = tracePixel(tracer, cam, x, y);
      const bool ok = std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b);
      nonFinite += !ok;
      img.at(x, y) = ok ? Color(c) : Color(0.0f);
    }
  });
  if (stats) {
    *stats = {};
    stats->primaryRays = uint64_t(s.width) * uint64_t(s.height);
    stats->nonFinite = nonFinite;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

}  // namespace tt
