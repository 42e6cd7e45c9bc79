// Tile shading in SoA lanes (shading.batch, render/shading.h): the same image, bit for bit, and
// the same ray counters as shading each pixel of the tile batches singly, for every backend, on
// the thesis scenes, a point light among spheres (attenuation, range), a scene with a dark light
// and objects that receive no shadow, a random field, the stress scenes (a precise sphere) under
// every offset method; and the switch really turns the lane
// path on (and off where a batch it needs is off).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "backends/backend.h"
#include "compare/bench.h"
#include "conformance_support.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "render/tracer.h"
#include "render_support.h"
#include "scene/loader.h"

using namespace tt;

namespace {

void expectSame(const Scene& scene, const std::string& what, const std::vector<std::string>& sets) {
  tt::testing::expectSameRender(scene, what, sets, {"shading.batch=0"}, {"shading.batch=1"});
}

const std::vector<std::vector<std::string>> kBackends = tt::testing::allSetStrings();

using tt::testing::join;

Scene load(const char* name) {
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
}

std::vector<std::string> small(std::vector<std::string> sets) {
  sets.push_back("resolution.width=160");
  sets.push_back("resolution.height=120");
  return sets;
}

// Whether a tracer of this pipeline's frame shades its tiles in lanes.
bool lanesOn(const Pipeline& p) {
  const LightReach reach(p.scene());
  const std::unique_ptr<FrameData> frame =
      p.backend().beginFrame(CameraFrame(p.scene().camera, 16, 16).view());
  const FrameShared shared{p.scene(), p.backend(), *frame, p.settings(), reach};
  Tracer tracer(shared);
  return tracer.tileBatch().lanes;
}

}  // namespace

TEST(ShadingBatch, SameImageOnThesisScenesAndALightAmongSpheres) {
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml", "light_among.xml"}) {
    const Scene scene = load(name);
    for (const auto& backend : kBackends) {
      const std::string at = std::string(name) + " " + join(backend);
      expectSame(scene, at, small(backend));
      std::vector<std::string> fast = small(backend);  // the fast preset's switches
      fast.push_back("light.rangechecking=1");
      fast.push_back("camera.steps=1");
      expectSame(scene, at + " rangechecking", fast);
      for (const char* s : {"reflection.shadowbatch=1", "reflection.depth=3", "reflection.depth=0",
                            "reflection.distance=20", "shadow.use=0"}) {
        std::vector<std::string> v = fast;
        v.push_back(s);
        expectSame(scene, at + " " + s, v);
      }
    }
  }
}

// The lanes' surface points (loadShadePoints): a precise sphere (stress_floor's floor, tested in
// double) among lane points, the naive sphere formula, and the offsets the lanes leave to
// surfacePointInto (ulp, epsilon, none), on spheres and planes at the float tests' edges.
TEST(ShadingBatch, SameImageWithPreciseSpheresAndEveryOffset) {
  for (const char* name : {"stress_floor.xml", "stress_grazing.xml", "stress_touching.xml",
                           "stress_inside.xml", "scene2.xml"}) {
    const Scene scene = load(name);
    for (const auto& backend : kBackends) {
      const std::string at = std::string(name) + " " + join(backend);
      for (const char* s : {"offset.method=pbrt", "offset.method=ulp", "offset.method=epsilon",
                            "offset.method=none", "intersect.method=naive"}) {
        std::vector<std::string> v = small(backend);
        v.push_back(s);
        v.push_back("reflection.depth=2");
        expectSame(scene, at + " " + s, v);
      }
    }
  }
}

TEST(ShadingBatch, SameImageWithADarkLightAndObjectsThatReceiveNoShadow) {
  Scene scene = load("scene3.xml");
  Light dark = scene.lights[0];  // zero diffuse and specular: the analysis skips its shadow rays
  dark.diffuse = dark.specular = Color(0.0f);
  dark.position = vec3(40.0f, 60.0f, -40.0f);
  dark.positionExact = dvec3(40.0, 60.0, -40.0);
  scene.lights.push_back(dark);
  for (size_t i = 0; i < scene.spheres.size(); i += 3) scene.spheres[i].receiveShadow = false;
  for (Plane& p : scene.planes) p.receiveShadow = false;
  for (const auto& backend : kBackends) {
    expectSame(scene, "dark light " + join(backend), small(backend));
    std::vector<std::string> v = small(backend);
    v.push_back("light.rangechecking=1");
    v.push_back("reflection.shadowbatch=1");
    expectSame(scene, "dark light rangechecking " + join(backend), v);
  }
}

TEST(ShadingBatch, SameImageAndCountWhereColoursOverflow) {
  Scene scene = load("scene3.xml");  // lights so bright that two of them sum past FLT_MAX
  for (Light& l : scene.lights) l.diffuse = Color(3e38f), l.range = 1e30f;
  for (Material& m : scene.materials) m.diffuse = Color(1.0f);
  for (const auto& backend : kBackends) {
    expectSame(scene, "overflow " + join(backend), small(backend));
    RenderStats st;
    tt::testing::renderWith(scene, small(backend), st);
    EXPECT_GT(st.nonFinite, 0u) << join(backend);  // the case is really there
  }
}

TEST(ShadingBatch, SameImageOnARandomField) {
  const Scene scene = bench::makeRandomScene(2000, 4, 11);
  for (const auto& backend : kBackends) {
    if (backend.size() > 1 && backend[1] == "hierarchy.type=octree") continue;  // slow here
    expectSame(scene, "random " + join(backend), small(backend));
  }
}

TEST(ShadingBatch, TheSwitchTurnsTheLanePathOnWhereItsBatchesAreOn) {
  const Scene scene = load("scene3.xml");
  const auto with = [&](const std::vector<std::string>& sets) {
    Config c;
    for (const std::string& s : sets) {
      const auto kv = util::splitKeyValue(s);
      c.set(kv->key, kv->value);
    }
    return lanesOn(Pipeline(scene, c));
  };
  EXPECT_TRUE(with({}));
  EXPECT_TRUE(with({"shadow.use=0"}));
  EXPECT_TRUE(with({"reflection.depth=0", "reflection.batch=0"}));
  EXPECT_FALSE(with({"shading.batch=0"}));
  EXPECT_FALSE(with({"shadow.caching=1"}));
  EXPECT_FALSE(with({"shadow.skipnext=1"}));
  EXPECT_FALSE(with({"shadow.batch=0"}));
  EXPECT_FALSE(with({"reflection.batch=0"}));
  EXPECT_FALSE(with({"shading.use=0"}));
}
