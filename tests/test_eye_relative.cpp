// Issue 12: eye-relative coordinates. The thesis scenes moved by (1e5, 5e4, -1e5) and by 1e7 on
// every axis (every position shifted in the file, nothing else) render like the unmoved scenes
// on every backend: at most 0.01% of pixels with a channel more than 2/255 apart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "regress/regression.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "studies/stress.h"

namespace tt {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every <eye>, <target> and <position x= y= z=/> moved by `by`, printed with 17 digits.
std::string moved(const std::string& xml, const dvec3& by) {
  static const std::regex pos(R"re(<(eye|target|position) x="([^"]*)" y="([^"]*)" z="([^"]*)")re");
  std::string out;
  auto last = xml.cbegin();
  for (std::sregex_iterator it(xml.begin(), xml.end(), pos), end; it != end; ++it) {
    const std::smatch& m = *it;
    out.append(last, m[0].first);
    char buf[160];
    std::snprintf(buf, sizeof buf, R"re(<%s x="%.17g" y="%.17g" z="%.17g")re", m[1].str().c_str(),
                  std::stod(m[2]) + by.x, std::stod(m[3]) + by.y, std::stod(m[4]) + by.z);
    out += buf;
    last = m[0].second;
  }
  out.append(last, xml.cend());
  return out;
}

class Moved : public ::testing::TestWithParam<const char*> {};

TEST_P(Moved, MatchesUnmovedOnEveryBackend) {
  const std::string path = std::string(TT_SOURCE_DIR) + "/scenes/" + GetParam();
  const std::string xml = readText(path);
  const Scene here = parseScene(xml, path);
  for (const dvec3 by : {dvec3(1e5, 5e4, -1e5), dvec3(1e7)}) {
    const Scene there = parseScene(moved(xml, by), path);
    ASSERT_NE(there.spheres[0].center, here.spheres[0].center);
    for (const char* b : {"thesis", "embree", "embree-native"}) {
      const Image a = renderDefault8(here, b, 640, 480), m = renderDefault8(there, b, 640, 480);
      const uint64_t allowed = a.pixels().size() / 10000;
      EXPECT_LE(pixelsOverTwoSteps(a, m), allowed) << GetParam() << " " << b << " moved by " << by.x;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Thesis, Moved, ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml"));

// Moved 1e12 (where float positions are 2^16 apart, coarser than the scene), scene 3 still
// loads, its load-time checks made on the file's digits, and renders like its unmoved self.
TEST(EyeRelative, SceneThreeMovedByATrillionLoadsAndRendersTheSame) {
  const std::string path = std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml";
  const std::string xml = readText(path);
  const Scene here = parseScene(xml, path);
  const Scene there = parseScene(moved(xml, dvec3(1e12)), path);
  EXPECT_EQ(there.camera.eye, there.camera.target);  // in float they coincide
  for (const char* b : {"thesis", "embree-native"}) {
    const Image a = renderDefault8(here, b, 320, 240), m = renderDefault8(there, b, 320, 240);
    EXPECT_LE(pixelsOverTwoSteps(a, m), a.pixels().size() / 10000) << b;
  }
}

TEST(EyeRelative, PipelineSceneIsEyeCentred) {
  const Scene s = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene2.xml");
  Pipeline p(s, Config());
  EXPECT_EQ(p.scene().camera.eye, vec3(0.0f));
  EXPECT_EQ(p.origin(), dvec3(s.camera.eye));
  EXPECT_EQ(dvec3(p.scene().spheres[0].center), dvec3(s.spheres[0].center) - p.origin());
  // Re-basing on another point changes the coordinates, not the image (within float rounding).
  const Image a = quantize8(p.render());
  p.rebase(dvec3(0.0));
  EXPECT_EQ(p.scene().spheres[0].center, s.spheres[0].center);
  EXPECT_LE(pixelsOverTwoSteps(a, quantize8(p.render())), a.pixels().size() / 10000);
}

// coordinates.eyerelative=0: the backends see the file's coordinates in float, as the thesis
// did: the pipeline's origin is 0, and scene 1 moved by 1e7 falls apart again (it renders like
// its unmoved self with the switch on, the test above).
TEST(EyeRelative, SwitchOffKeepsTheFilesCoordinates) {
  const std::string path = std::string(TT_SOURCE_DIR) + "/scenes/scene1.xml";
  const std::string xml = readText(path);
  const Scene here = parseScene(xml, path), there = parseScene(moved(xml, dvec3(1e7)), path);
  Config off;
  off.set("coordinates.eyerelative", "0");
  off.set("resolution.width", "160");
  off.set("resolution.height", "120");
  const Pipeline p(there, off);
  EXPECT_EQ(p.origin(), dvec3(0.0));
  EXPECT_EQ(p.scene().spheres[0].center, there.spheres[0].center);
  EXPECT_EQ(p.scene().camera.eye, there.camera.eye);
  EXPECT_FALSE(p.farFromOrigin(there.camera));  // never re-based with the switch off
  const Image moved = quantize8(p.render());
  const Image unmoved = quantize8(Pipeline(here, off).render());
  EXPECT_GT(pixelsOverTwoSteps(unmoved, moved), unmoved.pixels().size() / 100);  // > 1%
  Config on = off;
  on.set("coordinates.eyerelative", "1");
  EXPECT_LE(pixelsOverTwoSteps(unmoved, quantize8(Pipeline(there, on).render())), 1u);
}

// Pipeline::farFromOrigin: past kRebaseFactor view distances from the origin, not before.
TEST(EyeRelative, FarFromOriginAtAThousandViewDistances) {
  const Scene s = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene1.xml");
  const Pipeline p(s, Config());
  Camera c = s.camera;
  const vec3 along = glm::normalize(vec3(1, 2, 3));
  const float view = glm::length(c.target - c.eye);
  EXPECT_FALSE(p.farFromOrigin(c));
  for (const auto& [k, far] : {std::pair{1000.0f, false}, std::pair{1050.0f, true}}) {
    c.eye = s.camera.eye + k * view * along;
    c.target = s.camera.target + k * view * along;
    EXPECT_EQ(p.farFromOrigin(c), far) << k;
  }
}

// Precise spheres (tested in double) are chosen per sphere for the eye the scene is centred on:
// stress_floor's floor only; no sphere of the thesis scenes, the §7.2 example or the other stress
// scenes (their fast path stays as it was).
TEST(EyeRelative, OnlyTheHugeFloorIsPrecise) {
  for (const char* name :
       {"scene1.xml", "scene2.xml", "scene3.xml", "thesis_example.xml", "stress_far.xml",
        "stress_floor.xml", "stress_inside.xml", "stress_grazing.xml", "stress_touching.xml"}) {
    const Scene s = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    const Pipeline p(s, Config());
    for (size_t i = 0; i < s.spheres.size(); ++i)
      EXPECT_EQ(p.scene().spheres[i].precise, std::string(name) == "stress_floor.xml" && i == 0)
          << name << " " << i;
  }
  // Seen from far above, the floor is an ordinary sphere again.
  Scene s = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/stress_floor.xml");
  EXPECT_TRUE(relativeTo(s, dvec3(0.0)).spheres[0].precise);
  s.camera.eye = vec3(0.0f, 1e5f, 0.0f);
  EXPECT_FALSE(relativeTo(s, dvec3(0.0)).spheres[0].precise);
}

}  // namespace
}  // namespace tt
