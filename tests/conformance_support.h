// The backend conformance list: every backend x structure the factory can build, and the
// brute-force answers they are held to (a plain loop over spheres and planes with core/intersect.h).
// tests/test_conformance.cpp runs every variant through every Backend method; other tests take
// their variants from here rather than keeping lists of their own.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "backends/table.h"
#include "core/intersect.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt::testing {

using Sets = std::vector<std::pair<std::string, std::string>>;

// A backend configuration under test.
struct Variant {
  std::string label;    // test-name friendly: letters, digits, '_'
  std::string backend;  // makeBackend name
  Sets sets;            // config settings
  bool tolerant = false;  // embree-native: Embree's own sphere formula, t agrees only closely
  bool thesis() const { return backend == "thesis"; }
};

// Every backend and structure: the hand-written tracer under each hierarchy.type, Embree's user
// geometry (which calls intersectSphere) with each packet / stream path, Embree's SPHERE_POINT,
// the double-precision reference.
inline const std::vector<Variant>& allVariants() {
  static const std::vector<Variant> v = {
      {"thesis_none", "thesis", {{"hierarchy.type", "none"}}},
      {"thesis_scene", "thesis", {{"hierarchy.type", "scene"}}},
      {"thesis_spheres", "thesis", {{"hierarchy.type", "spheres"}}},
      {"thesis_aabb", "thesis", {{"hierarchy.type", "aabb"}}},
      {"thesis_octree", "thesis", {{"hierarchy.type", "octree"}}},
      {"thesis_bvh", "thesis", {{"hierarchy.type", "bvh"}}},
      {"embree", "embree", {}},
      {"embree_single", "embree", {{"embree.packet", "1"}, {"embree.shadowpacket", "1"}}},
      {"embree_packet4", "embree", {{"embree.packet", "4"}, {"embree.shadowpacket", "4"}}},
      {"embree_packet8", "embree", {{"embree.packet", "8"}, {"embree.shadowpacket", "8"}}},
      {"embree_stream", "embree", {{"embree.packet", "0"}, {"embree.shadowpacket", "0"}}},
      {"embree_high_robust", "embree", {{"embree.quality", "high"}, {"embree.flags", "compact,robust"}}},
      {"embree_native", "embree-native", {}, true},
      {"embree_native_single", "embree-native", {{"embree.packet", "1"}, {"embree.shadowpacket", "1"}}, true},
      {"reference", "reference", {}, true},  // double precision: t agrees with float closely
  };
  return v;
}

// The hand-written variants only (every hierarchy.type).
inline std::vector<Variant> thesisVariants() {
  std::vector<Variant> out;
  for (const Variant& v : allVariants())
    if (v.thesis()) out.push_back(v);
  return out;
}

// The per-frame options (thesis §3.1, §5.3, §6.1) that change how a primary tile is answered.
inline const std::vector<std::pair<std::string, Sets>>& perFrameOptions() {
  static const std::vector<std::pair<std::string, Sets>> o = {
      {"precompute", {{"primary.precompute", "1"}}},
      {"frustum", {{"viewfrustumculling.use", "1"}}},
      {"extents_sorted", {{"projectionextents.value", "1"}, {"projectionextents.sorted", "1"}}},
      {"extents_binned", {{"projectionextents.value", "1"}, {"projectionextents.binned", "1"}}},
      {"extents_binned_sorted",
       {{"projectionextents.value", "1"}, {"projectionextents.binned", "1"}, {"projectionextents.sorted", "1"}}},
  };
  return o;
}

// The variant as --set strings ("backend.name=...", then "key=value" each), for tests that
// render through the pipeline.
inline std::vector<std::string> setStrings(const Variant& v) {
  std::vector<std::string> out = {"backend.name=" + v.backend};
  for (const auto& [key, value] : v.sets) out.push_back(key + "=" + value);
  return out;
}

