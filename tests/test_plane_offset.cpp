// Issue 12: the plane offset's bound derived per hit from the ray's origin and t. Scene 2's floor
// no longer shadows itself; no thesis scene has a self-shadowed pixel at 640x480 or 1280x720.
#include <gtest/gtest.h>

#include <string>

#include "core/intersect.h"
#include "core/offset.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "studies/stress.h"

namespace tt {
namespace {

std::string scenePath(const std::string& name) { return std::string(TT_SOURCE_DIR) + "/scenes/" + name; }

Config sized(int w, int h) {
  Config c;
  c.set("resolution.width", std::to_string(w));
  c.set("resolution.height", std::to_string(h));
  return c;
}

// The example: scene 2 at 160x120, reflection depth 0, pixel (88, 80) is lit floor.
TEST(PlaneOffset, Scene2FloorPixelIsLit) {
  const Scene scene = loadScene(scenePath("scene2.xml"));
  Config c = sized(160, 120);
  c.set("reflection.depth", "0");
  for (const char* b : {"thesis", "embree", "reference"}) {
    c.set("backend.name", b);
    const Color px = Pipeline(scene, c).render().at(88, 80);
    EXPECT_EQ(int(std::lround(px.r * 255)), 70) << b;
    EXPECT_EQ(int(std::lround(px.g * 255)), 70) << b;
    EXPECT_EQ(int(std::lround(px.b * 255)), 64) << b;
  }
}

// The floor point of that pixel: p.y is off the plane by the rounding of o + t d (o.y = 110),
// more than the old bound gamma(7) max|p| allowed for; the per-hit bound lifts it clear.
TEST(PlaneOffset, BoundCarriesOriginAndT) {
  Ray ray;
  ray.org = vec3(0.0f, 110.0f, -240.0f);
  ray.dir = glm::normalize(vec3(-15.6181221f, -110.0f, 232.681305f));
  const vec3 c(0.0f), n(0.0f, 1.0f, 0.0f);
  const float t = intersectPlane(ray.org, ray.dir, c, n, 0.0f, kInf);
  const vec3 p = ray.org + t * ray.dir;
  const vec3 o = offsetPlaneOrigin(OffsetMethod::ErrorBound, p, n, 0.0f, c, ray, t);
  EXPECT_GT(o.y, 0.0f);
  EXPECT_GT(planeHitErrorBound(p, n, c, ray, t), std::fabs(p.y));
  for (const vec3 l : {vec3(0.3f, 1.0f, 0.2f), vec3(1.0f, 1e-3f, 0.0f)})
    EXPECT_EQ(intersectPlane(o, glm::normalize(l), c, n, 0.0f, kInf), kInf);
}

class ThesisSceneAcne : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(ThesisSceneAcne, NoSelfShadowWithDefaultOffset) {
  const auto [name, w] = GetParam();
  const int h = w == 640 ? 480 : 720;
  const Scene scene = loadScene(scenePath(name));
  const Pipeline pipeline(scene, sized(w, h));
  const SelfHitStats st = countSelfHits(pipeline.scene(), pipeline.backend(), pipeline.settings());
  EXPECT_GT(st.shadowRays, uint64_t(w) * uint64_t(h) / 10);
  EXPECT_EQ(st.selfHits, 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ThesisSceneAcne,
                         ::testing::Combine(::testing::Values("scene1.xml", "scene2.xml", "scene3.xml"),
                                            ::testing::Values(640, 1280)),
                         [](const auto& p) {
                           const std::string n = std::get<0>(p.param);
                           return n.substr(0, n.size() - 4) + "_" + std::to_string(std::get<1>(p.param));
                         });

}  // namespace
}  // namespace tt
