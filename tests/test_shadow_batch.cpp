// Batched shadow rays (shadow.batch, Backend::occludedMany): the same image, bit for bit, and the
// same shadow counters as tracing the shadow rays one at a time, for every backend and packet
// width, on the thesis scenes and a random field with shadow-less objects.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "backends/table.h"
#include "conformance_support.h"
#include "render/analysis.h"
#include "render/renderer.h"
#include "render_support.h"
#include "scene/loader.h"
#include "scene/random_scene.h"

using namespace tt;

namespace {

using tt::testing::renderWith;

// Renders with `off` then `on` appended to sets and expects the same pixels and counters.
void expectSameOnOff(const Scene& scene, const std::string& what, const std::vector<std::string>& sets,
                     const std::vector<std::string>& off, const std::vector<std::string>& on) {
  tt::testing::expectSameRender(scene, what, sets, off, on);
  RenderStats st;
  std::vector<std::string> a0 = sets;
  a0.insert(a0.end(), off.begin(), off.end());
  renderWith(scene, a0, st);
  EXPECT_GT(st.shadowRays, 0u) << what;
}

void expectSame(const Scene& scene, const std::string& what, std::vector<std::string> sets) {
  expectSameOnOff(scene, what, std::move(sets), {"shadow.batch=0"}, {"shadow.batch=1"});
}

const std::vector<std::vector<std::string>> kBackends = tt::testing::allSetStrings();  // every backend x structure

using tt::testing::join;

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
  Scene scene = makeRandomScene(3000, 3, 7);
  for (size_t i = 0; i < scene.spheres.size(); i += 5) scene.spheres[i].castShadow = false;
  for (size_t i = 2; i < scene.spheres.size(); i += 7) scene.spheres[i].receiveShadow = false;
  for (const auto& backend : kBackends) {
    if (backend.size() > 1 && backend[1] == "hierarchy.type=octree") continue;  // slow at 3000 spheres
    std::vector<std::string> sets = backend;
    sets.push_back("resolution.width=200");
    sets.push_back("resolution.height=150");
    expectSame(scene, "random " + join(backend), sets);
  }
}

TEST(ShadowBatch, CachingAndSkipPixelsKeepTheSingleRayPath) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  expectSame(scene, "caching", {"hierarchy.type=bvh", "shadow.caching=1", "threads.value=1"});
  expectSame(scene, "skipnext", {"hierarchy.type=bvh", "shadow.skipnext=1"});
}

// The reflected points' shadow batch (reflection.shadowbatch=1, with both batches on):
// against every batch off, against only that batch off, and shadow.batch on/off with the
// reflection batch on, for every backend, scenes 1-3, reflection depth 1 and 3, range checking.
TEST(ShadowBatch, ReflectedPointsShadowBatchSameImage) {
  const std::vector<std::string> allOff = {"shadow.batch=0", "reflection.batch=0"};
  const std::vector<std::string> allOn = {"shadow.batch=1", "reflection.batch=1",
                                          "reflection.shadowbatch=1"};
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml"}) {
    const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    for (const auto& backend : kBackends) {
      for (const char* depth : {"reflection.depth=1", "reflection.depth=3"}) {
        for (const char* ranged : {"light.rangechecking=0", "light.rangechecking=1"}) {
          std::vector<std::string> sets = backend;
          for (const char* s : {depth, ranged, "resolution.width=160", "resolution.height=120"})
            sets.push_back(s);
          const std::string what = std::string(name) + " " + depth + " " + ranged + " " + join(backend);
          expectSameOnOff(scene, what + " all", sets, allOff, allOn);
          expectSameOnOff(scene, what + " reflected", sets, {"reflection.shadowbatch=0"},
                          {"reflection.shadowbatch=1"});
          std::vector<std::string> reflected = sets;  // shadow.batch on/off, new path on
          reflected.push_back("reflection.shadowbatch=1");
          expectSame(scene, what, reflected);
        }
      }
    }
  }
}

TEST(ShadowBatch, ReflectedPointsCachingAndSkipPixelsFallBack) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  const std::vector<std::string> allOff = {"shadow.batch=0", "reflection.batch=0"};
  const std::vector<std::string> allOn = {"shadow.batch=1", "reflection.batch=1",
                                          "reflection.shadowbatch=1"};
  for (const auto& backend : kBackends) {
    for (const char* fallback : {"shadow.caching=1", "shadow.skipnext=1"}) {
      for (const char* depth : {"reflection.depth=1", "reflection.depth=3"}) {
        std::vector<std::string> sets = backend;
        // One render thread: the shadow cache is per thread, so its counters depend on which
        // thread traces which tile.
        for (const char* s : {fallback, depth, "resolution.width=160", "resolution.height=120",
                              "threads.value=1"})
          sets.push_back(s);
        const std::string what = std::string(fallback) + " " + depth + " " + join(backend);
        expectSameOnOff(scene, what, sets, allOff, allOn);
        expectSameOnOff(scene, what + " reflected", sets, {"reflection.shadowbatch=0"},
                        {"reflection.shadowbatch=1"});
      }
    }
  }
}
