#include "scene/random_scene.h"

#include <algorithm>
#include <cmath>

namespace tt {

namespace {
struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * double(next() >> 11) * 0x1.0p-53; }
};
}  // namespace

Scene makeRandomScene(int spheres, int lights, uint64_t seed) {
  // Keep in step with tools/make_random_scene.py.
  SplitMix64 rng{seed};
  Scene s;
  const double side = 12.0 * std::sqrt(double(std::max(spheres, 1)));  // half-width of the field
  s.camera.eye = vec3(0.0f, float(1.1 * side + 60.0), float(-1.6 * side - 60.0));
  s.camera.target = vec3(0.0f);
  s.camera.up = vec3(0.0f, 1.0f, 0.0f);
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 1.0e7f;
  s.camera.fovDegrees = 60.0f;
  s.background = Color(0.05f, 0.05f, 0.1f);
  auto mat = [](const char* name, Color d, float refl) {
    Material m;
    m.name = name;
    m.ambient = d * 0.1f;
    m.diffuse = d;
    m.specular = Color(0.5f);
    m.shininess = 32.0f;
    m.reflection = refl;
    return m;
  };
  s.materials = {mat("red", Color(0.7f, 0.15f, 0.1f), 0.0f), mat("green", Color(0.2f, 0.6f, 0.2f), 0.2f),
                 mat("blue", Color(0.2f, 0.3f, 0.7f), 0.4f), mat("floor", Color(0.5f, 0.5f, 0.45f), 0.2f)};
  for (int i = 0; i < lights; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / std::max(lights, 1);
    Light l;
    l.position = vec3(float(0.6 * side * std::cos(a)), float(0.8 * side + 50.0), float(0.6 * side * std::sin(a)));
    l.ambient = Color(0.05f);
    l.diffuse = Color(float(0.9 / std::max(lights, 1)));
    l.specular = Color(0.5f);
    s.lights.push_back(l);
  }
  for (int i = 0; i < spheres; ++i) {
    Sphere sp;
    const double x = rng.uniform(-side, side), z = rng.uniform(-side, side);
    const double r = rng.uniform(2.0, 5.0), y = r + rng.uniform(0.0, 10.0);
    sp.center = vec3(float(x), float(y), float(z));
    sp.radius = float(r);
    sp.material = uint32_t(rng.next() % 3);
    s.spheres.push_back(sp);
  }
  Plane p;
  p.point = vec3(0.0f);
  p.normal = vec3(0.0f, 1.0f, 0.0f);
  p.material = 3;
  s.planes.push_back(p);
  return s;
}

}  // namespace tt
