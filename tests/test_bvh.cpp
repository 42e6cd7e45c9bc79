// Every fast traversal path agrees with brute force (the thesis backend, every ray against every
// object): the hand-written BVH (single rays, primary tiles), Embree user geometry (single rays,
// 4/8/16 packets, coherent streams) and Embree SPHERE_POINT. Same closest object, |dt| tiny, same
// occlusion answers, on random rays over the thesis scenes and generated random-sphere scenes,
// plus partially filled packets, rays parallel to the axes, an empty scene and one sphere.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "backends/backend.h"
#include "backends/thesis/bvh.h"
#include "rays_support.h"
#include "scene/loader.h"

using namespace tt;
using tt::testing::randomRays;
using tt::testing::sceneBounds;
using tt::testing::Bounds;

namespace {

// A backend configuration under test.
struct Variant {
  std::string label;
  std::string backend;
  std::vector<std::pair<std::string, std::string>> settings;
  bool native = false;  // Embree's own sphere formula: t agrees to a looser (measured) bound
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"bvh", "thesis", {{"hierarchy.type", "bvh"}}},
      {"embree1", "embree", {{"embree.packet", "1"}}},
      {"embree4", "embree", {{"embree.packet", "4"}}},
      {"embree8", "embree", {{"embree.packet", "8"}}},
      {"embree16", "embree", {{"embree.packet", "16"}}},
      {"embreeStream", "embree", {{"embree.packet", "0"}}},
      {"embreeHigh", "embree", {{"embree.quality", "high"}, {"embree.flags", "compact,robust"}}},
      {"native1", "embree-native", {{"embree.packet", "1"}}, true},
      {"native16", "embree-native", {{"embree.packet", "16"}}, true},
  };
  return v;
}

std::unique_ptr<Backend> make(const Variant& v, const Scene& scene) {
  Config c;
  for (const auto& [k, val] : v.settings) c.set(k, val);
  return makeBackend(v.backend, scene, c);
}

