// Every thesis optimization against the baseline image: lossless switches give the same image
// on all three thesis scenes; lossy ones stay under a stated error bound; counters match hand
// counts on small scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "backends/table.h"
#include "render/analysis.h"
#include "render/renderer.h"
#include "conformance_support.h"
#include "render_support.h"
#include "scene/loader.h"

using namespace tt;

namespace {

Scene thesisScene(const std::string& name) {
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
}

// The analysis off unless a test switches it on, so each switch is measured alone.
Image renderSet(const Scene& scene, const std::vector<std::string>& sets, RenderStats* st = nullptr,
                int threads = 0) {
  std::vector<std::string> all = {"analysis.use=0", "threads.value=" + std::to_string(threads)};
  all.insert(all.end(), sets.begin(), sets.end());
  RenderStats local;
  return tt::testing::renderWith(scene, all, st ? *st : local);
}

struct Error {
  double mean = 0.0, psnr = INFINITY;
  int over = 0;  // pixels with a channel off by more than 1/255
};

Error imageError(const Image& a, const Image& b) {
  Error e;
  double sq = 0.0;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const Color d = glm::abs(glm::clamp(a.pixels()[i], 0.0f, 1.0f) - glm::clamp(b.pixels()[i], 0.0f, 1.0f));
    e.mean += (d.r + d.g + d.b) / 3.0;
    sq += (d.r * d.r + d.g * d.g + d.b * d.b) / 3.0;
    e.over += std::max(d.r, std::max(d.g, d.b)) > 1.0f / 255.0f;
  }
  e.mean /= double(a.pixels().size());
  sq /= double(a.pixels().size());
  if (sq > 0.0) e.psnr = 10.0 * std::log10(1.0 / sq);
  return e;
}

const char* kScenes[] = {"scene1.xml", "scene2.xml", "scene3.xml"};

}  // namespace

// name, switches
using Switch = std::pair<std::string, std::vector<std::string>>;

class Lossless : public ::testing::TestWithParam<Switch> {};

