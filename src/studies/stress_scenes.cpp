// Acne in rendered scenes: the stress scenes' pixels against the reference backend, and the
// self-hits of a backend's secondary rays.
#include <algorithm>
#include <filesystem>

#include "core/offset.h"
#include "metrics/image_metrics.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "studies/stress.h"

namespace tt {

// ---------------------------------------------------------------------------------------------
// Acne in a rendered scene

Image renderDefault8(const Scene& scene, const std::string& backend, int width, int height) {
  Config c;
  c.setResolution(width, height, "stress");
  c.setBackend(backend, "stress");
  return quantize8(Pipeline(scene, c).render());
}

uint64_t pixelsOverTwoSteps(const Image& a, const Image& b) {
  uint64_t n = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const Color d = glm::abs(a.pixels()[i] - b.pixels()[i]);
    n += std::max({d.r, d.g, d.b}) > 2.5f / 255.0f;
  }
  return n;
}

std::vector<SceneError> stressSceneErrors(const std::vector<std::string>& scenePaths, int width, int height) {
  std::vector<SceneError> rows;
  for (const std::string& path : scenePaths) {
    const Scene scene = loadScene(path);
    const std::string baseline = defaultBackend().name;
    const Image truth = renderDefault8(scene, referenceBackend().name, width, height);
    const Image thesis = renderDefault8(scene, baseline, width, height);
    for (const std::string& b : floatBackendNames()) {
      const Image img = b == baseline ? thesis : renderDefault8(scene, b, width, height);
      const std::string name = std::filesystem::path(path).stem().string();
      rows.push_back({name, b, img.pixels().size(), pixelsOverTwoSteps(img, truth), pixelsOverTwoSteps(img, thesis)});
    }
  }
  return rows;
}

SelfHitStats countSelfHits(const Scene& scene, const Backend& backend, const RenderOptions& settings) {
  SelfHitStats st;
  const CameraFrame cam(scene.camera, settings.width, settings.height);
  auto isSelf = [&](uint32_t object, const vec3& n, bool insideSphere, const vec3& dir, const Ray& r) {
    Hit h;
    if (!backend.intersect(r, h) || h.object != object) return false;
    if (!insideSphere) return true;
    const double chord = 2.0 * double(scene.spheres[object].radius) * double(glm::dot(n, dir));
    return double(h.t) < 0.5 * chord;
  };
  for (int y = 0; y < settings.height; ++y)
    for (int x = 0; x < settings.width; ++x) {
      const Ray ray = cam.primary(x, y);
      Hit hit;
      if (!backend.intersect(ray, hit)) continue;
      ++st.primaryHits;
      const vec3 p = ray.org + hit.t * ray.dir;
      vec3 n;
      bool insideSphere = false;
      if (scene.isPlane(hit.object)) {
        n = scene.plane(hit.object).normal;
      } else {
        const Sphere& s = scene.spheres[hit.object];
        n = (p - s.center) / s.radius;
      }
      if (glm::dot(n, ray.dir) > 0.0f) {
        n = -n;
        insideSphere = !scene.isPlane(hit.object);
      }
      const vec3 org =
          scene.isPlane(hit.object)
              ? offsetPlaneOrigin(settings.offset, p, n, settings.offsetEpsilon,
                                  scene.plane(hit.object).point, ray, hit.t)
              : offsetHitOrigin(settings.offset, p, n, settings.offsetEpsilon,
                                scene.spheres[hit.object].center, scene.spheres[hit.object].radius);
      for (const Light& light : scene.lights) {
        const vec3 toLight = light.position - p;
        const float dist = glm::length(toLight);
        if (dist == 0.0f) continue;
        const vec3 l = toLight / dist;
        if (glm::dot(n, l) <= 0.0f) continue;
        Ray r;
        r.org = org;
        r.dir = l;
        r.tMax = dist;
        ++st.shadowRays;
        st.selfHits += isSelf(hit.object, n, insideSphere, l, r);
      }
      Ray r;
      r.org = org;
      r.dir = glm::normalize(glm::reflect(ray.dir, n));
      ++st.reflectionRays;
      st.selfHits += isSelf(hit.object, n, insideSphere, r.dir, r);
    }
  return st;
}

}  // namespace tt
