// Facts of the hand-written BVH itself: its shadow traversal stops early, its build statistics,
// its tree is valid (every sphere in exactly one leaf, every box holds what is below it) and the
// same on any thread count; its packets answer a frame's secondary rays as its single-ray
// traversals do. Its answers against brute force, with every other backend, are in
// test_conformance.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#ifndef TT_TSAN
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#endif

#include "backends/table.h"
#include "backends/thesis/bvh.h"
#include "backends/thesis/bvh_build.h"
#include "conformance_support.h"
#include "core/bounds.h"
#include "rays_support.h"
#include "render/camera.h"
#include "render/surfaces.h"
#include "render_support.h"
#include "scene/loader.h"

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
  std::printf(
      "[ figure   ] bvh over 100k spheres: build %.1f ms, %zu nodes, %zu leaves, depth %d, %.1f "
      "MB\n",
      st->buildSeconds * 1e3, st->nodes, st->leaves, st->depth, double(st->bytes) / 1e6);
  EXPECT_EQ(bvhStatsOf(*makeBackend("thesis", s, Config())), nullptr);
}

namespace {

std::vector<SphereData> spheresOf(const Scene& s) {
  std::vector<SphereData> out;
  for (const Sphere& sp : s.spheres) out.push_back({sp.center, sp.radius});
  return out;
}

Aabb childBox(const bvh::Node4& n, int c) {
  return Aabb{vec3(n.b[0][c], n.b[1][c], n.b[2][c]), vec3(n.b[3][c], n.b[4][c], n.b[5][c])};
}

bool contains(const Aabb& outer, const Aabb& inner) {
  return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
         outer.hi.x >= inner.hi.x && outer.hi.y >= inner.hi.y && outer.hi.z >= inner.hi.z;
}

// Walks the tree from the root: each node reached once, each sphere in exactly one leaf (and
// `order` a permutation), every child box holding the boxes of everything below it, leaves of
// 1..kMaxLeaf spheres, used children before empty ones (the packet traversal stops at the first
// empty one), the depth as reported. Returns the number of failures (each also reported).
int checkTree(const bvh::Tree& t, const std::vector<SphereData>& spheres) {
  int failures = 0;
  auto fail = [&](const std::string& what) {
    if (++failures <= 5) ADD_FAILURE() << what;
  };
  const size_t n = spheres.size();
  if (t.order.size() != n) fail("order has " + std::to_string(t.order.size()) + " entries");
  std::vector<int> inLeaf(n, 0), isOrdered(n, 0), reached(t.nodes.size(), 0);
  for (uint32_t id : t.order)
    if (id < n) ++isOrdered[id];
  size_t leaves = 0;
  int depth = 0;
  std::function<void(uint32_t, int)> visit = [&](uint32_t node, int level) {
    depth = std::max(depth, level);
    if (node >= t.nodes.size() || reached[node]++)
      return fail("node " + std::to_string(node) + " reached twice or out of range");
    const bvh::Node4& nd = t.nodes[node];
    bool seenEmpty = false;
    for (int c = 0; c < 4; ++c) {
      const uint32_t code = nd.child[c];
      if (code == bvh::kEmpty) {
        seenEmpty = true;
        if (!(nd.b[0][c] == kInf && nd.b[3][c] == -kInf)) fail("an empty child has a box");
        continue;
      }
      if (seenEmpty) fail("a child after an empty one");
      const Aabb box = childBox(nd, c);
      if (bvh::isLeaf(code)) {
        ++leaves;
        const uint32_t s0 = bvh::leafStart(code), cnt = bvh::leafCount(code);
        if (cnt < 1 || cnt > bvh::kMaxLeaf || s0 + cnt > n) {
          fail("leaf of " + std::to_string(cnt) + " at " + std::to_string(s0));
          continue;
        }
        for (uint32_t k = s0; k < s0 + cnt; ++k) {
          ++inLeaf[k];
          const SphereData& sp = spheres[t.order[k]];
          if (!contains(box, sphereBox(sp.center, sp.radius))) fail("a leaf box misses its sphere");
        }
      } else {
        if (code <= node) fail("a child index not after its parent");
        if (code < t.nodes.size()) {
          const bvh::Node4& kid = t.nodes[code];
          for (int g = 0; g < 4; ++g)
            if (kid.child[g] != bvh::kEmpty && !contains(box, childBox(kid, g)))
              fail("a box misses a box below it");
        }
        visit(code, level + 1);
      }
    }
  };
  if (n > 0) visit(0, 1);
  for (size_t i = 0; i < n; ++i) {
    if (inLeaf[i] != 1)
      fail("leaf slot " + std::to_string(i) + " in " + std::to_string(inLeaf[i]) + " leaves");
    if (isOrdered[i] != 1)
      fail("sphere " + std::to_string(i) + " " + std::to_string(isOrdered[i]) + " times in order");
  }
  for (size_t i = 0; i < reached.size(); ++i)
    if (reached[i] != 1) fail("node " + std::to_string(i) + " unreachable");
  if (leaves != t.leaves)
    fail("leaves " + std::to_string(leaves) + " vs reported " + std::to_string(t.leaves));
  if (depth != t.depth)
    fail("depth " + std::to_string(depth) + " vs reported " + std::to_string(t.depth));
  return failures;
}

bool sameTree(const bvh::Tree& a, const bvh::Tree& b) {
  if (a.nodes.size() != b.nodes.size() || a.order != b.order || a.depth != b.depth ||
      a.leaves != b.leaves)
    return false;
  for (size_t i = 0; i < a.nodes.size(); ++i)  // field by field: Node4 has padding
    for (int c = 0; c < 4; ++c) {
      if (a.nodes[i].child[c] != b.nodes[i].child[c]) return false;
      for (int r = 0; r < 6; ++r)
        if (std::memcmp(&a.nodes[i].b[r][c], &b.nodes[i].b[r][c], sizeof(float)) != 0) return false;
    }
  return true;
}

}  // namespace