TEST_P(Lossless, SameImageAsTheBaselineOnEveryThesisScene) {
  for (const char* name : kScenes) {
    const Scene scene = thesisScene(name);
    const Image base = renderSet(scene, {});
    const Image opt = renderSet(scene, GetParam().second);
    const Error e = imageError(base, opt);
    EXPECT_EQ(e.over, 0) << name << " with " << GetParam().first;
    // Bit-exact, except camera steps: ray directions may round an ulp apart, which moves a few
    // colours by float ulps (measured: <= 5e-7 on <= 0.05% of pixels), never a PNG level.
    const bool ulpDrift = GetParam().first == "camerasteps" || GetParam().first == "alllossless";
    size_t differ = 0;
    float maxDiff = 0.0f;
    for (size_t i = 0; i < base.pixels().size(); ++i) {
      const Color d = glm::abs(base.pixels()[i] - opt.pixels()[i]);
      maxDiff = std::max(maxDiff, std::max(d.r, std::max(d.g, d.b)));
      differ += base.pixels()[i] != opt.pixels()[i];
    }
    if (ulpDrift) {
      EXPECT_LE(maxDiff, 1e-5f) << name;
      EXPECT_LE(differ, base.pixels().size() / 1000) << name;
    } else {
      EXPECT_EQ(differ, 0u) << name << " with " << GetParam().first << ": pixels not bit-exact";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Switches, Lossless,
    ::testing::Values(
        Switch{"precompute", {"primary.precompute=1"}}, Switch{"camerasteps", {"camera.steps=1"}},
        Switch{"rangechecking", {"light.rangechecking=1"}},
        Switch{"shadowcache", {"shadow.caching=1"}},
        Switch{"shadowlru4", {"shadow.caching=1", "shadow.cachesize=4"}},
        Switch{"frustum", {"viewfrustumculling.use=1"}},
        Switch{"frustumnocone", {"viewfrustumculling.use=1", "viewfrustumculling.cone=0"}},
        Switch{"extents", {"projectionextents.value=1"}},
        Switch{"extentssorted", {"projectionextents.value=1", "projectionextents.sorted=1"}},
        Switch{"analysis", {"analysis.use=1"}},
        Switch{"alllossless",
               {"primary.precompute=1", "camera.steps=1", "light.rangechecking=1", "shadow.caching=1",
                "viewfrustumculling.use=1", "projectionextents.value=1", "projectionextents.sorted=1",
                "analysis.use=1"}},
        Switch{"embreecache", {"backend.name=embree", "shadow.caching=1", "light.rangechecking=1"}},
        // The per-frame primary-ray structures serve every hand-written hierarchy.
        Switch{"bvhfrustum", {"hierarchy.type=bvh", "viewfrustumculling.use=1"}},
        Switch{"bvhextentssorted", {"hierarchy.type=bvh", "projectionextents.value=1", "projectionextents.sorted=1"}},
        Switch{"octreeprecompute", {"hierarchy.type=octree", "primary.precompute=1"}},
        Switch{"aabbextents", {"hierarchy.type=aabb", "projectionextents.value=1", "viewfrustumculling.use=1"}},
        Switch{"scenefrustum", {"hierarchy.type=scene", "viewfrustumculling.use=1", "primary.precompute=1"}}),
    [](const auto& p) { return p.param.first; });

// Lossy switches: error against the lossless image measured on all three scenes. Bounds are
// set a little above what was measured (PSNR 35-42 dB, 1-20% of pixels changed).
struct LossyCase {
  std::string name;
  std::vector<std::string> sets;
  double minPsnr, maxMean, maxOverFraction;
};

class Lossy : public ::testing::TestWithParam<LossyCase> {};

TEST_P(Lossy, ErrorStaysUnderItsBound) {
  const LossyCase& c = GetParam();
  for (const char* name : kScenes) {
    const Scene scene = thesisScene(name);
    const Image base = renderSet(scene, {});
    const Image opt = renderSet(scene, c.sets);
    const Error e = imageError(base, opt);
    const double over = double(e.over) / double(base.pixels().size());
    std::printf("[ figure   ] %s %s: PSNR %.2f dB, mean %.5f, %.2f%% pixels over 1/255\n",
                c.name.c_str(), name, e.psnr, e.mean, 100.0 * over);
    EXPECT_GT(e.over, 0) << "a lossy switch that changes nothing is not switched on";
    EXPECT_GE(e.psnr, c.minPsnr) << name;
    EXPECT_LE(e.mean, c.maxMean) << name;
    EXPECT_LE(over, c.maxOverFraction) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Switches, Lossy,
    ::testing::Values(LossyCase{"skippixels", {"shadow.skipnext=1"}, 36.0, 0.002, 0.06},
                      LossyCase{"subsample4", {"sampling.type=1"}, 32.0, 0.006, 0.25},
                      LossyCase{"subsample4flat", {"sampling.type=1", "sampling.interpolate=0"}, 30.0, 0.01, 0.35},
                      LossyCase{"subsampleludwig", {"sampling.type=1", "sampling.full=1"}, 32.0, 0.006, 0.25}),
    [](const auto& p) { return p.param.name; });

TEST(Lossy, LossyImagesAreTheSameOnAnyThreadCount) {
  const Scene scene = thesisScene("scene3.xml");
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"shadow.skipnext=1"}, std::vector<std::string>{"sampling.type=1"}}) {
    EXPECT_TRUE(renderSet(scene, sets, nullptr, 1).pixels() == renderSet(scene, sets, nullptr, 2).pixels());
  }
}

// --- counters on small scenes one can count by hand -------------------------------------------

