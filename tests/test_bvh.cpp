// Facts of the hand-written BVH itself: its shadow traversal stops early, its build statistics.
// Its answers against brute force, with every other backend, are in test_conformance.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "backends/backend.h"
#include "backends/thesis/bvh.h"
#include "conformance_support.h"

using namespace tt;
using tt::testing::randomScene;

TEST(Bvh, NonCastingSpheresDoNotOccludeAndShadowRaysStopEarly) {
  Scene s = randomScene(2000, 11, false);
  for (Sphere& sp : s.spheres) sp.castShadow = false;
  s.spheres[100].castShadow = true;
  Config c;
  c.set("hierarchy.type", "bvh");
  const auto b = makeBackend("thesis", s, c);
  Ray r;
  r.org = s.spheres[100].center - vec3(0.0f, 0.0f, 50.0f);
  r.dir = vec3(0.0f, 0.0f, 1.0f);
  uint32_t who = 0;
  EXPECT_TRUE(b->occluder(r, who));
  EXPECT_EQ(who, 100u);
  TraceCounters tc;
  r.org = s.spheres[100].center + vec3(0.0f, 0.0f, 10.0f);  // moving away from the caster
  r.tMax = 5.0f;
  b->occluded(r, &tc);
  EXPECT_LT(tc.objectTests, 100u) << "the BVH should test few spheres for a short shadow ray";
}

TEST(Bvh, BuildStatsAreReported) {
  const Scene s = randomScene(100000, 5, true);
  Config c;
  c.set("hierarchy.type", "bvh");
  const auto t0 = std::chrono::steady_clock::now();
  const auto b = makeBackend("thesis", s, c);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const BvhStats* st = bvhStatsOf(*b);
  ASSERT_NE(st, nullptr);
  EXPECT_GT(st->nodes, 100000u / 4 / 4);
  EXPECT_GT(st->bytes, 0u);
  EXPECT_LE(st->buildSeconds, secs);
  std::printf("[ figure   ] bvh over 100k spheres: build %.1f ms, %zu nodes, %zu leaves, depth %d, %.1f MB\n",
              st->buildSeconds * 1e3, st->nodes, st->leaves, st->depth, double(st->bytes) / 1e6);
  EXPECT_EQ(bvhStatsOf(*makeBackend("thesis", s, Config())), nullptr);
}
