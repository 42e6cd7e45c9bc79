// Camera rays for known pixels, by the contract in DESIGN.md.
#include <gtest/gtest.h>

#include "render/camera.h"

using namespace tt;

namespace {
Camera lookDownZ(float fov = 90.0f) {
  Camera c;
  c.eye = vec3(0, 0, 0);
  c.target = vec3(0, 0, 10);
  c.up = vec3(0, 1, 0);
  c.fovDegrees = fov;
  c.nearPlane = 1.0f;
  c.farPlane = 100.0f;
  return c;
}
}  // namespace

TEST(Camera, FrameIsOrthonormalAndLooksAtTarget) {
  const CameraFrame f(lookDownZ(), 4, 2);
  EXPECT_NEAR(glm::dot(f.u(), f.v()), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(f.v()), 1.0f, 1e-6f);
  EXPECT_NEAR(-f.n().z, 1.0f, 1e-6f);  // looks along -n = +z
  EXPECT_NEAR(f.u().x, -1.0f, 1e-6f);  // u = up x n: right-handed, +z forward puts u at -x
}

TEST(Camera, CentrePixelOfOddImageLooksStraight) {
  const CameraFrame f(lookDownZ(), 3, 3);
  const Ray r = f.primary(1, 1);
  EXPECT_NEAR(r.dir.z, 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(r.tMin, 1.0f);
  EXPECT_FLOAT_EQ(r.tMax, 100.0f);
}

TEST(Camera, CornerPixelMatchesTheFormula) {
  // 90 degrees: tan(45) = 1. Pixel (0,0) of 4x2: sx = (2*0.5/4 - 1) = -0.75, sy = (1 - 0.5)*0.5.
  const CameraFrame f(lookDownZ(90.0f), 4, 2);
  const Ray r = f.primary(0, 0);
  const vec3 expect = glm::normalize(vec3(0, 0, 1) - 0.75f * f.u() + 0.25f * f.v());
  EXPECT_NEAR(glm::distance(r.dir, expect), 0.0f, 1e-6f);
  EXPECT_GT(r.dir.y, 0.0f);  // row 0 is the top
  EXPECT_GT(r.dir.x, 0.0f);  // left of the image is +x when u = -x
  // near/far are along the view axis: the slanted ray's interval is longer.
  EXPECT_NEAR(r.tMin, 1.0f / r.dir.z, 1e-5f);
}