namespace {

Scene smallScene() {
  Scene s;
  s.camera.eye = vec3(0, 0, -10);
  s.camera.target = vec3(0, 0, 0);
  s.camera.up = vec3(0, 1, 0);
  s.camera.fovDegrees = 60.0f;
  s.camera.farPlane = 1000.0f;
  Material m;
  m.diffuse = Color(0.8f);
  m.ambient = Color(0.1f);
  s.materials.push_back(m);
  return s;
}

void addSphere(Scene& s, vec3 c, float r) {
  Sphere sp;
  sp.center = c;
  sp.radius = r;
  s.spheres.push_back(sp);
}

}  // namespace

TEST(Counters, FrustumCullsExactlyTheSpheresBehindTheCamera) {
  Scene s = smallScene();
  addSphere(s, vec3(0, 0, 0), 1);
  addSphere(s, vec3(2, 1, 5), 1);
  addSphere(s, vec3(-2, 0, 10), 1);
  addSphere(s, vec3(0, 0, -20), 1);   // behind the eye
  addSphere(s, vec3(3, 2, -15), 2);   // behind the eye
  addSphere(s, vec3(0, 0, -9.5f), 1);  // around the eye, reaching past the near plane
  RenderStats st;
  renderSet(s, {"viewfrustumculling.use=1", "resolution.width=32", "resolution.height=24"}, &st);
  EXPECT_EQ(st.culledObjects, 2u);
  RenderStats coneOff;
  renderSet(s, {"viewfrustumculling.use=1", "viewfrustumculling.cone=0", "resolution.width=32",
                "resolution.height=24"}, &coneOff);
  EXPECT_EQ(coneOff.culledObjects, 2u);
}

TEST(Counters, ShadowCacheHitsEveryBlockedRayButTheFirst) {
  // One light above, one sphere casting on a floor: every blocked shadow ray is blocked by the
  // same sphere, so with one thread the cache misses once and hits every time after.
  Scene s = smallScene();
  s.camera.eye = vec3(0, 8, -8);
  addSphere(s, vec3(0, 2, 0), 1.5f);
  Plane floor;
  floor.point = vec3(0, 0, 0);
  floor.normal = vec3(0, 1, 0);
  s.planes.push_back(floor);
  Light l;
  l.position = vec3(0, 10, 0);
  l.diffuse = Color(1.0f);
  s.lights.push_back(l);
  RenderStats st;
  renderSet(s, {"shadow.caching=1", "resolution.width=64", "resolution.height=48"}, &st, 1);
  ASSERT_GT(st.shadowBlocked, 10u);
  EXPECT_EQ(st.shadowCacheHits, st.shadowBlocked - 1);
}

TEST(Counters, RangeCheckingFindsTheThesisCountOnScene3) {
  // Tab. 3.4.3: of 122 objects (121 spheres and a plane) 96 remain lit.
  RenderStats st;
  renderSet(thesisScene("scene3.xml"), {"light.rangechecking=1", "resolution.width=40", "resolution.height=30"}, &st);
  EXPECT_EQ(st.unlitObjects, 26u);
}

TEST(Counters, SubSamplingTracesFewerRaysAndFillsTheRest) {
  RenderStats st;
  renderSet(thesisScene("scene2.xml"), {"sampling.type=1"}, &st);
  const uint64_t pixels = 320 * 240;
  std::printf("[ figure   ] scene2 sub-sampling: %llu primary rays for %llu pixels, %llu filled\n",
              (unsigned long long)st.primaryRays, (unsigned long long)pixels,
              (unsigned long long)st.filledPixels);
  EXPECT_LT(st.primaryRays, pixels / 2);
  EXPECT_GT(st.filledPixels, pixels / 2);
  EXPECT_LE(st.filledPixels, pixels);
}

TEST(Counters, SkipPixelsCopiesAtMostEveryOtherPixel) {
  RenderStats st;
  renderSet(thesisScene("scene3.xml"), {"shadow.skipnext=1"}, &st);
  EXPECT_GT(st.skippedPixels, 0u);
  EXPECT_LE(st.skippedPixels, 320u * 240u / 2u);
  EXPECT_EQ(st.primaryRays, 320u * 240u);  // the rays are still cast; the shading is reused
}