// Every float variant (not the double-precision reference, which has its own integrator and
// counters) as --set strings.
inline std::vector<std::vector<std::string>> allSetStrings() {
  std::vector<std::vector<std::string>> out;
  for (const Variant& v : allVariants())
    if (v.backend != "reference") out.push_back(setStrings(v));  // the float backends
  return out;
}

inline std::unique_ptr<Backend> makeVariant(const Variant& v, const Scene& scene, const Sets& extra = {}) {
  Config c;
  for (const auto& [key, value] : v.sets) c.set(key, value);
  for (const auto& [key, value] : extra) c.set(key, value);
  return makeBackend(v.backend, scene, c);
}

// ---- brute force ------------------------------------------------------------------------------

// Closest hit: every sphere in id order, then every plane strictly nearer (as the flat loop).
inline bool bruteIntersect(const Scene& s, const Ray& r, Hit& hit) {
  Hit best;
  best.t = r.tMax;
  bool found = false;
  for (uint32_t i = 0; i < s.spheres.size(); ++i) {
    const float t = intersectSphere(r.org, r.dir, s.spheres[i].center, s.spheres[i].radius, r.tMin, best.t);
    if (t < best.t) best = Hit{t, i}, found = true;
  }
  const uint32_t base = uint32_t(s.spheres.size());
  for (uint32_t i = 0; i < s.planes.size(); ++i) {
    const float t = intersectPlane(r.org, r.dir, s.planes[i].point, s.planes[i].normal, r.tMin, best.t);
    if (t < best.t) best = Hit{t, base + i}, found = true;
  }
  if (found) hit = best;
  return found;
}

// The t at which object `id` (spheres, then planes) is hit in (tMin, tMax), kInf if not.
inline float bruteHitOf(const Scene& s, const Ray& r, uint32_t id) {
  if (id < s.spheres.size())
    return intersectSphere(r.org, r.dir, s.spheres[id].center, s.spheres[id].radius, r.tMin, r.tMax);
  const size_t p = id - s.spheres.size();
  if (p >= s.planes.size()) return kInf;
  return intersectPlane(r.org, r.dir, s.planes[p].point, s.planes[p].normal, r.tMin, r.tMax);
}

inline bool castsShadow(const Scene& s, uint32_t id) {
  if (id < s.spheres.size()) return s.spheres[id].castShadow;
  return id - s.spheres.size() < s.planes.size() && s.planes[id - s.spheres.size()].castShadow;
}

// Any casting object in (tMin, tMax).
inline bool bruteOccluded(const Scene& s, const Ray& r) {
  const uint32_t n = uint32_t(s.spheres.size() + s.planes.size());
  for (uint32_t id = 0; id < n; ++id)
    if (castsShadow(s, id) && bruteHitOf(s, r, id) < kInf) return true;
  return false;
}

// ---- scenes -----------------------------------------------------------------------------------

// N random spheres in a cube (side grows with cbrt N), optionally a ground plane; every 7th
// sphere casts no shadow. The camera looks at the cube from outside.
inline Scene randomScene(int n, unsigned seed, bool plane = true) {
  Scene s;
  s.materials.push_back(Material{});
  std::mt19937 rng(seed);
  const float side = 100.0f * std::cbrt(float(std::max(n, 1)) / 1000.0f);
  std::uniform_real_distribution<float> pos(-side, side), rad(0.5f, 3.0f);
  for (int i = 0; i < n; ++i) {
    Sphere sp;
    sp.center = vec3(pos(rng), pos(rng), pos(rng));
    sp.radius = rad(rng);
    sp.castShadow = i % 7 != 3;
    s.spheres.push_back(sp);
  }
  if (plane) {
    Plane p;
    p.point = vec3(0.0f, -side - 5.0f, 0.0f);
    p.normal = vec3(0.0f, 1.0f, 0.0f);
    s.planes.push_back(p);
  }
  s.camera.eye = vec3(0.0f, 0.3f * side, -2.5f * side);
  return s;
}

}  // namespace tt::testing
