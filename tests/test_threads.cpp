// Every switch (every preset of tools/presets.txt) on every backend renders the same image at 2
// and 8 threads as at 1: the per-thread tracers, shadow caches and tile batches share nothing
// they write. tools/test_tsan.sh runs this file under ThreadSanitizer.
#include <gtest/gtest.h>

#include <cctype>
#include <ostream>
#include <string>
#include <vector>

#include "backends/table.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "scene/presets.h"
#include "scene/random_scene.h"

namespace {

using namespace tt;

struct ThreadCase {
  std::string backend, preset;
};
void PrintTo(const ThreadCase& c, std::ostream* os) { *os << c.backend << " " << c.preset; }

std::vector<Preset> presets() {
  return loadPresets(std::string(TT_SOURCE_DIR) + "/tools/presets.txt");
}

std::vector<ThreadCase> cases() {
  std::vector<ThreadCase> out;
  for (const std::string& b : backendNames())
    for (const Preset& p : presets())
      if (p.error.empty()) out.push_back({b, p.name});
  return out;
}

Image renderAt(const SceneInput& in, const ThreadCase& c, int threads) {
  Config config = in.config;
  applyPreset(config, *findPreset(presets(), c.preset));
  config.set("backend.name", c.backend, "test");
  config.set("resolution.width", "48", "test");
  config.set("resolution.height", "36", "test");
  config.set("threads.value", std::to_string(threads), "test");
  return Pipeline(in.scene, config).render();
}

class Threads : public ::testing::TestWithParam<ThreadCase> {};

TEST_P(Threads, SameImageAtTwoAndEightThreads) {
  for (const char* scene : {"scene1_config.xml", "scene3_config.xml"}) {
    const SceneInput in = loadSceneOrConfig(std::string(TT_SOURCE_DIR) + "/scenes/" + scene);
    const Image one = renderAt(in, GetParam(), 1);
    for (int threads : {2, 8}) {
      const Image many = renderAt(in, GetParam(), threads);
      ASSERT_EQ(one.pixels().size(), many.pixels().size());
      size_t differ = 0;
      for (size_t i = 0; i < one.pixels().size(); ++i) differ += one.pixels()[i] != many.pixels()[i];
      EXPECT_EQ(differ, 0u) << scene << " at " << threads << " threads";
    }
  }
}

std::string caseName(const ::testing::TestParamInfo<ThreadCase>& info) {
  std::string n = info.param.backend + "_" + info.param.preset;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(EverySwitch, Threads, ::testing::ValuesIn(cases()), caseName);

}  // namespace

// The BVH's parallel build (TBB; std::thread forks in the TSan build) over a scene big enough to
// fork, then rendered at 1, 2 and 8 threads: the same image, and no ThreadSanitizer report.
TEST(ThreadsBvh, ParallelBuildAndRenderGiveOneImage) {
  const Scene scene = makeRandomScene(20000, 2, 7);
  auto render = [&](int threads) {
    Config config;
    config.set("hierarchy.type", "bvh", "test");
    config.set("resolution.width", "40", "test");
    config.set("resolution.height", "30", "test");
    config.set("threads.value", std::to_string(threads), "test");
    return Pipeline(scene, config).render();
  };
  const Image one = render(1);
  for (int threads : {2, 8}) EXPECT_TRUE(one.pixels() == render(threads).pixels()) << threads << " threads";
}