TEST(Counters, FrustumCullsUnderAHierarchyToo) {
  Scene s = smallScene();
  addSphere(s, vec3(0, 0, 0), 1);
  addSphere(s, vec3(2, 1, 5), 1);
  addSphere(s, vec3(0, 0, -20), 1);  // behind the eye
  addSphere(s, vec3(3, 2, -15), 2);  // behind the eye
  for (const tt::testing::Variant& v : tt::testing::thesisVariants()) {
    std::vector<std::string> sets = tt::testing::setStrings(v);
    sets.insert(sets.end(), {"viewfrustumculling.use=1", "resolution.width=32", "resolution.height=24"});
    RenderStats st;
    renderSet(s, sets, &st);
    EXPECT_EQ(st.culledObjects, 2u) << v.label;
  }
}

TEST(Counters, PerFrameTermsAndExtentsCutObjectTests) {
  const Scene scene = thesisScene("scene1.xml");
  RenderStats base, extents, sorted;
  renderSet(scene, {"shadow.use=0", "reflection.depth=0"}, &base);
  renderSet(scene, {"shadow.use=0", "reflection.depth=0", "projectionextents.value=1"}, &extents);
  renderSet(scene, {"shadow.use=0", "reflection.depth=0", "projectionextents.value=1",
                    "projectionextents.sorted=1"}, &sorted);
  EXPECT_EQ(base.objectTests, 76800u * 37u);
  EXPECT_LT(extents.objectTests, base.objectTests / 4);
  EXPECT_LE(sorted.objectTests, extents.objectTests);
}

TEST(Analysis, SkipsWhatTheSceneCannotShow) {
  Scene s = smallScene();
  addSphere(s, vec3(0, 0, 0), 1);
  s.spheres[0].castShadow = false;
  Light dark;
  dark.ambient = Color(0.2f);
  s.lights.push_back(dark);
  Config config;
  RenderOptions st = config.options().render;
  const Analysis a = analyseScene(s, findBackend(config.options().backend), config, st);
  EXPECT_EQ(st.reflectionDepth, 0);
  EXPECT_FALSE(st.shadows);
  EXPECT_TRUE(st.skipDarkLights);
  EXPECT_GE(a.skipped.size(), 3u);
}

TEST(Switches, ReflectionDistanceCutOffStopsReflections) {
  const Scene scene = thesisScene("scene2.xml");
  const Image none = renderSet(scene, {"reflection.depth=0"});
  const Image cut = renderSet(scene, {"reflection.depth=3", "reflection.distance=1"});
  EXPECT_TRUE(none.pixels() == cut.pixels()) << "no ray travels less than 1 unit to its first hit";
  RenderStats far;
  renderSet(scene, {"reflection.depth=3", "reflection.distance=1e6"}, &far);
  RenderStats depth3;
  const Image d3 = renderSet(scene, {"reflection.depth=3"}, &depth3);
  EXPECT_EQ(far.reflectionRays, depth3.reflectionRays);
  RenderStats mid;
  renderSet(scene, {"reflection.depth=3", "reflection.distance=300"}, &mid);
  EXPECT_LT(mid.reflectionRays, depth3.reflectionRays);
  EXPECT_GT(mid.reflectionRays, 0u);
}

TEST(Switches, ShowModesDrawTheThesisFigures) {
  const Scene scene = thesisScene("scene1.xml");
  const Image base = renderSet(scene, {});
  const Image extents = renderSet(scene, {"projectionextents.value=1", "projectionextents.show=1"});
  size_t drawn = 0;
  for (size_t i = 0; i < base.pixels().size(); ++i) drawn += base.pixels()[i] != extents.pixels()[i];
  EXPECT_GT(drawn, 500u);  // 37 rectangle outlines
  RenderStats st;
  const Image dots = renderSet(scene, {"sampling.type=1", "sampling.show=1"}, &st);
  size_t black = 0;
  for (const Color& c : dots.pixels()) black += c == Color(0.0f);
  EXPECT_EQ(black >= st.filledPixels, true);  // every filled pixel is left black
  EXPECT_GT(st.filledPixels, 0u);
}

