// Whole images: thesis vs embree on the three thesis scenes, and thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/pipeline.h"
#include "scene/loader.h"

using namespace tt;

namespace {

struct PixelDiff {
  int over = 0;  // pixels with a channel differing by more than 1/255
  float maxError = 0.0f;
};

PixelDiff compare(const Image& a, const Image& b) {
  PixelDiff d;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const Color e = glm::abs(glm::clamp(a.pixels()[i], 0.0f, 1.0f) - glm::clamp(b.pixels()[i], 0.0f, 1.0f));
    const float m = std::max(e.r, std::max(e.g, e.b));
    d.maxError = std::max(d.maxError, m);
    d.over += m > 1.0f / 255.0f;
  }
  return d;
}

Image renderWith(const std::string& sceneFile, const std::string& backend, int threads,
                 RenderStats* stats = nullptr) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + sceneFile);
  Config config;
  config.set("threads.value", std::to_string(threads));
  config.set("backend.name", backend);
  return Pipeline(scene, config).render(stats);
}

}  // namespace

class ThesisScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ThesisScene, EmbreeImageEqualsHandWritten) {
  RenderStats st;
  const Image a = renderWith(GetParam(), "thesis", 0, &st);
  const Image b = renderWith(GetParam(), "embree", 0);
  const PixelDiff d = compare(a, b);
  const int pixels = a.width() * a.height();
  std::printf("[ figure   ] %s: thesis vs embree: %d of %d pixels over 1/255, max error %.5f\n",
              GetParam().c_str(), d.over, pixels, d.maxError);
  EXPECT_LE(d.over, pixels / 10000);  // DESIGN.md: at most 0.01% of pixels over 1/255
  EXPECT_EQ(st.nonFinite, 0u);
  EXPECT_EQ(st.primaryRays, uint64_t(pixels));
  EXPECT_GT(st.shadowRays, 0u);
}

TEST_P(ThesisScene, ImageIsTheSameOnAnyThreadCount) {
  const Image one = renderWith(GetParam(), "thesis", 1);
  const Image two = renderWith(GetParam(), "thesis", 2);
  EXPECT_EQ(one.pixels(), two.pixels());
}

TEST_P(ThesisScene, ImageIsLitAndNotEmpty) {
  const Image img = renderWith(GetParam(), "embree", 0);
  double sum = 0.0;
  for (const Color& c : img.pixels()) sum += c.r + c.g + c.b;
  EXPECT_GT(sum / img.pixels().size(), 0.15);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ThesisScene,
                         ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml"),
                         [](const auto& p) { return p.param.substr(0, 6); });
