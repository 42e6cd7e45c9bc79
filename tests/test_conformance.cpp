// Backend conformance: every variant of tests/conformance_support.h (each backend x structure)
// through every Backend method, on an empty scene, one sphere, the thesis scenes and random
// spheres, against brute force. intersect, occluded, occluder, intersectMany as incoherent and
// as primary-tile batches (with the frame from beginFrame) and occludedMany, in batches of 1, 2,
// 15, 16, 17, 255 and 256 rays; axis-parallel rays; coherent tiles from a camera, also under the
// per-frame options. The same t bits and object for every variant using intersectSphere
// (a tie between two objects at the same t may name either); embree-native, Embree's own sphere
// formula, within 1e-4 relative and a few grazing rays decided the other way.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "conformance_support.h"
#include "rays_support.h"
#include "render/camera.h"
#include "scene/loader.h"

using namespace tt;
using namespace tt::testing;

namespace {

constexpr int kSizes[] = {1, 2, 15, 16, 17, 255, 256};
constexpr float kTolerance = 1e-4f;  // embree-native: relative |dt|

const std::vector<std::string>& sceneNames() {
  static const std::vector<std::string> n = {"empty",  "one_sphere",     "scene1",    "scene2",
                                             "scene3", "thesis_example", "random100", "random5000"};
  return n;
}

Scene oneSphere() {
  Scene s;
  s.materials.push_back(Material{});
  Sphere sp;
  sp.center = vec3(1.0f, 2.0f, 10.0f);
  sp.radius = 2.0f;
  s.spheres.push_back(sp);
  s.camera.eye = vec3(1.0f, 2.0f, -10.0f);
  s.camera.target = sp.center;
  return s;
}

Scene makeScene(const std::string& name) {
  if (name == "empty") return Scene{};
  if (name == "one_sphere") return oneSphere();
  if (name == "random100") return randomScene(100, 107);
  if (name == "random5000") return randomScene(5000, 5007);  // > 4096: the BVH builds in parallel
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name + ".xml");
}

const Scene& sceneNamed(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, makeScene(name)).first;
  return it->second;
}

// Mismatches of one variant on one scene, with the first few described.
class Tally {
 public:
  Tally(const Scene& scene, bool tolerant) : scene_(scene), tolerant_(tolerant) {}

  // One closest-hit answer against brute force. A miss must leave `got` as it was (`before`).
  void hit(const char* what, const Ray& r, bool found, const Hit& got, const Hit& before) {
    ++rays_;
    Hit ref;
    const bool refFound = bruteIntersect(scene_, r, ref);
    hits_ += refFound;
    if (found != refFound) return fail(what, r, "found " + std::to_string(found));
    if (!found) {
      if (got.t != before.t || got.object != before.object) fail(what, r, "miss wrote the hit");
      return;
    }
    if (tolerant_) {
      const float dt = std::fabs(got.t - ref.t) / std::max(1.0f, ref.t);
      if (dt > kTolerance) fail(what, r, "t " + std::to_string(got.t) + " vs " + std::to_string(ref.t));
      return;
    }
    const bool sameT = std::bit_cast<uint32_t>(got.t) == std::bit_cast<uint32_t>(ref.t);
    const bool tie = got.object != ref.object && bruteHitOf(scene_, r, got.object) == ref.t;
    if (!sameT || (got.object != ref.object && !tie))
      fail(what, r, "object " + std::to_string(got.object) + " t " + std::to_string(got.t) + " vs object " +
                        std::to_string(ref.object) + " t " + std::to_string(ref.t));
  }

  void occlusion(const char* what, const Ray& r, bool blocked) {
    ++rays_;
    if (blocked != bruteOccluded(scene_, r)) fail(what, r, "occluded " + std::to_string(blocked));
  }

  // occluder(): the answer of occluded(), and a named blocker must really block.
  void occluder(const char* what, const Ray& r, bool blocked, uint32_t object) {
    occlusion(what, r, blocked);
    if (!blocked || object == UINT32_MAX) return;
    if (!castsShadow(scene_, object) || bruteHitOf(scene_, r, object) == kInf)
      fail(what, r, "named blocker " + std::to_string(object) + " does not block");
  }

  // Every answer exact; embree-native may decide a grazing ray the other way now and then.
  void expectClean(const std::string& context) const {
    const int allowed = tolerant_ ? std::max(2, rays_ / 1000) : 0;
    EXPECT_LE(failures_, allowed) << context << ": " << failures_ << " of " << rays_ << " answers differ"
                                  << first_;
    std::printf("[ figure   ] %-40s %6d answers %6d hits %3d differ\n", context.c_str(), rays_, hits_,
                failures_);
  }

 private:
  void fail(const char* what, const Ray& r, const std::string& detail) {
    if (failures_++ < 3) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "\n  %s: org (%.9g %.9g %.9g) dir (%.9g %.9g %.9g) t (%g, %g): ", what,
                    r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, r.tMin, r.tMax);
      first_ += buf + detail;
    }
  }

  const Scene& scene_;
  bool tolerant_;
  int rays_ = 0, hits_ = 0, failures_ = 0;
  std::string first_;
};

