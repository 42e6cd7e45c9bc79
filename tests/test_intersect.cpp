// Ray/sphere and ray/plane on known cases: hit, miss, tangent, inside, behind, grazing.
#include <gtest/gtest.h>

#include "core/intersect.h"
#include "core/offset.h"

using namespace tt;

namespace {
const vec3 kC(0.0f, 0.0f, 10.0f);
constexpr float kR = 2.0f;

float both(const vec3& o, const vec3& d, float tMin = 0.0f, float tMax = kInf) {
  const float a = intersectSphere(o, d, kC, kR, tMin, tMax);
  const float b = intersectSphereNaive(o, d, kC, kR, tMin, tMax);
  if (a == kInf) EXPECT_EQ(b, kInf);
  else EXPECT_NEAR(a, b, 1e-4f);
  return a;
}
}  // namespace

TEST(Sphere, HeadOnHitsNearSide) { EXPECT_FLOAT_EQ(both(vec3(0), vec3(0, 0, 1)), 8.0f); }

TEST(Sphere, MissesBeside) { EXPECT_EQ(both(vec3(3, 0, 0), vec3(0, 0, 1)), kInf); }

TEST(Sphere, TangentRayTouches) {
  const float t = both(vec3(2, 0, 0), vec3(0, 0, 1));
  EXPECT_NEAR(t, 10.0f, 1e-3f);
}

TEST(Sphere, StartInsideHitsFarSide) { EXPECT_FLOAT_EQ(both(kC, vec3(0, 0, 1)), 2.0f); }

TEST(Sphere, StartInsideBackwardsHitsFarSide) { EXPECT_FLOAT_EQ(both(kC, vec3(0, 0, -1)), 2.0f); }

TEST(Sphere, BehindTheRayIsMissed) { EXPECT_EQ(both(vec3(0, 0, 20), vec3(0, 0, 1)), kInf); }

TEST(Sphere, IntervalIsOpen) {
  EXPECT_EQ(both(vec3(0), vec3(0, 0, 1), 0.0f, 8.0f), kInf);      // tMax excludes the hit
  EXPECT_FLOAT_EQ(both(vec3(0), vec3(0, 0, 1), 8.5f, kInf), 12.0f);  // tMin skips the near root
}

TEST(Sphere, GrazingJustInsideAndOutside) {
  EXPECT_LT(both(vec3(1.999f, 0, 0), vec3(0, 0, 1)), kInf);
  EXPECT_EQ(both(vec3(2.001f, 0, 0), vec3(0, 0, 1)), kInf);
}

TEST(Sphere, RobustFormKeepsPrecisionFarAway) {
  // A small sphere far away: the naive b^2 - c loses every digit of the discriminant.
  const vec3 c(0, 0, 1e5f);
  const float t = intersectSphere(vec3(0.5f, 0, 0), vec3(0, 0, 1), c, 1.0f, 0.0f, kInf);
  EXPECT_NEAR(t, 1e5f - std::sqrt(0.75f), 0.02f);
}

TEST(Plane, HitFromEitherSide) {
  const vec3 p(0, -1, 0), n(0, 1, 0);
  EXPECT_FLOAT_EQ(intersectPlane(vec3(0), vec3(0, -1, 0), p, n, 0.0f, kInf), 1.0f);
  EXPECT_FLOAT_EQ(intersectPlane(vec3(0, -3, 0), vec3(0, 1, 0), p, n, 0.0f, kInf), 2.0f);
}

TEST(Plane, ParallelAndBehindMiss) {
  const vec3 p(0, -1, 0), n(0, 1, 0);
  EXPECT_EQ(intersectPlane(vec3(0), vec3(1, 0, 0), p, n, 0.0f, kInf), kInf);
  EXPECT_EQ(intersectPlane(vec3(0), vec3(0, 1, 0), p, n, 0.0f, kInf), kInf);
}

TEST(Offset, MovesOffTheSurfaceAlongTheNormal) {
  for (float scale : {0.01f, 1.0f, 1e3f, 1e5f}) {
    const vec3 p(scale, -scale, 0.5f * scale), n(0, 1, 0);
    const vec3 q = offsetRayOrigin(p, n);
    EXPECT_GT(q.y, p.y) << scale;
    EXPECT_EQ(q.x, p.x + 0.0f * n.x) << scale;
  }
}
