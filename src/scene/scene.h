// The plain-data scene: what the XML scene file (thesis §7.2, extended) describes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/intersect.h"
#include "core/math.h"

namespace tt {

// A position as exactly as the scene knows it: `exact` (what the file wrote, in double) when it
// still rounds to the float `value`, else the float (code changed the float after loading).
inline dvec3 exactPosition(const vec3& value, const dvec3& exact) {
  return vec3(exact) == value ? exact : dvec3(value);
}

struct Camera {
  vec3 eye{0.0f, 0.0f, -10.0f};
  vec3 target{0.0f};
  vec3 up{0.0f, 1.0f, 0.0f};
  float nearPlane = 1.0f;   // rays live in [near, far] along the view
  float farPlane = 1.0e30f;
  float fovDegrees = 60.0f;  // horizontal field of view
  dvec3 eyeExact{0.0, 0.0, -10.0}, targetExact{0.0};  // in double, see exactPosition
};

struct Material {
  std::string name;
  Color ambient{0.0f};
  Color diffuse{0.0f};
  Color specular{0.0f};
  float shininess = 1.0f;
  float reflection = 0.0f;  // weight of the reflected ray, [0, 1]
};

struct Light {
  vec3 position{0.0f};
  Color ambient{0.0f};
  Color diffuse{0.0f};
  Color specular{0.0f};
  float attConstant = 1.0f, attLinear = 0.0f, attQuadric = 0.0f;
  float range = 1.0e30f;  // the light reaches no farther
  dvec3 positionExact{0.0};
};

struct Sphere {
  vec3 center{0.0f};
  float radius = 1.0f;
  uint32_t material = 0;  // index into Scene::materials
  bool castShadow = true;
  bool receiveShadow = true;
  int line = 0;  // source line, for messages
  dvec3 centerExact{0.0};
  // Tested in double on centerExact under the robust method (core/intersect.h
  // sphereNeedsDouble): set by relativeTo for the eye it centres on, so once per sphere and frame
  // of reference (a huge sphere the eye stands close to, like stress_floor's floor).
  bool precise = false;
};

// Whether sphere s is tested in double (intersectSphereDouble on its exact centre, with the
// precise offset): marked precise at load, under the robust method (the naive one stays the
// thesis's float formula). The one rule every backend, the shadow cache and the offsets follow.
inline bool testedInDouble(const Sphere& s, SphereMethod m) {
  return s.precise && m == SphereMethod::Robust;
}

struct Plane {
  vec3 point{0.0f};
  vec3 normal{0.0f, 1.0f, 0.0f};  // unit length
  uint32_t material = 0;
  bool castShadow = true;
  bool receiveShadow = true;
  int line = 0;
  dvec3 pointExact{0.0};
};

enum class BoundKind { Sphere, Aabb };

// An authored hierarchy node (<group bound="sphere|aabb">, thesis §5.1).
struct Group {
  BoundKind bound = BoundKind::Sphere;
  std::vector<uint32_t> spheres;  // indices into Scene::spheres
  std::vector<uint32_t> groups;   // indices into Scene::groups
  int line = 0;
};

struct Scene {
  std::string path;  // the file it was loaded from, "" if built in code
  Camera camera;
  Color background{0.0f};
  std::vector<Material> materials;
  std::vector<Light> lights;
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<Group> groups;
  std::vector<uint32_t> rootGroups;  // groups not inside another group

  // Object ids used in Hit::object: spheres first, then planes.
  uint32_t objectCount() const { return uint32_t(spheres.size() + planes.size()); }
  bool isPlane(uint32_t object) const { return object >= spheres.size(); }
  const Plane& plane(uint32_t object) const { return planes[object - spheres.size()]; }
  uint32_t materialOf(uint32_t object) const {
    return isPlane(object) ? plane(object).material : spheres[object].material;
  }
};

// The scene with every position moved by -origin, computed in double from the exact positions
// and rounded to float once: an eye-centred scene when origin is the eye (issue 12), so float
// spends its digits near the viewer, not on where the file put the origin. Directions, radii
// and everything else are unchanged, but Sphere::precise, which is chosen anew for the moved
// camera's eye.
Scene relativeTo(const Scene& scene, const dvec3& origin);
// The camera moved the same way (a viewer's camera handed to an eye-centred pipeline).
Camera relativeTo(const Camera& camera, const dvec3& origin);

}  // namespace tt