// ---- the checks -------------------------------------------------------------------------------

const Hit kUntouched{-1.0f, 424242u};

void singleRays(const Backend& b, const std::vector<Ray>& rays, Tally& tl) {
  for (const Ray& r : rays) {
    Hit h = kUntouched;
    const bool found = b.intersect(r, h);
    tl.hit("intersect", r, found, h, kUntouched);
    tl.occlusion("occluded", r, b.occluded(r));
    uint32_t object = 12345u;
    const bool blocked = b.occluder(r, object);
    tl.occluder("occluder", r, blocked, object);
  }
}

// intersectMany and occludedMany over consecutive batches of every size.
void batches(const Backend& b, const std::vector<Ray>& rays, const RayBatch& kind, Tally& tl) {
  size_t next = 0;
  for (int round = 0; round < 2; ++round)
    for (int n : kSizes) {
      if (next + size_t(n) > rays.size()) next = 0;
      const Ray* batch = rays.data() + next;
      next += size_t(n);
      std::vector<Hit> hits(size_t(n), kUntouched);
      bool found[256], blocked[256];
      b.intersectMany(batch, hits.data(), found, n, kind);
      for (int i = 0; i < n; ++i) tl.hit("intersectMany", batch[i], found[i], hits[i], kUntouched);
      if (kind.kind == RayBatch::Kind::PrimaryTile) continue;
      b.occludedMany(batch, blocked, n);
      for (int i = 0; i < n; ++i) tl.occlusion("occludedMany", batch[i], blocked[i]);
    }
}

// Shadow rays toward one point light from random points: coherent in direction, finite tMax.
std::vector<Ray> shadowRays(const Scene& s, int count, unsigned seed) {
  std::vector<Ray> rays = randomRays(s, count, seed, 0.0f);
  const vec3 light = s.lights.empty() ? s.camera.eye + vec3(0.0f, 50.0f, 0.0f) : s.lights[0].position;
  for (Ray& r : rays) {
    const vec3 d = light - r.org;
    const float len = glm::length(d);
    if (len == 0.0f) continue;
    r.dir = d / len;
    r.tMin = 1e-3f;
    r.tMax = len;
  }
  return rays;
}

// The camera's primary rays, in 16x16 tiles of a width x height image (multiples of 16).
struct CameraTiles {
  CameraFrame cam;
  int width, height;
  // The first n rays of the tile at (x0, y0), row by row.
  std::vector<Ray> tile(int x0, int y0, int n) const {
    std::vector<Ray> rays;
    for (int i = 0; i < n; ++i) rays.push_back(cam.primary(x0 + i % 16, y0 + i / 16));
    return rays;
  }
};

void primaryTiles(const Backend& b, const Scene& scene, Tally& tl) {
  const CameraTiles tiles{CameraFrame(scene.camera, 64, 48), 64, 48};
  const std::unique_ptr<FrameData> frame = b.beginFrame(tiles.cam.view());
  const RayBatch batch{RayBatch::Kind::PrimaryTile, frame.get()};
  for (int y0 = 0; y0 < tiles.height; y0 += 16)
    for (int x0 = 0; x0 < tiles.width; x0 += 16)
      for (int n : kSizes) {
        const std::vector<Ray> rays = tiles.tile(x0, y0, n);
        std::vector<Hit> hits(size_t(n), kUntouched);
        bool found[256];
        b.intersectMany(rays.data(), hits.data(), found, n, batch);
        for (int i = 0; i < n; ++i) tl.hit("primary tile", rays[i], found[i], hits[i], kUntouched);
      }
}

// One-pixel frames looking straight down each axis: the tile's ray is axis-parallel.
void axisTiles(const Backend& b, const Scene& scene, Tally& tl) {
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {1.0f, -1.0f}) {
      Camera c = scene.camera;
      vec3 d(0.0f);
      d[axis] = sign;
      c.target = c.eye + d;
      c.up = axis == 1 ? vec3(0.0f, 0.0f, 1.0f) : vec3(0.0f, 1.0f, 0.0f);
      const CameraFrame cam(c, 1, 1);
      const std::unique_ptr<FrameData> frame = b.beginFrame(cam.view());
      const Ray r = cam.primary(0, 0);
      Hit h = kUntouched;
      bool found = false;
      b.intersectMany(&r, &h, &found, 1, {RayBatch::Kind::PrimaryTile, frame.get()});
      tl.hit("axis tile", r, found, h, kUntouched);
    }
}

