#include "scene/random_scene.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tt {

namespace {

// Keep every function here in step with tools/make_random_scene.py: the same draws in the same
// order, the same double arithmetic.
struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * double(next() >> 11) * 0x1.0p-53; }
  double logUniform(double lo, double hi) { return lo * std::pow(hi / lo, uniform(0.0, 1.0)); }
};

Material material(const char* name, Color d, float refl) {
  Material m;
  m.name = name;
  m.ambient = d * 0.1f;
  m.diffuse = d;
  m.specular = Color(0.5f);
  m.shininess = 32.0f;
  m.reflection = refl;
  return m;
}

// The camera at `eye` looking at `target`, y up, 60 degrees.
void setCamera(Scene& s, const vec3& eye, const vec3& target) {
  s.camera.eye = eye;
  s.camera.target = target;
  s.camera.up = vec3(0.0f, 1.0f, 0.0f);
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 1.0e7f;
  s.camera.fovDegrees = 60.0f;
}

// L lights on a circle of radius `radius` at height `height`, sharing 0.9 of diffuse light.
void addLights(Scene& s, int lights, double radius, double height) {
  for (int i = 0; i < lights; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / std::max(lights, 1);
    Light l;
    l.position = vec3(float(radius * std::cos(a)), float(height), float(radius * std::sin(a)));
    l.ambient = Color(0.05f);
    l.diffuse = Color(float(0.9 / std::max(lights, 1)));
    l.specular = Color(0.5f);
    s.lights.push_back(l);
  }
}

void addSphere(Scene& s, SplitMix64& rng, double x, double y, double z, double r) {
  Sphere sp;
  sp.center = vec3(float(x), float(y), float(z));
  sp.radius = float(r);
  sp.material = uint32_t(rng.next() % 3);
  s.spheres.push_back(sp);
}

void addFloor(Scene& s, double height) {
  Plane p;
  p.point = vec3(0.0f, float(height), 0.0f);
  p.normal = vec3(0.0f, 1.0f, 0.0f);
  p.material = 3;
  s.planes.push_back(p);
}

void makeField(Scene& s, SplitMix64& rng, int spheres, int lights) {
  const double side = 12.0 * std::sqrt(double(std::max(spheres, 1)));  // half-width of the field
  setCamera(s, vec3(0.0f, float(1.1 * side + 60.0), float(-1.6 * side - 60.0)), vec3(0.0f));
  addLights(s, lights, 0.6 * side, 0.8 * side + 50.0);
  for (int i = 0; i < spheres; ++i) {
    const double x = rng.uniform(-side, side), z = rng.uniform(-side, side);
    const double r = rng.uniform(2.0, 5.0), y = r + rng.uniform(0.0, 10.0);
    addSphere(s, rng, x, y, z, r);
  }
  addFloor(s, 0.0);
}

// Half the cube's side: 1000 spheres in a cube of side 60, the same density at every N.
double cubeRoot(double v) {
  return std::pow(v, 1.0 / 3.0);
}  // pow: the same libm call as Python's **
double cubeHalf(int spheres) {
  return 30.0 * cubeRoot(std::max(spheres, 1) / 1000.0);
}

void makeCube(Scene& s, SplitMix64& rng, int spheres, int lights) {
  const double h = cubeHalf(spheres);
  setCamera(s, vec3(0.0f, float(h * 1.8 + 3.0), float(-3.2 * h)), vec3(0.0f, float(h + 3.0), 0.0f));
  addLights(s, lights, 2.0 * h, 3.0 * h + 3.0);
  for (int i = 0; i < spheres; ++i) {
    const double x = rng.uniform(-h, h), y = rng.uniform(3.0, 2.0 * h + 3.0),
                 z = rng.uniform(-h, h);
    addSphere(s, rng, x, y, z, rng.uniform(0.5, 3.0));
  }
  addFloor(s, 0.0);
}

// A cluster: its centre, spread and share of the spheres.
struct Cluster {
  double x, y, z, spread;
};

void makeClusters(Scene& s, SplitMix64& rng, int spheres, int lights) {
  const double h = 3.0 * cubeHalf(spheres);  // the stadium
  const int k =
      std::max(2, int(cubeRoot(double(std::max(spheres, 1))) + 0.5));  // about N^(1/3) clusters
  std::vector<Cluster> clusters;
  std::vector<double> cumulative;  // the clusters' weights, summed in order
  double total = 0.0;
  for (int i = 0; i < k; ++i) {
    Cluster c;
    c.x = rng.uniform(-h, h), c.y = rng.uniform(0.2 * h, 1.8 * h), c.z = rng.uniform(-h, h);
    c.spread = h * rng.logUniform(0.002, 0.2);  // knots to clouds
    total += rng.logUniform(1.0, 1000.0);
    clusters.push_back(c);
    cumulative.push_back(total);
  }
  setCamera(s, vec3(0.0f, float(1.6 * h), float(-2.8 * h)), vec3(0.0f, float(h), 0.0f));
  addLights(s, lights, 1.5 * h, 3.0 * h);
  const int big = std::min(spheres, 4);  // the teapots: large spheres among the small
  for (int i = 0; i < spheres - big; ++i) {
    const double pick = rng.uniform(0.0, total);
    const size_t at =
        size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const Cluster& c = clusters[std::min(at, clusters.size() - 1)];
    double d[3];
    for (double& v : d) {  // a bell from three draws, taken in order
      const double a = rng.uniform(-1.0, 1.0), b = rng.uniform(-1.0, 1.0),
                   e = rng.uniform(-1.0, 1.0);
      v = (a + b + e) / 3.0;
    }
    const double r = c.spread * 0.0002 * std::pow(10.0, 3.0 * std::pow(rng.uniform(0.0, 1.0), 3.0));
    addSphere(s, rng, c.x + c.spread * d[0], c.y + c.spread * d[1], c.z + c.spread * d[2], r);
  }
  for (int i = 0; i < big; ++i) {
    const double x = rng.uniform(-h, h), y = rng.uniform(0.2 * h, 1.8 * h), z = rng.uniform(-h, h);
    addSphere(s, rng, x, y, z, h * rng.uniform(0.03, 0.08));
  }
  addFloor(s, 0.0);
}

}  // namespace

const char* layoutName(Layout layout) {
  switch (layout) {
    case Layout::Field:
      return "field";
    case Layout::Cube:
      return "cube";
    case Layout::Clusters:
      return "clusters";
  }
  return "field";
}

std::optional<Layout> parseLayout(const std::string& name) {
  for (Layout l : {Layout::Field, Layout::Cube, Layout::Clusters})
    if (name == layoutName(l)) return l;
  return std::nullopt;
}

const char* layoutNames() {
  return "field | cube | clusters";
}

Scene makeRandomScene(int spheres, int lights, uint64_t seed, Layout layout) {
  SplitMix64 rng{seed};
  Scene s;
  s.background = Color(0.05f, 0.05f, 0.1f);
  s.materials = {material("red", Color(0.7f, 0.15f, 0.1f), 0.0f),
                 material("green", Color(0.2f, 0.6f, 0.2f), 0.2f),
                 material("blue", Color(0.2f, 0.3f, 0.7f), 0.4f),
                 material("floor", Color(0.5f, 0.5f, 0.45f), 0.2f)};
  switch (layout) {
    case Layout::Field:
      makeField(s, rng, spheres, lights);
      break;
    case Layout::Cube:
      makeCube(s, rng, spheres, lights);
      break;
    case Layout::Clusters:
      makeClusters(s, rng, spheres, lights);
      break;
  }
  return s;
}

}  // namespace tt