// N random spheres in a cube plus a ground plane; every 7th sphere casts no shadow.
Scene randomScene(int n, unsigned seed, bool plane = true) {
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


struct Tally {
  int rays = 0, hits = 0, hitMismatch = 0, objectMismatch = 0, tMismatch = 0, occludedMismatch = 0;
  float maxRelDt = 0.0f;
};

float relDt(const Hit& a, const Hit& b) { return std::fabs(a.t - b.t) / std::max(1.0f, a.t); }

void compareHit(Tally& tl, bool ha, const Hit& a, bool hb, const Hit& b, float tol) {
  ++tl.rays;
  if (ha != hb) {
    ++tl.hitMismatch;
    return;
  }
  if (!ha) return;
  ++tl.hits;
  const float dt = relDt(a, b);
  tl.maxRelDt = std::max(tl.maxRelDt, dt);
  if (dt > tol) ++tl.tMismatch;
  if (a.object != b.object && dt > tol) ++tl.objectMismatch;  // a tie may pick either object
}

constexpr float kTol = 1e-5f;        // same formula (intersectSphere) everywhere
constexpr float kNativeTol = 1e-4f;  // Embree's own sphere code: a different formula

void expectAgree(const Tally& tl, const std::string& what, bool native) {
  // Embree's own formula may decide a grazing ray the other way: allow a handful in 100k.
  const int allowed = native ? tl.rays / 10000 : 0;
  EXPECT_LE(tl.hitMismatch, allowed) << what;
  EXPECT_LE(tl.objectMismatch, allowed) << what;
  EXPECT_LE(tl.tMismatch, allowed) << what;
  EXPECT_LE(tl.occludedMismatch, allowed) << what;
  std::printf("[ figure   ] %-40s %6d rays %6d hits, mismatches hit %d object %d t %d occluded %d, max |dt|/t %.2g\n",
              what.c_str(), tl.rays, tl.hits, tl.hitMismatch, tl.objectMismatch, tl.tMismatch,
              tl.occludedMismatch, double(tl.maxRelDt));
}

// Single rays: intersect() and occluded() against brute force.
void checkSingleRays(const Scene& scene, const std::string& name, int count, unsigned seed) {
  const auto base = makeBackend("thesis", scene, Config());
  const std::vector<Ray> rays = randomRays(scene, count, seed);
  std::vector<Hit> ref(rays.size());
  std::vector<char> refFound(rays.size()), refOcc(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    refFound[i] = base->intersect(rays[i], ref[i]);
    refOcc[i] = base->occluded(rays[i]);
  }
  for (const Variant& v : variants()) {
    if (v.label != "bvh" && v.label != "embree1" && v.label != "native1" && v.label != "embreeHigh")
      continue;  // the packet variants share the single-ray path
    const auto test = make(v, scene);
    Tally tl;
    for (size_t i = 0; i < rays.size(); ++i) {
      Hit b;
      const bool hb = test->intersect(rays[i], b);
      compareHit(tl, refFound[i], ref[i], hb, b, v.native ? kNativeTol : kTol);
      if (bool(refOcc[i]) != test->occluded(rays[i])) ++tl.occludedMismatch;
      uint32_t who = 0;
      if (bool(refOcc[i]) != test->occluder(rays[i], who)) ++tl.occludedMismatch;
    }
    expectAgree(tl, name + " single " + v.label, v.native);
  }
}

// Primary tiles: n rays sharing an origin, through intersectMany as a primary-tile batch.
void checkTiles(const Scene& scene, const std::string& name, const vec3& eye, int tiles,
                unsigned seed) {
  const auto base = makeBackend("thesis", scene, Config());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const Bounds bb = sceneBounds(scene);
  const vec3 centre = 0.5f * (bb.lo + bb.hi);
  const int sizes[] = {256, 255, 17, 16, 15, 9, 8, 7, 3, 1};
  for (const Variant& v : variants()) {
    if (v.label == "embree1" || v.label == "native1") continue;
    const auto test = make(v, scene);
    Tally tl;
    for (int k = 0; k < tiles; ++k) {
      const int n = sizes[k % std::size(sizes)];
      // A 16x16 patch of directions around a random view direction, like a camera tile.
      const vec3 fwd = glm::normalize(centre - eye + 0.4f * glm::length(bb.hi - bb.lo) * vec3(u(rng), u(rng), u(rng)));
      const vec3 right = glm::normalize(glm::cross(vec3(0.0f, 1.0f, 0.0f), fwd));
      const vec3 up = glm::cross(fwd, right);
      const float spread = 0.002f + 0.05f * (u(rng) + 1.0f);
      std::vector<Ray> rays(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) {
        const float sx = (float(i % 16) - 7.5f) * spread / 16.0f, sy = (float(i / 16) - 7.5f) * spread / 16.0f;
        rays[i].org = eye;
        rays[i].dir = glm::normalize(fwd + sx * right + sy * up);
        rays[i].tMin = 1.0f;
        rays[i].tMax = (k % 5 == 4) ? 0.5f * glm::length(bb.hi - bb.lo) : kInf;
      }
      std::vector<Hit> hits(static_cast<size_t>(n));
      bool found[256];
      test->intersectMany(rays.data(), hits.data(), found, n, {RayBatch::Kind::PrimaryTile, nullptr});
      for (int i = 0; i < n; ++i) {
        Hit a;
        const bool ha = base->intersect(rays[i], a);
        compareHit(tl, ha, a, found[i], hits[i], v.native ? kNativeTol : kTol);
      }
    }
    expectAgree(tl, name + " tiles " + v.label, v.native);
  }
}

Scene loadThesisScene(const std::string& file) {
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + file);
}

}  // namespace

class ThesisScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(ThesisScenes, SingleRaysAgreeWithBruteForce) {
  const Scene scene = loadThesisScene(GetParam());
  checkSingleRays(scene, GetParam(), 100000, 4321);
}

TEST_P(ThesisScenes, PrimaryTilesAgreeWithBruteForce) {
  const Scene scene = loadThesisScene(GetParam());
  checkTiles(scene, GetParam(), scene.camera.eye, 400, 99);
}