// Sizes around the builder's thresholds: a leaf root, small trees, one past the serial/parallel
// split (4096) and one past the parallel binning (2^17); clustered and coincident spheres too.
TEST(Bvh, TreeIsValid) {
  for (int n : {1, 2, 5, 17, 1000, 5000, 140000}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<SphereData> spheres = spheresOf(randomScene(n, 3 + n, false));
    const bvh::Tree t = bvh::buildTree(spheres);
    EXPECT_EQ(checkTree(t, spheres), 0);
    EXPECT_GT(t.nodes.size(), size_t(n) / 4 / bvh::kMaxLeaf);
  }
  std::vector<SphereData> same(3000, SphereData{vec3(1.0f, 2.0f, 3.0f), 1.0f});  // one centroid
  for (size_t i = 0; i < same.size(); i += 3) same[i].center.x += float(i % 2);  // and a second
  EXPECT_EQ(checkTree(bvh::buildTree(same), same), 0);
  EXPECT_TRUE(bvh::buildTree({}).nodes.empty());
}

namespace {

// n random spheres, all but every 16th pulled into a cluster 1000 times smaller: the top nodes
// split unevenly (one side far smaller than the other, in the parallel partition too).
std::vector<SphereData> clusteredSpheres(int n, uint64_t seed) {
  std::vector<SphereData> s = spheresOf(randomScene(n, seed, false));
  const vec3 c0 = s[0].center;
  for (size_t i = 0; i < s.size(); ++i)
    if (i % 16 != 0) {
      s[i].center = c0 + (s[i].center - c0) * 1e-3f;
      s[i].radius *= 1e-3f;
    }
  return s;
}

}  // namespace

// The tree (nodes, boxes, leaf order) is the same whatever the number of threads builds it: the
// image then cannot depend on it either. Above every parallel threshold (binning, partition: 2^17
// spheres; collapse), on random and on clustered spheres.
TEST(Bvh, BuildIsTheSameOnAnyThreadCount) {
  for (const std::vector<SphereData>& spheres :
       {spheresOf(randomScene(150000, 21, false)), clusteredSpheres(200000, 22)}) {
    SCOPED_TRACE("n = " + std::to_string(spheres.size()));
    auto buildOn = [&](int threads) {
      bvh::Tree t;
#ifdef TT_TSAN
      (void)threads;  // the TSan build forks on std::thread, whatever the count
      t = bvh::buildTree(spheres);
#else
      const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);  // > cores
      tbb::task_arena(threads).execute([&] { t = bvh::buildTree(spheres); });
#endif
      return t;
    };
    const bvh::Tree one = buildOn(1);
    EXPECT_EQ(checkTree(one, spheres), 0);
    for (int threads : {2, 8})
      EXPECT_TRUE(sameTree(one, buildOn(threads))) << threads << " threads";
  }
}

