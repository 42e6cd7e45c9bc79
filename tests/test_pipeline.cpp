// One frame pipeline: `twintrace render`, bench's interleaved runner and the tests render
// through it, so the same scene and settings give the same image and the same counters in each.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "bench/harness.h"
#include "core/image.h"
#include "metrics/image_metrics.h"
#include "regress/regression.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "scene/presets.h"
#include "support.h"

using namespace tt;

namespace {

const std::string kScenes = std::string(TT_SOURCE_DIR) + "/scenes/";

unsigned long long statAfter(const std::string& out, const std::string& label) {
  const size_t at = out.find(label);
  if (at == std::string::npos) return ~0ull;
  return std::stoull(out.substr(at + label.size()));
}

}  // namespace

class BenchAndRender : public ::testing::TestWithParam<const char*> {};

// The render verb's PNG and --stats against bench's cell for the same scene and switches (before
// the one pipeline, bench skipped the analysis: other counters on the edge scenes).
TEST_P(BenchAndRender, SameImageAndCounters) {
  const std::string scenePath = std::string(TT_SOURCE_DIR) + "/" + GetParam();
  tt::testing::TempDir dir("pipeline");
  const auto r = tt::testing::runTwintrace("render " + scenePath + " --width 96 --height 72 --stats -o " +
                                       (dir / "r.png"));
  ASSERT_EQ(r.code, 0) << r.out;

  const Scene scene = loadScene(scenePath);
  std::vector<bench::Cell> cells(1);
  cells[0].label = GetParam();
  cells[0].scene = &scene;
  applySceneFileDefaults(scene, cells[0].config);  // what render does with a scene file
  cells[0].config.set("resolution.width", "96");
  cells[0].config.set("resolution.height", "72");
  bench::runInterleaved(cells, 1, 0, nullptr);
  ASSERT_TRUE(cells[0].setupError.empty()) << cells[0].setupError;

  const Image fromRender = regress::readReference(dir / "r.png");
  const Image fromBench = quantize8(cells[0].image);
  ASSERT_EQ(fromRender.pixels().size(), fromBench.pixels().size());
  size_t differ = 0;
  for (size_t i = 0; i < fromBench.pixels().size(); ++i) differ += fromRender.pixels()[i] != fromBench.pixels()[i];
  EXPECT_EQ(differ, 0u);

  const RenderStats& st = cells[0].stats;
  EXPECT_EQ(statAfter(r.out, "rays: primary "), st.primaryRays);
  EXPECT_EQ(statAfter(r.out, "shadow "), st.shadowRays);
  EXPECT_EQ(statAfter(r.out, "reflection "), st.reflectionRays);
  EXPECT_EQ(statAfter(r.out, "ray/object "), st.objectTests);
  EXPECT_EQ(statAfter(r.out, "ray/bound "), st.boundTests);
  EXPECT_EQ(statAfter(r.out, "objects: "), st.culledObjects);
}

INSTANTIATE_TEST_SUITE_P(ThesisScenes, BenchAndRender,
                         ::testing::Values("scenes/scene1.xml", "scenes/scene2.xml", "scenes/scene3.xml",
                                           "scenes/thesis_example.xml",
                                           // the analysis culls two spheres / skips a dark light's shadow rays
                                           "tests/data/edge/camera_inside.xml", "tests/data/edge/dark_light.xml"));

TEST(Pipeline, RunsTheAnalysisOnce) {
  const Scene scene = loadScene(kScenes + "scene3.xml");
  Config config;
  const Pipeline p(scene, config);
  EXPECT_FALSE(p.analysis().skipped.empty());  // scene 3: 26 objects beyond every light's range
  EXPECT_TRUE(p.settings().lightRangeChecking);
  Config off;
  off.set("analysis.use", "0");
  EXPECT_TRUE(Pipeline(scene, off).analysis().skipped.empty());
}

TEST(Pipeline, AnotherCameraIsAnotherFrame) {
  const Scene scene = loadScene(kScenes + "scene2.xml");
  Config config;
  config.set("resolution.width", "32");
  config.set("resolution.height", "24");
  const Pipeline p(scene, config);
  Camera moved = scene.camera;
  moved.eye += vec3(5.0f, 0.0f, 0.0f);
  const Image a = p.render(), b = p.render(moved), c = p.render();
  EXPECT_NE(a.pixels(), b.pixels());
  EXPECT_EQ(a.pixels(), c.pixels());  // the backend keeps nothing of the moved frame
}
