// Backend agreement: on 100k random rays per scene, every backend finds the same closest object
// at the same distance as the hand-written baseline, and the same occlusion answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "backends/backend.h"
#include "rays_support.h"
#include "scene/loader.h"

using namespace tt;

namespace {

using tt::testing::randomRays;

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
