#include "core/intersect.h"
#include "scene/scene.h"

namespace tt {

namespace {

// Moves one position and its exact digits by -origin.
void rebase(vec3& value, dvec3& exact, const dvec3& origin) {
  exact = exactPosition(value, exact) - origin;
  value = vec3(exact);
}

}  // namespace

Camera relativeTo(const Camera& camera, const dvec3& origin) {
  Camera c = camera;
  rebase(c.eye, c.eyeExact, origin);
  rebase(c.target, c.targetExact, origin);
  return c;
}

Scene relativeTo(const Scene& scene, const dvec3& origin) {
  Scene s = scene;
  s.camera = relativeTo(scene.camera, origin);
  for (Light& l : s.lights) rebase(l.position, l.positionExact, origin);
  const dvec3 eye = exactPosition(s.camera.eye, s.camera.eyeExact);
  for (Sphere& sp : s.spheres) {
    rebase(sp.center, sp.centerExact, origin);
    sp.precise = sphereNeedsDouble(sp.centerExact, double(sp.radius), eye);
  }
  for (Plane& p : s.planes) rebase(p.point, p.pointExact, origin);
  return s;
}

}  // namespace tt
