// Shared by the tests that compare two renders of one scene: render with a list of
// "element.attribute=value" switches (through the Pipeline, as `twintrace render` does),
// and expect the same pixels, bit for bit, and the same counters.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "render/pipeline.h"
#include "util/strings.h"

namespace tt::testing {

// Not a setting: in a list of switches, renderWith shades each tile's pixels one by one from its
// batches (Pipeline::setShadeTilesPerPixel), the oracle the tile lanes must match bit for bit.
inline const std::string kShadeTilesPerPixel = "test: shade tiles per pixel";

inline Image renderWith(const Scene& scene, const std::vector<std::string>& sets, RenderStats& st) {
  Config config;
  bool perPixel = false;
  for (const std::string& set : sets) {
    if (set == kShadeTilesPerPixel) {
      perPixel = true;
      continue;
    }
    const auto kv = util::splitKeyValue(set);
    config.set(kv->key, kv->value);
  }
  Pipeline pipeline(scene, config);
  pipeline.setShadeTilesPerPixel(perPixel);
  return pipeline.render(&st);
}

// "a b c" from {"a", "b", "c"}, for messages.
inline std::string join(const std::vector<std::string>& v) { return util::join(v, " "); }

// Renders `sets + off` and `sets + on`; expects identical pixels and counters. The thesis BVH's
// packets count their tests per packet, not per ray, so with hierarchy.type=bvh the ray/object
// and ray/bound counts are not compared; every other backend must count the same tests.
inline void expectSameRender(const Scene& scene, const std::string& what, const std::vector<std::string>& sets,
                             const std::vector<std::string>& off, const std::vector<std::string>& on) {
  RenderStats one, many;
  std::vector<std::string> a0 = sets, b0 = sets;
  a0.insert(a0.end(), off.begin(), off.end());
  b0.insert(b0.end(), on.begin(), on.end());
  const Image a = renderWith(scene, a0, one);
  const Image b = renderWith(scene, b0, many);
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  size_t differ = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) differ += a.pixels()[i] != b.pixels()[i];
  EXPECT_EQ(differ, 0u) << what << ": pixels not bit-identical";
  EXPECT_EQ(one.primaryRays, many.primaryRays) << what;
  EXPECT_EQ(one.shadowRays, many.shadowRays) << what;
  EXPECT_EQ(one.shadowBlocked, many.shadowBlocked) << what;
  EXPECT_EQ(one.reflectionRays, many.reflectionRays) << what;
  EXPECT_EQ(one.shadowCacheHits, many.shadowCacheHits) << what;
  EXPECT_EQ(one.shadowCacheTests, many.shadowCacheTests) << what;
  EXPECT_EQ(one.skippedPixels, many.skippedPixels) << what;
  EXPECT_EQ(one.nonFinite, many.nonFinite) << what;
  const bool bvh = std::find(a0.begin(), a0.end(), "hierarchy.type=bvh") != a0.end();
  if (!bvh) {
    EXPECT_EQ(one.objectTests, many.objectTests) << what;
    EXPECT_EQ(one.boundTests, many.boundTests) << what;
  }
}

}  // namespace tt::testing