// Rays parallel to z along the faces of the first spheres' boxes (the slab test's 0 * inf case,
// tangent to the sphere), with both signs of zero in the other components.
std::vector<Ray> boxFaceRays(const Scene& s) {
  std::vector<Ray> rays;
  for (size_t i = 0; i < std::min<size_t>(s.spheres.size(), 40); ++i) {
    const vec3 c = s.spheres[i].center;
    const float r = s.spheres[i].radius;
    for (const vec3& off : {vec3(-r, 0, 0), vec3(r, 0, 0), vec3(0, -r, 0), vec3(0, r, 0), vec3(0)})
      for (float zero : {0.0f, -0.0f}) {
        Ray ray;
        ray.org = c + off - vec3(0.0f, 0.0f, 3.0f * r);
        ray.dir = vec3(zero, zero, 1.0f);
        rays.push_back(ray);
        ray.org = c + off;  // from inside (or on) the sphere
        rays.push_back(ray);
      }
  }
  return rays;
}

std::string paramName(const std::string& variant, const std::string& scene) { return variant + "_" + scene; }

}  // namespace

// ---- every variant x scene ----------------------------------------------------------------------

class Conformance : public ::testing::TestWithParam<std::tuple<size_t, std::string>> {
 protected:
  const Variant& variant() const { return allVariants()[std::get<0>(GetParam())]; }
  const Scene& scene() const { return sceneNamed(std::get<1>(GetParam())); }
  std::string context(const char* what) const {
    return variant().label + " " + std::get<1>(GetParam()) + " " + what;
  }
};

TEST_P(Conformance, SingleRays) {
  const auto b = makeVariant(variant(), scene());
  Tally tl(scene(), variant().tolerant);
  singleRays(*b, randomRays(scene(), 3000, 11), tl);
  singleRays(*b, shadowRays(scene(), 1000, 12), tl);
  tl.expectClean(context("single"));
}

TEST_P(Conformance, AxisParallelRays) {
  const auto b = makeVariant(variant(), scene());
  Tally tl(scene(), variant().tolerant);
  const std::vector<Ray> rays = randomRays(scene(), 2000, 13, 1.0f);
  singleRays(*b, rays, tl);
  // Exact tangents: decided by the formula, so only where it is intersectSphere.
  if (!variant().tolerant) singleRays(*b, boxFaceRays(scene()), tl);
  const std::unique_ptr<FrameData> frame = b->beginFrame(CameraFrame(scene().camera, 64, 48).view());
  batches(*b, rays, {RayBatch::Kind::Incoherent, frame.get()}, tl);
  axisTiles(*b, scene(), tl);
  tl.expectClean(context("axis-parallel"));
}

TEST_P(Conformance, BatchesOfEverySize) {
  const auto b = makeVariant(variant(), scene());
  Tally tl(scene(), variant().tolerant);
  const std::unique_ptr<FrameData> frame = b->beginFrame(CameraFrame(scene().camera, 64, 48).view());
  batches(*b, randomRays(scene(), 1200, 14), {RayBatch::Kind::Incoherent, frame.get()}, tl);
  batches(*b, shadowRays(scene(), 1200, 15), {RayBatch::Kind::Incoherent, frame.get()}, tl);
  // Rays from the eye (a primary tile's origin) in random directions, as a primary tile.
  std::vector<Ray> fromEye = randomRays(scene(), 1200, 16, 0.1f);
  for (Ray& r : fromEye) r.org = scene().camera.eye;
  batches(*b, fromEye, {RayBatch::Kind::PrimaryTile, frame.get()}, tl);
  tl.expectClean(context("batches"));
}

TEST_P(Conformance, CameraTiles) {
  const auto b = makeVariant(variant(), scene());
  Tally tl(scene(), variant().tolerant);
  primaryTiles(*b, scene(), tl);
  tl.expectClean(context("camera tiles"));
}

INSTANTIATE_TEST_SUITE_P(
    AllBackends, Conformance,
    ::testing::Combine(::testing::Range(size_t(0), allVariants().size()), ::testing::ValuesIn(sceneNames())),
    [](const auto& p) { return paramName(allVariants()[std::get<0>(p.param)].label, std::get<1>(p.param)); });

// ---- per-frame options: the thesis variants' primary tiles stay exact ---------------------------

class PerFrameConformance : public ::testing::TestWithParam<std::tuple<size_t, size_t, std::string>> {};

TEST_P(PerFrameConformance, CameraTilesMatchBruteForce) {
  const Variant v = thesisVariants()[std::get<0>(GetParam())];
  const auto& [option, sets] = perFrameOptions()[std::get<1>(GetParam())];
  const Scene& scene = sceneNamed(std::get<2>(GetParam()));
  const auto b = makeVariant(v, scene, sets);
  Tally tl(scene, false);
  primaryTiles(*b, scene, tl);
  axisTiles(*b, scene, tl);
  tl.expectClean(v.label + " " + option + " " + std::get<2>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(
    ThesisBackends, PerFrameConformance,
    ::testing::Combine(::testing::Range(size_t(0), thesisVariants().size()),
                       ::testing::Range(size_t(0), perFrameOptions().size()),
                       ::testing::ValuesIn(sceneNames())),
    [](const auto& p) {
      const std::string option = perFrameOptions()[std::get<1>(p.param)].first;
      return paramName(thesisVariants()[std::get<0>(p.param)].label + "_" + option, std::get<2>(p.param));
    });