// The partitions the build may use (the block partition, the parallel one at every node size, the
// build's own choice) leave the tree std::partition leaves (Partition::Reference, the build as it
// was first written): every node, box and the leaf order the same, so the same images. Random,
// clustered and coincident spheres, small and above the parallel thresholds.
TEST(Bvh, EveryPartitionBuildsTheReferenceTree) {
  std::vector<SphereData> same(20000, SphereData{vec3(1.0f, 2.0f, 3.0f), 1.0f});
  for (size_t i = 0; i < same.size(); i += 3) same[i].center.x += float(i % 2);
  for (const std::vector<SphereData>& spheres :
       {spheresOf(randomScene(1000, 31, false)), spheresOf(randomScene(150000, 32, false)),
        clusteredSpheres(200000, 33), same}) {
    SCOPED_TRACE("n = " + std::to_string(spheres.size()));
    const bvh::Tree reference = bvh::buildTree(spheres, bvh::Partition::Reference);
    EXPECT_EQ(checkTree(reference, spheres), 0);
    for (bvh::Partition p : {bvh::Partition::Block, bvh::Partition::Parallel, bvh::Partition::Auto})
      EXPECT_TRUE(sameTree(reference, bvh::buildTree(spheres, p))) << "partition " << int(p);
  }
}

namespace {

// A frame's secondary rays as the renderer makes them (width x height primary rays through `b`):
// from each hit's offset point (surfacePointsInto) a shadow ray to every light, light by light
// (a tile's shadow batch), and the reflection ray; and the same from the hit point itself
// (origins on the surface, tMin 0), and shadow rays whose tMax is exactly the primary hit's t.
struct SecondaryRays {
  std::vector<Ray> shadow, reflection;
};

SecondaryRays secondaryRays(const Backend& b, const Scene& s, int width, int height) {
  const CameraFrame cam(s.camera, width, height);
  std::vector<Ray> primary;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) primary.push_back(cam.primary(x, y));
  std::vector<Hit> hits(primary.size());
  std::vector<uint8_t> found(primary.size());
  for (size_t i = 0; i < primary.size(); ++i) found[i] = b.intersect(primary[i], hits[i]);
  std::vector<SurfacePoint> sps(primary.size());
  std::unique_ptr<bool[]> fb(new bool[primary.size()]);
  for (size_t i = 0; i < primary.size(); ++i) fb[i] = found[i] != 0;
  surfacePointsInto(s, SphereMethod::Robust, OffsetMethod::ErrorBound, 1e-3f, primary.data(),
                    hits.data(), fb.get(), int(primary.size()), sps.data());
  SecondaryRays out;
  std::vector<vec3> lights;
  for (const Light& l : s.lights) lights.push_back(l.position);
  if (lights.empty()) lights.push_back(s.camera.eye + vec3(30.0f, 80.0f, -20.0f));
  for (const vec3& light : lights)
    for (bool onSurface : {false, true})
      for (size_t i = 0; i < primary.size(); ++i) {
        if (!found[i]) continue;
        Ray r;
        r.org = onSurface ? sps[i].p : sps[i].leave;
        const vec3 d = light - r.org;
        r.tMax = glm::length(d);
        r.dir = d / r.tMax;
        out.shadow.push_back(r);
      }
  for (size_t i = 0; i < primary.size(); ++i) {
    if (!found[i]) continue;
    Ray r;
    r.org = sps[i].leave;
    r.dir = glm::normalize(glm::reflect(primary[i].dir, sps[i].normal));
    out.reflection.push_back(r);
    r.org = sps[i].p;
    out.reflection.push_back(r);
    Ray back = primary[i];  // tMax exactly at the hit: blocked by nothing there (open interval)
    back.tMax = hits[i].t;
    out.shadow.push_back(back);
  }
  return out;
}

