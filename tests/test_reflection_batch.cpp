// Batched reflection rays (reflection.batch, Backend::intersectMany): the same image, bit for
// bit, and the same ray counters as tracing each primary point's reflection ray singly, for every
// backend, with and without batched shadow rays, on the thesis scenes and a random field.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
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


void expectSame(const Scene& scene, const std::string& what, const std::vector<std::string>& sets) {
  tt::testing::expectSameRender(scene, what, sets, {"reflection.batch=0"}, {"reflection.batch=1"});
}

const std::vector<std::vector<std::string>> kBackends = tt::testing::allSetStrings();  // every backend x structure

using tt::testing::join;

}  // namespace

TEST(ReflectionBatch, SameImageAsSingleReflectionRaysOnThesisScenes) {
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml"}) {
    const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    for (const auto& backend : kBackends) {
      expectSame(scene, std::string(name) + " " + join(backend), backend);
      std::vector<std::string> lossless = backend;  // every lossless switch, smaller frame
      for (const char* s : {"light.rangechecking=1", "camera.steps=1", "resolution.width=160",
                            "resolution.height=120"})
        lossless.push_back(s);
      expectSame(scene, std::string(name) + " lossless " + join(backend), lossless);
      std::vector<std::string> single = lossless;  // reflections batched, shadows not
      single.push_back("shadow.batch=0");
      expectSame(scene, std::string(name) + " shadow.batch=0 " + join(backend), single);
      std::vector<std::string> reflected = lossless;  // the reflected points' shadows batched
      reflected.push_back("reflection.shadowbatch=1");
      expectSame(scene, std::string(name) + " reflection.shadowbatch=1 " + join(backend), reflected);
      for (const char* rsb : {"reflection.shadowbatch=0", "reflection.shadowbatch=1"}) {
        std::vector<std::string> deep = lossless;  // depth 3: batched depth 1, then single rays
        deep.push_back("reflection.depth=3");
        deep.push_back(rsb);
        expectSame(scene, std::string(name) + " lossless depth 3 " + rsb + " " + join(backend), deep);
      }
    }
  }
}

TEST(ReflectionBatch, DepthDistanceCachingAndNoShadows) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  for (const auto& backend : kBackends) {
    auto with = [&](const char* s) {
      std::vector<std::string> v = backend;
      v.push_back("resolution.width=160");
      v.push_back("resolution.height=120");
      v.push_back(s);
      return v;
    };
    expectSame(scene, "depth 3 " + join(backend), with("reflection.depth=3"));
    expectSame(scene, "distance " + join(backend), with("reflection.distance=20"));
    std::vector<std::string> caching = with("shadow.caching=1");
    caching.push_back("threads.value=1");  // the per-thread cache's counters depend on scheduling
    expectSame(scene, "caching " + join(backend), caching);
    expectSame(scene, "no shadows " + join(backend), with("shadow.use=0"));
    expectSame(scene, "skipnext " + join(backend), with("shadow.skipnext=1"));
  }
}

TEST(ReflectionBatch, SameImageOnARandomField) {
  const Scene scene = makeRandomScene(3000, 3, 7);
  for (const auto& backend : kBackends) {
    if (backend.size() > 1 && backend[1] == "hierarchy.type=octree") continue;  // slow at 3000 spheres
    std::vector<std::string> sets = backend;
    sets.push_back("resolution.width=200");
    sets.push_back("resolution.height=150");
    expectSame(scene, "random " + join(backend), sets);
  }
}
