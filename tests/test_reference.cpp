// The reference backend (issue 12): double precision, brute force, no offsets. Pinned against
// pixels computed by hand from DESIGN.md's Phong + attenuation, and held against the float
// backends on the thesis scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "regress/regression.h"
#include "render/pipeline.h"
#include "render_support.h"
#include "scene/loader.h"
#include "studies/stress.h"

namespace tt {
namespace {

// One unit sphere at the origin seen from (0, 0, -5); one light at (0, 4, -4).
// Centre pixel of a 5x5 image: the ray (0, 0, 1) hits p = (0, 0, -1), N = (0, 0, -1);
// to the light (0, 4, -3): d = 5, L = (0, .8, -.6), N.L = .6; R = reflect(-L, N) = (0, -.8, -.6),
// V = (0, 0, -1), R.V = .6, ^2 = .36; att = 1 / (1 + .1*5 + .01*25) = 1 / 1.75.
Scene oneSphere() {
  Scene s;
  s.camera.eye = vec3(0, 0, -5), s.camera.eyeExact = dvec3(0, 0, -5);
  s.camera.fovDegrees = 40.0f;
  Material m;
  m.ambient = Color(0.1f, 0.2f, 0.3f);
  m.diffuse = Color(0.5f, 0.4f, 0.3f);
  m.specular = Color(0.5f);
  m.shininess = 2.0f;
  s.materials.push_back(m);
  Light l;
  l.position = vec3(0, 4, -4);
  l.ambient = Color(0.5f);
  l.diffuse = Color(1.0f);
  l.specular = Color(1.0f);
  l.attConstant = 1.0f, l.attLinear = 0.1f, l.attQuadric = 0.01f;
  s.lights.push_back(l);
  Sphere sp;
  sp.radius = 1.0f;
  s.spheres.push_back(sp);
  return s;
}

Image renderReference(const Scene& s, int w, int h) {
  RenderStats st;
  return testing::renderWith(s, {"backend.name=reference", "resolution.width=" + std::to_string(w),
                                 "resolution.height=" + std::to_string(h)}, st);
}

TEST(Reference, CentrePixelByHand) {
  const Color c = renderReference(oneSphere(), 5, 5).at(2, 2);
  EXPECT_NEAR(c.r, 0.05 + (0.3 + 0.18) / 1.75, 1e-6);
  EXPECT_NEAR(c.g, 0.10 + (0.24 + 0.18) / 1.75, 1e-6);
  EXPECT_NEAR(c.b, 0.15 + (0.18 + 0.18) / 1.75, 1e-6);
}

TEST(Reference, ShadowedCentreIsAmbientOnly) {
  Scene s = oneSphere();
  Sphere blocker;  // on the segment from p = (0, 0, -1) to the light (0, 4, -4)
  blocker.center = vec3(0, 2, -2.5f);
  blocker.radius = 0.2f;
  s.spheres.push_back(blocker);
  const Color c = renderReference(s, 5, 5).at(2, 2);
  EXPECT_NEAR(c.r, 0.05, 1e-6);
  EXPECT_NEAR(c.g, 0.10, 1e-6);
  EXPECT_NEAR(c.b, 0.15, 1e-6);
}

TEST(Reference, MissIsBackground) {
  Scene s = oneSphere();
  s.background = Color(0.25f, 0.5f, 0.75f);
  const Color c = renderReference(s, 5, 5).at(0, 0);
  EXPECT_EQ(c, s.background);
}

// A mirror floor under the sphere: the centre pixel of a camera looking straight down at the
// floor sees the floor (ambient + lit) plus reflection x what the reflected ray sees (the
// sphere's underside is not in view: it goes straight up to the background).
TEST(Reference, PlaneLitAndReflectsBackground) {
  Scene s = oneSphere();
  s.spheres.clear();
  s.background = Color(0.2f);
  s.materials[0].reflection = 0.5f;
  s.materials[0].specular = Color(0.0f);
  Plane p;
  p.point = vec3(0, -1, 0), p.pointExact = dvec3(0, -1, 0);
  s.planes.push_back(p);
  s.camera.eye = vec3(0, 4, 0), s.camera.eyeExact = dvec3(0, 4, 0);
  s.camera.target = vec3(0, -1, 0), s.camera.targetExact = dvec3(0, -1, 0);
  s.camera.up = vec3(0, 0, 1);
  s.lights[0].position = vec3(0, 3, 0);  // d = 4 straight above p = (0, -1, 0): N.L = 1
  const Color c = renderReference(s, 5, 5).at(2, 2);
  const double att = 1.0 / (1.0 + 0.4 + 0.16);
  EXPECT_NEAR(c.r, 0.05 + att * 0.5 + 0.5 * 0.2, 1e-6);
  EXPECT_NEAR(c.g, 0.10 + att * 0.4 + 0.5 * 0.2, 1e-6);
  EXPECT_NEAR(c.b, 0.15 + att * 0.3 + 0.5 * 0.2, 1e-6);
}

// Issue 12's targets at 640x480: every float backend within 2/255 of the reference on all but
// 0.01% of the pixels, on the thesis scenes, the §7.2 example and the stress scenes (the
// stress_floor sphere of radius 1e6, 8.1% wrong in float, is tested in double: Sphere::precise).
class Truth : public ::testing::TestWithParam<const char*> {};

TEST_P(Truth, EveryBackendWithinTwoStepsOfTheReference) {
  const std::string name = GetParam();
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
  const Image truth = renderDefault8(scene, "reference", 640, 480);
  for (const std::string& b : floatBackendNames()) {
    const Image img = renderDefault8(scene, b, 640, 480);
    const uint64_t over = pixelsOverTwoSteps(img, truth);
    const double percent = 100.0 * double(over) / double(img.pixels().size());
    EXPECT_LE(percent, 0.01) << name << " " << b << ": " << over;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Truth,
                         ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml", "thesis_example.xml",
                                           "stress_far.xml", "stress_floor.xml", "stress_inside.xml",
                                           "stress_grazing.xml", "stress_touching.xml"));

}  // namespace
}  // namespace tt
