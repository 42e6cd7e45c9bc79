// Ray/sphere and ray/plane on known cases: hit, miss, tangent, inside, behind, grazing.
#include <gtest/gtest.h>

#include <random>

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

// Issue 12: precise spheres. stress_floor's floor (radius 1e6) in the eye-centred frame, the eye
// at the origin 3 above it; an ordinary unit sphere 10 away; the eye inside a sphere of radius 50.
namespace {
const dvec3 kFloorC(0.0, -1000003.0, 10.0);
constexpr double kFloorR = 1e6;

long double heightAboveFloor(const vec3& p) {
  const long double x = p.x - kFloorC.x, y = p.y - kFloorC.y, z = p.z - kFloorC.z;
  return std::sqrt(x * x + y * y + z * z) - kFloorR;
}

// The near root of |t d - c| = r for the float d as it is (not unit in long double), in long
// double.
long double nearRoot(const vec3& d) {
  const long double dx = d.x, dy = d.y, dz = d.z, cx = kFloorC.x, cy = kFloorC.y, cz = kFloorC.z;
  const long double a = dx * dx + dy * dy + dz * dz, b = dx * cx + dy * cy + dz * cz;
  const long double c = cx * cx + cy * cy + cz * cz - (long double)kFloorR * kFloorR;
  return c / (b + std::sqrt(b * b - a * c));
}

// Directions from the eye that look down at the floor, within 60 degrees of the view.
vec3 downward(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  return glm::normalize(vec3(u(rng), -0.05f - 0.5f * (u(rng) + 1.0f), 1.0f));
}
}  // namespace

TEST(PreciseSphere, ChosenForAHugeSphereNearTheEyeOnly) {
  EXPECT_TRUE(sphereNeedsDouble(kFloorC, kFloorR, dvec3(0.0)));
  EXPECT_FALSE(sphereNeedsDouble(dvec3(0, 0, 10), 1.0, dvec3(0.0)));
  EXPECT_FALSE(
      sphereNeedsDouble(dvec3(0, 0, 20), 50.0, dvec3(0.0)));  // eye inside, 30 from the wall
  EXPECT_FALSE(sphereNeedsDouble(dvec3(0, 0, 1e4), 1.0, dvec3(0.0)));  // small and far
  EXPECT_FALSE(
      sphereNeedsDouble(kFloorC, kFloorR, dvec3(0.0, 1e5, 0.0)));  // the floor seen from 1e5 up
}

TEST(PreciseSphere, DoubleTestIsFloatRoundingOfTheExactRoot) {
  std::mt19937 rng(12);
  double floatWorst = 0.0;
  const vec3 cf(kFloorC);
  for (int i = 0; i < 20000; ++i) {
    const vec3 d = downward(rng);
    const long double exact = nearRoot(d);
    const float t = intersectSphereDouble(vec3(0.0f), d, kFloorC, kFloorR, 0.0f, kInf);
    EXPECT_LE(std::fabs(t - exact), 0.5L * (std::nextafter(t, kInf) - t)) << i;
    const float tf = intersectSphere(vec3(0.0f), d, cf, float(kFloorR), 0.0f, kInf);
    floatWorst = std::max(floatWorst, double(std::fabs(tf - exact)));
  }
  EXPECT_GT(floatWorst, 1e-3);  // why the floor is precise: the float test is off by millimetres
  // Misses and the interval as the float forms: a ray looking up, a ray from inside.
  EXPECT_EQ(intersectSphereDouble(vec3(0.0f), vec3(0, 1, 0), kFloorC, kFloorR, 0.0f, kInf), kInf);
  EXPECT_EQ(intersectSphereDouble(vec3(0.0f), vec3(0, -1, 0), kFloorC, kFloorR, 0.0f, 3.0f), kInf);
  EXPECT_NEAR(intersectSphereDouble(vec3(0.0f), vec3(0, -1, 0), kFloorC, kFloorR, 0.0f, 3.5f),
              3.00005f, 1e-6f);
  EXPECT_EQ(intersectSphereDouble(vec3(0, -4, 0), vec3(0, -1, 0), kFloorC, kFloorR, 0.0f, kInf),
            1999999.0f);
}

// The offset of a precise sphere's hit follows its error bound: a shadow or reflection origin sits
// above the true surface (no self-hit in any direction of its hemisphere) by micrometres, not by
// the float centre's rounding that pbrt's reprojection lifts by (~0.1 for this floor).
TEST(PreciseSphere, OffsetLiftsByTheRaysRoundingOnly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  long double highest = 0;
  for (int i = 0; i < 5000; ++i) {
    Ray ray;
    ray.dir = downward(rng);
    const float t = intersectSphereDouble(ray.org, ray.dir, kFloorC, kFloorR, 0.0f, kInf);
    const vec3 p = ray.org + t * ray.dir;
    const vec3 n = glm::normalize(p - vec3(kFloorC));
    const vec3 o = offsetPreciseSphereOrigin(OffsetMethod::ErrorBound, p, n, 0.0f, ray, t);
    const long double h = heightAboveFloor(o);
    ASSERT_GT(h, 0.0L) << i;
    highest = std::max(highest, h);
    for (int k = 0; k < 8; ++k) {
      vec3 d = glm::normalize(vec3(u(rng), u(rng), u(rng)));
      if (glm::dot(d, n) < 0.0f) d = -d;
      EXPECT_EQ(intersectSphereDouble(o, d, kFloorC, kFloorR, 0.0f, kInf), kInf) << i << " " << k;
    }
  }
  EXPECT_LT(highest, 1e-4L);
  const vec3 p(0.0f, -3.0f, 10.0f), n(0, 1, 0);
  EXPECT_GT(
      heightAboveFloor(offsetHitOrigin(OffsetMethod::ErrorBound, p, n, 0.0f, vec3(kFloorC), 1e6f)),
      0.01L);
}
