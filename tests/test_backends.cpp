// Backend agreement: on 100k random rays per scene, every backend finds the same closest object
// at the same distance as the hand-written baseline, and the same occlusion answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "backends/backend.h"
#include "scene/loader.h"

using namespace tt;

namespace {

struct Bounds {
  vec3 lo{kInf}, hi{-kInf};
};

Bounds sceneBounds(const Scene& s) {
  Bounds b;
  for (const Sphere& sp : s.spheres) {
    b.lo = glm::min(b.lo, sp.center - sp.radius);
    b.hi = glm::max(b.hi, sp.center + sp.radius);
  }
  b.lo = glm::min(b.lo, s.camera.eye);
  b.hi = glm::max(b.hi, s.camera.eye);
  return b;
}

std::vector<Ray> randomRays(const Scene& s, int count, unsigned seed) {
  std::mt19937 rng(seed);
  const Bounds b = sceneBounds(s);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<Ray> rays(count);
  for (Ray& r : rays) {
    const vec3 t(u01(rng), u01(rng), u01(rng));
    r.org = b.lo + t * (b.hi - b.lo);
    // Half the rays aim at a random sphere so most of them hit something.
    vec3 d(gauss(rng), gauss(rng), gauss(rng));
    if (u01(rng) < 0.5f && !s.spheres.empty())
      d = s.spheres[rng() % s.spheres.size()].center - r.org + 0.5f * d;
    r.dir = glm::normalize(d);
    r.tMin = 0.0f;
    r.tMax = u01(rng) < 0.2f ? 50.0f + 400.0f * u01(rng) : kInf;
  }
  return rays;
}

void expectAgreement(const std::string& sceneFile, const std::string& other) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + sceneFile);
  const Config config;
  const auto base = makeBackend("thesis", scene, config);
  const auto test = makeBackend(other, scene, config);
  const std::vector<Ray> rays = randomRays(scene, 100000, 1234);
  int hits = 0, objectMismatch = 0, tMismatch = 0, occludedMismatch = 0;
  for (const Ray& r : rays) {
    Hit a, b;
    const bool ha = base->intersect(r, a), hb = test->intersect(r, b);
    if (ha != hb) {
      ++objectMismatch;
      continue;
    }
    if (!ha) continue;
    ++hits;
    const bool closeT = std::fabs(a.t - b.t) <= 1e-5f * std::max(1.0f, a.t);
    if (a.object != b.object && !closeT) ++objectMismatch;  // a tie may pick either object
    if (!closeT) ++tMismatch;
    if (base->occluded(r) != test->occluded(r)) ++occludedMismatch;
  }
  EXPECT_GT(hits, 30000) << "the ray set should hit often";
  EXPECT_EQ(objectMismatch, 0) << sceneFile << ": " << other;
  EXPECT_EQ(tMismatch, 0) << sceneFile << ": " << other;
  EXPECT_EQ(occludedMismatch, 0) << sceneFile << ": " << other;
  std::printf("[ figure   ] %s %s vs thesis: %d hits of %zu rays agree\n", sceneFile.c_str(),
              other.c_str(), hits, rays.size());
}

}  // namespace

class BackendAgreement : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(BackendAgreement, SameClosestHitAndOcclusionOnRandomRays) {
  expectAgreement(std::get<0>(GetParam()), std::get<1>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(
    ThesisScenes, BackendAgreement,
    ::testing::Combine(::testing::Values("scene1.xml", "scene2.xml", "scene3.xml",
                                         "thesis_example.xml"),
                       ::testing::Values("embree")),
    [](const auto& p) {
      std::string n = std::get<0>(p.param) + "_" + std::get<1>(p.param);
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(Backends, UnknownNameIsAnError) {
  Scene s;
  EXPECT_THROW(makeBackend("optix", s, Config()), std::exception);
}

TEST(Backends, EmptySceneHitsNothing) {
  Scene s;
  for (const std::string& name : backendNames()) {
    const auto b = makeBackend(name, s, Config());
    Hit h;
    Ray r;
    EXPECT_FALSE(b->intersect(r, h)) << name;
    EXPECT_FALSE(b->occluded(r)) << name;
  }
}

TEST(Backends, NonCastingObjectsDoNotOcclude) {
  Scene s;
  s.materials.push_back(Material{});
  Sphere sp;
  sp.center = vec3(0, 0, 5);
  sp.castShadow = false;
  s.spheres.push_back(sp);
  for (const std::string& name : backendNames()) {
    const auto b = makeBackend(name, s, Config());
    Ray r;
    Hit h;
    EXPECT_TRUE(b->intersect(r, h)) << name;  // still seen
    EXPECT_FALSE(b->occluded(r)) << name;     // but casts no shadow
  }
}
