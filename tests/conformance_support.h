// The backend conformance list: every backend x structure the factory can build, and the
// brute-force answers they are held to (check/cases.h: a plain loop over spheres and planes).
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
#include "check/cases.h"
#include "check/check.h"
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
using check::perFrameOptions;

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

// ---- brute force and scenes: check/cases.h (shared with twintrace check-backend) -------------

using check::bruteHitOf;
using check::bruteIntersect;
using check::bruteOccluded;
using check::castsShadow;
using check::randomScene;

}  // namespace tt::testing