INSTANTIATE_TEST_SUITE_P(Bvh, ThesisScenes,
                         ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml",
                                           "thesis_example.xml"),
                         [](const auto& p) {
                           std::string n = p.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

class RandomScenes : public ::testing::TestWithParam<int> {};

TEST_P(RandomScenes, SingleRaysAgreeWithBruteForce) {
  const Scene scene = randomScene(GetParam(), 7u + unsigned(GetParam()));
  checkSingleRays(scene, "random" + std::to_string(GetParam()), GetParam() > 5000 ? 20000 : 100000, 77);
}

TEST_P(RandomScenes, PrimaryTilesAgreeWithBruteForce) {
  const Scene scene = randomScene(GetParam(), 7u + unsigned(GetParam()));
  checkTiles(scene, "random" + std::to_string(GetParam()), scene.camera.eye, 200, 5);
  // From inside the cloud of spheres too.
  checkTiles(scene, "random" + std::to_string(GetParam()) + " inside", vec3(0.0f, 0.0f, 0.0f), 200, 6);
}

INSTANTIATE_TEST_SUITE_P(Bvh, RandomScenes, ::testing::Values(2, 5, 100, 1000, 20000));

TEST(Bvh, EmptySceneAndPlanesOnly) {
  Scene empty;
  Scene planes = randomScene(0, 1, true);
  for (const Scene* s : {&empty, &planes})
    for (const Variant& v : variants()) {
      const auto b = make(v, *s);
      Ray r;
      r.dir = vec3(0.0f, -1.0f, 0.0f);
      Hit h;
      EXPECT_EQ(b->intersect(r, h), !s->planes.empty()) << v.label;
      EXPECT_EQ(b->occluded(r), !s->planes.empty()) << v.label;
      Ray tile[3] = {r, r, r};
      Hit hits[3];
      bool found[3] = {true, true, true};
      b->intersectMany(tile, hits, found, 3, {RayBatch::Kind::PrimaryTile, nullptr});
      for (bool f : found) EXPECT_EQ(f, !s->planes.empty()) << v.label;
    }
}

TEST(Bvh, OneSphere) {
  Scene s;
  s.materials.push_back(Material{});
  Sphere sp;
  sp.center = vec3(1.0f, 2.0f, 10.0f);
  sp.radius = 2.0f;
  s.spheres.push_back(sp);
  checkSingleRays(s, "one sphere", 20000, 3);
  for (const Variant& v : variants()) {
    const auto b = make(v, s);
    Ray r;
    r.org = vec3(1.0f, 2.0f, 0.0f);
    r.dir = vec3(0.0f, 0.0f, 1.0f);  // axis-parallel, through the centre
    Hit h;
    ASSERT_TRUE(b->intersect(r, h)) << v.label;
    EXPECT_NEAR(h.t, 8.0f, 1e-5f) << v.label;
    EXPECT_EQ(h.object, 0u) << v.label;
    r.org = vec3(1.0f, 2.0f, 10.0f);  // from the centre: the far side
    ASSERT_TRUE(b->intersect(r, h)) << v.label;
    EXPECT_NEAR(h.t, 2.0f, 1e-5f) << v.label;
    // Origin exactly on the sphere's box planes with zero direction components (0 * inf).
    r.org = vec3(-1.0f, 2.0f, 0.0f);  // x on the box's low x plane, tangent to the sphere
    r.dir = vec3(0.0f, 0.0f, 1.0f);
    const auto base = makeBackend("thesis", s, Config());
    Hit hb;
    EXPECT_EQ(base->intersect(r, hb), b->intersect(r, h)) << v.label;
    r.org = vec3(0.0f, 2.0f, 0.0f);
    r.dir = vec3(-0.0f, 0.0f, 1.0f);
    ASSERT_TRUE(b->intersect(r, h)) << v.label;
    EXPECT_EQ(h.object, 0u);
  }
}

TEST(Bvh, NonCastingSpheresDoNotOccludeAndShadowRaysStopEarly) {
  Scene s = randomScene(2000, 11, false);
  for (Sphere& sp : s.spheres) sp.castShadow = false;
  s.spheres[100].castShadow = true;
  Config c;
  c.set("hierarchy.type", "bvh");
  const auto b = makeBackend("thesis", s, c);
  Ray r;
  r.org = s.spheres[100].center - vec3(0.0f, 0.0f, 50.0f);
  r.dir = vec3(0.0f, 0.0f, 1.0f);
  uint32_t who = 0;
  EXPECT_TRUE(b->occluder(r, who));
  EXPECT_EQ(who, 100u);
  TraceCounters tc;
  r.org = s.spheres[100].center + vec3(0.0f, 0.0f, 10.0f);  // moving away from the caster
  r.tMax = 5.0f;
  b->occluded(r, &tc);
  EXPECT_LT(tc.objectTests, 100u) << "the BVH should test few spheres for a short shadow ray";
}

TEST(Bvh, BuildStatsAreReported) {
  const Scene s = randomScene(100000, 5, true);
  Config c;
  c.set("hierarchy.type", "bvh");
  const auto t0 = std::chrono::steady_clock::now();
  const auto b = makeBackend("thesis", s, c);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const BvhStats* st = bvhStatsOf(*b);
  ASSERT_NE(st, nullptr);
  EXPECT_GT(st->nodes, 100000u / 4 / 4);
  EXPECT_GT(st->bytes, 0u);
  EXPECT_LE(st->buildSeconds, secs);
  std::printf("[ figure   ] bvh over 100k spheres: build %.1f ms, %zu nodes, %zu leaves, depth %d, %.1f MB\n",
              st->buildSeconds * 1e3, st->nodes, st->leaves, st->depth, double(st->bytes) / 1e6);
  EXPECT_EQ(bvhStatsOf(*makeBackend("thesis", s, Config())), nullptr);
}
