// Tests written to kill the four source mutations that survived the whole suite (issue 14):
// tools/mutants.sh applies each mutation and expects the test named beside it to fail.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "backends/table.h"
#include "core/error.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "support.h"

namespace {

using namespace tt;

std::string writeScene(const tt::testing::TempDir& d, const std::string& body) {
  const std::string path = d / "s.xml";
  std::ofstream(path) << "<scene><camera><eye x='0' y='0' z='-10'/><target x='0' y='0' z='0'/>"
                         "<up x='0' y='1' z='0'/><fov value='60'/></camera>"
                      << body << "</scene>\n";
  return path;
}

Config smallConfig(int w, int h) {
  Config c;
  c.set("resolution.width", std::to_string(w), "test");
  c.set("resolution.height", std::to_string(h), "test");
  return c;
}

}  // namespace

// Phong with c + l·d + q·d² attenuation, by hand: the light sits at the eye, so the centre pixel
// sees the sphere head-on at (0, 0, -1), N·L = 1 and d = 9: Ld·Md / (1 + 0.1·9 + 0.01·81).
TEST(Mutants, PhongWithLinearAndQuadraticAttenuation) {
  tt::testing::TempDir d("mutants");
  const Scene scene = loadScene(writeScene(
      d, "<material name='m'><ambient r='0' g='0' b='0'/><diffuse r='0.5' g='0.25' b='1'/>"
         "<specular r='0' g='0' b='0'/><shininess value='1'/><reflection value='0'/></material>"
         "<light><position x='0' y='0' z='-10'/><ambient r='0' g='0' b='0'/><diffuse r='0.8' g='0.8' b='0.8'/>"
         "<specular r='0' g='0' b='0'/><attenuation constant='1' linear='0.1' quadric='0.01'/>"
         "<range value='1000'/></light>"
         "<sphere><position x='0' y='0' z='0'/><radius value='1'/><material name='m'/></sphere>"));
  for (const std::string& backend : backendNames()) {
    Config c = smallConfig(33, 33);
    c.set("backend.name", backend, "test");
    const Image img = Pipeline(scene, c).render();
    const double att = 1.0 / (1.0 + 0.1 * 9.0 + 0.01 * 81.0);
    EXPECT_NEAR(img.at(16, 16).r, 0.8 * 0.5 * att, 2e-5) << backend;
    EXPECT_NEAR(img.at(16, 16).g, 0.8 * 0.25 * att, 2e-5) << backend;
    EXPECT_NEAR(img.at(16, 16).b, 0.8 * 1.0 * att, 2e-5) << backend;
  }
}

// Any-hit batches honour tMax exactly: a blocker at 99.5% of tMax blocks, one at 100.5% does
// not, on every backend and every Embree shadow packet width (16 rays: one full 16-lane packet).
TEST(Mutants, ShadowBatchesHonourTMaxNearTheBlocker) {
  tt::testing::TempDir d("mutants");
  const Scene scene = loadScene(writeScene(d, "<sphere><position x='0' y='0' z='10'/><radius value='1'/></sphere>"));
  for (const std::string& backend : backendNames())
    for (const char* packet : {"0", "1", "4", "8", "16"}) {
      Config c;
      c.set("backend.name", backend, "test");
      c.set("embree.shadowpacket", packet, "test");
      const auto b = makeBackend(backend, scene, c);
      for (double f : {1.0 / 0.995, 0.995}) {
        std::vector<Ray> rays(16);
        for (int i = 0; i < 16; ++i) {
          const float x = -0.75f + 0.1f * float(i);
          rays[i].org = vec3(x, 0.0f, 0.0f);
          rays[i].tMax = float((10.0 - std::sqrt(1.0 - double(x) * x)) * f);
        }
        bool blocked[16];
        TraceCounters counters;
        b->occludedMany(rays.data(), blocked, 16, &counters);
        for (int i = 0; i < 16; ++i) EXPECT_EQ(blocked[i], f > 1.0) << backend << " packet " << packet << " ray " << i;
      }
    }
}

// A sphere of radius 0 (or -0) is refused at load time; the smallest radii above it load.
TEST(Mutants, RadiusZeroIsRefusedAndTinyPositiveRadiiLoad) {
  tt::testing::TempDir d("mutants");
  for (const char* bad : {"0", "-0", "-1e-30"}) {
    const std::string path = writeScene(d, std::string("<sphere><position x='0' y='0' z='0'/><radius value='") +
                                               bad + "'/></sphere>");
    EXPECT_THROW(loadScene(path), InputError) << bad;
  }
  for (const char* good : {"1e-30", "1e-6", "1"}) {
    const std::string path = writeScene(d, std::string("<sphere><position x='0' y='0' z='0'/><radius value='") +
                                               good + "'/></sphere>");
    EXPECT_NO_THROW(loadScene(path)) << good;
  }
}

// Sub-sampling at threshold 0 still fills the squares whose four corners are equal (here the
// black background): the corner test is "differs by more than the threshold".
TEST(Mutants, SubSamplingFillsFlatSquaresAtThresholdZero) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene1.xml");
  Config c = smallConfig(64, 48);
  c.set("sampling.type", "1", "test");
  c.set("sampling.threshold", "0", "test");
  RenderStats st;
  Pipeline(scene, c).render(&st);
  EXPECT_GT(st.filledPixels, 0u);
  EXPECT_LT(st.primaryRays, uint64_t(64 * 48));
}
