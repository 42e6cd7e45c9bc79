// Batched shadow rays (shadow.batch, Backend::occludedMany): the same image, bit for bit, and the
// same shadow counters as tracing the shadow rays one at a time, for every backend and packet
// width, on the thesis scenes and a random field with shadow-less objects.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "backends/backend.h"
#include "render/analysis.h"
#include "render/bench.h"
#include "render/renderer.h"
#include "scene/loader.h"

using namespace tt;

namespace {

Image renderWith(const Scene& scene, const std::vector<std::string>& sets, RenderStats& st) {
  Config config;
  for (const std::string& kv : sets) {
    const size_t eq = kv.find('=');
    config.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  RenderSettings settings = renderSettings(config);
  analyseScene(scene, config, settings);
  auto backend = makeBackend(config.str("backend.name"), scene, config);
  return render(scene, *backend, settings, &st);
}

void expectSame(const Scene& scene, const std::string& what, std::vector<std::string> sets) {
  RenderStats one, many;
  sets.push_back("shadow.batch=0");
  const Image a = renderWith(scene, sets, one);
  sets.back() = "shadow.batch=1";
  const Image b = renderWith(scene, sets, many);
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  size_t differ = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) differ += a.pixels()[i] != b.pixels()[i];
  EXPECT_EQ(differ, 0u) << what << ": pixels not bit-identical";
  EXPECT_EQ(one.shadowRays, many.shadowRays) << what;
  EXPECT_EQ(one.shadowBlocked, many.shadowBlocked) << what;
  EXPECT_EQ(one.reflectionRays, many.reflectionRays) << what;
  EXPECT_GT(one.shadowRays, 0u) << what;
}

const std::vector<std::vector<std::string>> kBackends = {
    {"backend.name=thesis"},
    {"backend.name=thesis", "hierarchy.type=bvh"},
    {"backend.name=thesis", "hierarchy.type=octree"},
    {"backend.name=embree"},
    {"backend.name=embree", "embree.shadowpacket=0"},
    {"backend.name=embree", "embree.shadowpacket=1"},
    {"backend.name=embree", "embree.shadowpacket=4"},
    {"backend.name=embree", "embree.shadowpacket=8"},
    {"backend.name=embree-native"},
    {"backend.name=embree-native", "embree.shadowpacket=0"},
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& e : v) s += (s.empty() ? "" : " ") + e;
  return s;
}

}  // namespace

TEST(ShadowBatch, SameImageAsSingleShadowRaysOnThesisScenes) {
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml"}) {
    const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    for (const auto& backend : kBackends) {
      expectSame(scene, std::string(name) + " " + join(backend), backend);
      std::vector<std::string> ranged = backend;  // range checking and light reach on
      ranged.push_back("light.rangechecking=1");
      ranged.push_back("resolution.width=160");
      ranged.push_back("resolution.height=120");
      expectSame(scene, std::string(name) + " ranged " + join(backend), ranged);
    }
  }
}

TEST(ShadowBatch, SameImageOnARandomFieldWithShadowlessObjects) {
  Scene scene = bench::makeRandomScene(3000, 3, 7);
  for (size_t i = 0; i < scene.spheres.size(); i += 5) scene.spheres[i].castShadow = false;
  for (size_t i = 2; i < scene.spheres.size(); i += 7) scene.spheres[i].receiveShadow = false;
  for (const auto& backend : kBackends) {
    if (backend.size() > 1 && backend[1] == "hierarchy.type=octree") continue;
    std::vector<std::string> sets = backend;
    sets.push_back("resolution.width=200");
    sets.push_back("resolution.height=150");
    expectSame(scene, "random " + join(backend), sets);
  }
}

TEST(ShadowBatch, CachingAndSkipPixelsKeepTheSingleRayPath) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  expectSame(scene, "caching", {"hierarchy.type=bvh", "shadow.caching=1"});
  expectSame(scene, "skipnext", {"hierarchy.type=bvh", "shadow.skipnext=1"});
}