TEST(SubSampling, EveryPixelIsWrittenForAnyGridSizeAndImageSize) {
  // Threshold 0 with flat fill: a square is filled only where its four corners are the same
  // colour on the same object, so the image must match the fully traced one but for detail
  // hiding between equal corners; a pixel left unwritten (black) shows up.
  const Scene scene = thesisScene("scene2.xml");
  const std::vector<std::string> size = {"resolution.width=321", "resolution.height=239"};
  const Image base = renderSet(scene, size);
  for (const char* n : {"2", "3", "5", "6", "7", "33"}) {
    std::vector<std::string> sets = size;
    sets.insert(sets.end(), {"sampling.type=1", std::string("sampling.size=") + n,
                             "sampling.threshold=0", "sampling.interpolate=0"});
    const Image one = renderSet(scene, sets, nullptr, 1);
    const Image two = renderSet(scene, sets, nullptr, 2);
    EXPECT_TRUE(one.pixels() == two.pixels()) << "size " << n;
    size_t holes = 0;  // black where the traced image is not: a pixel no square wrote
    for (size_t i = 0; i < base.pixels().size(); ++i)
      holes += one.pixels()[i] == Color(0.0f) && base.pixels()[i] != Color(0.0f);
    EXPECT_EQ(holes, 0u) << "size " << n;
    // Only detail smaller than a square between four equal corners may differ (the thesis's
    // own caveat): a handful of pixels.
    const Error e = imageError(base, one);
    EXPECT_LE(e.over, 10) << "size " << n;
  }
}

// Scenes that once broke a lossless switch (found in review): a sphere box corner next to the
// eye plane (extents overflowed int), a light just out of reach of a huge sphere (range check
// in float), a dark light beside skip pixels (analysis), a camera inside a sphere with spheres
// straddling the near and eye planes.
class EdgeScenes : public ::testing::TestWithParam<std::pair<std::string, std::vector<std::string>>> {};

TEST_P(EdgeScenes, LosslessSwitchesKeepTheImage) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/tests/data/edge/" + GetParam().first);
  std::vector<std::string> base = {"resolution.width=96", "resolution.height=72"};
  std::vector<std::string> opt = base;
  for (const std::string& kv : GetParam().second) {
    if (kv.rfind("shadow.skipnext", 0) == 0) base.push_back(kv);  // lossy: in both, the rest differs
    opt.push_back(kv);
  }
  const Image a = renderSet(scene, base), b = renderSet(scene, opt);
  EXPECT_TRUE(a.pixels() == b.pixels()) << GetParam().first;
}

INSTANTIATE_TEST_SUITE_P(
    Review, EdgeScenes,
    ::testing::Values(
        std::pair<std::string, std::vector<std::string>>{"extents_eye_plane.xml", {"projectionextents.value=1"}},
        std::pair<std::string, std::vector<std::string>>{"extents_eye_plane.xml",
                                                         {"projectionextents.value=1", "projectionextents.sorted=1"}},
        std::pair<std::string, std::vector<std::string>>{"range_huge_sphere.xml", {"light.rangechecking=1"}},
        std::pair<std::string, std::vector<std::string>>{"dark_light.xml", {"shadow.skipnext=1", "analysis.use=1"}},
        std::pair<std::string, std::vector<std::string>>{
            "camera_inside.xml",
            {"primary.precompute=1", "viewfrustumculling.use=1", "projectionextents.value=1",
             "projectionextents.sorted=1", "light.rangechecking=1", "shadow.caching=1", "analysis.use=1"}}),
    [](const auto& p) {
      std::string n = p.param.first.substr(0, p.param.first.size() - 4) + "_" + std::to_string(p.index);
      return n;
    });