// occludedMany and intersectMany (an incoherent batch) over the rays in batches of varied sizes
// (full packets, partial ones, single rays) against occluded and intersect ray by ray: the same
// answers, bit for bit (t, object).
void expectBatchesEqualSingleRays(const Backend& b, const std::vector<Ray>& shadow,
                                  const std::vector<Ray>& reflection, const std::string& what) {
  const int sizes[] = {256, 37, 16, 1, 100, 15, 17};
  size_t blockedCount = 0, differ = 0;
  for (size_t i = 0, k = 0; i < shadow.size(); ++k) {
    const int n = int(std::min<size_t>(size_t(sizes[k % 7]), shadow.size() - i));
    bool blocked[256];
    b.occludedMany(shadow.data() + i, blocked, n);
    for (int j = 0; j < n; ++j) {
      const bool want = b.occluded(shadow[i + size_t(j)]);
      blockedCount += want;
      if (blocked[j] != want && ++differ <= 5)
        ADD_FAILURE() << what << ": shadow ray " << i + size_t(j);
    }
    i += size_t(n);
  }
  EXPECT_GT(blockedCount, 0u) << what;
  EXPECT_LT(blockedCount, shadow.size()) << what;
  size_t foundCount = 0;
  for (size_t i = 0, k = 0; i < reflection.size(); ++k) {
    const int n = int(std::min<size_t>(size_t(sizes[k % 7]), reflection.size() - i));
    const Hit untouched{-1.0f, 12345u};
    std::vector<Hit> hits(size_t(n), untouched);
    bool found[256];
    b.intersectMany(reflection.data() + i, hits.data(), found, n, RayBatch{});
    for (int j = 0; j < n; ++j) {
      Hit want = untouched;
      const bool f = b.intersect(reflection[i + size_t(j)], want);
      foundCount += f;
      const bool same =
          found[j] == f &&
          std::bit_cast<uint32_t>(hits[size_t(j)].t) == std::bit_cast<uint32_t>(want.t) &&
          hits[size_t(j)].object == want.object;
      if (!same && ++differ <= 5)
        ADD_FAILURE() << what << ": reflection ray " << i + size_t(j) << " t " << hits[size_t(j)].t
                      << " vs " << want.t << ", object " << hits[size_t(j)].object << " vs "
                      << want.object;
    }
    i += size_t(n);
  }
  EXPECT_GT(foundCount, 0u) << what;
  EXPECT_EQ(differ, 0u) << what;
}

}  // namespace

// The packets' answers (shadow16, packet16: 16-lane sphere and plane tests) against the single-ray
// traversals, on the secondary rays of the thesis scenes and scenes with precise spheres, and on
// random sphere fields with rays at the float test's edges.
TEST(Bvh, SecondaryRayBatchesEqualSingleRays) {
  Config c;
  c.set("hierarchy.type", "bvh");
  for (const char* name :
       {"scene1.xml", "scene2.xml", "scene3.xml", "stress_floor.xml", "stress_touching.xml",
        "stress_grazing.xml", "stress_inside.xml", "stress_far.xml", "light_among.xml"}) {
    const Scene s = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    const auto b = makeBackend("thesis", s, c);
    const SecondaryRays rays = secondaryRays(*b, s, 80, 60);
    expectBatchesEqualSingleRays(*b, rays.shadow, rays.reflection, name);
  }
  for (unsigned seed : {1u, 2u}) {
    const Scene s = randomScene(seed == 1 ? 3000 : 200, seed);
    for (const char* method : {"robust", "naive"}) {
      Config m = c;
      m.set("intersect.method", method);
      const auto b = makeBackend("thesis", s, m);
      SecondaryRays rays = secondaryRays(*b, s, 64, 48);
      const std::vector<Ray> edge = tt::testing::edgeRays(s, 4000, seed);
      rays.shadow.insert(rays.shadow.end(), edge.begin(), edge.end());
      rays.reflection.insert(rays.reflection.end(), edge.begin(), edge.end());
      expectBatchesEqualSingleRays(*b, rays.shadow, rays.reflection,
                                   "random " + std::to_string(seed) + " " + method);
    }
  }
}

// The thesis's per-frame primary switches on top of the BVH (issue 20): §3.1's sphere terms and
// §5.3's culling answer the primary tiles in the BVH's own packets, not in the frame's loop over
// every visible sphere. The same image bit for bit, and no more ray/object tests than without
// the switch (the loop made 34x more on scene 3).
TEST(Bvh, ThePrimarySwitchesRunOnItsPackets) {
  const std::vector<std::string> fast = {"hierarchy.type=bvh", "camera.steps=1",
                                         "resolution.width=160", "resolution.height=120"};
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml"}) {
    const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
    RenderStats base;
    tt::testing::renderWith(scene, fast, base);
    for (const std::vector<std::string>& on :
         {std::vector<std::string>{"primary.precompute=1"},
          std::vector<std::string>{"viewfrustumculling.use=1"},
          std::vector<std::string>{"primary.precompute=1", "viewfrustumculling.use=1"}}) {
      const std::string what =
          std::string(name) + " " + on.front() + (on.size() > 1 ? " + vfc" : "");
      tt::testing::expectSameRender(scene, what, fast, {}, on);
      std::vector<std::string> sets = fast;
      sets.insert(sets.end(), on.begin(), on.end());
      RenderStats st;
      tt::testing::renderWith(scene, sets, st);
      EXPECT_LE(st.objectTests, base.objectTests) << what;
    }
  }
}
