// What the hand-written structures share (backends/common): the per-frame primary-ray structures
// of primary_frame.h. projectionextents.binned answers a primary tile from the extents binned per
// 16x16 screen tile, 16 rays at a time in SIMD lanes: every primary ray's hit is exactly the one
// Backend::intersect gives, on the thesis scenes, random spheres, and spheres behind, around and
// beside the eye; and the image is the BVH path's, bit for bit.
#include <gtest/gtest.h>

#include <initializer_list>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "backends/common/primary_frame.h"
#include "backends/table.h"
#include "render/camera.h"
#include "render_support.h"
#include "scene/loader.h"
#include "scene/random_scene.h"

using namespace tt;

namespace {

Scene thesisScene(const std::string& name) {
  return loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + name);
}

// The thesis backend on `scene` with the settings `kv`.
std::unique_ptr<Backend> thesisWith(const Scene& scene,
                                    std::initializer_list<std::pair<const char*, const char*>> kv) {
  Config config;
  for (const auto& [k, v] : kv) config.set(k, v);
  return makeBackend("thesis", scene, config);
}

// Spheres all around an eye at the origin looking down -z: some hold the eye, some cross the
// eye plane, some are behind it, some reach past the image's edges; a floor plane.
Scene aroundTheEye() {
  Scene s;
  s.materials.push_back(Material{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> pos(-20.0f, 20.0f), rad(0.3f, 6.0f);
  for (int i = 0; i < 400; ++i) {
    Sphere sp;
    sp.center = vec3(pos(rng), pos(rng), pos(rng));
    sp.radius = rad(rng);
    s.spheres.push_back(sp);
  }
  Sphere atEye;  // centred on the eye: every primary ray starts inside it
  atEye.center = vec3(0.0f);
  atEye.radius = 30.0f;
  s.spheres.push_back(atEye);
  Plane floor;
  floor.point = vec3(0.0f, -8.0f, 0.0f);
  floor.normal = vec3(0.0f, 1.0f, 0.0f);
  s.planes.push_back(floor);
  s.camera.eye = vec3(0.0f);
  s.camera.target = vec3(0.0f, 0.0f, -1.0f);
  s.camera.up = vec3(0.0f, 1.0f, 0.0f);
  s.camera.nearPlane = 0.0f;
  return s;
}

Scene sceneNamed(const std::string& name) {
  if (name == "random2000") return makeRandomScene(2000, 2, 7);
  if (name == "around_eye") return aroundTheEye();
  if (name == "around_eye_few") {  // few spheres: the eye's sphere and the floor decide most rays
    Scene s = aroundTheEye();
    s.spheres.erase(s.spheres.begin() + 40, s.spheres.end() - 1);
    return s;
  }
  return thesisScene(name + ".xml");
}

// An image size that is not a multiple of 16: the right and bottom tiles are partial.
constexpr int kWidth = 328, kHeight = 250;

class BinnedPrimary
    : public ::testing::TestWithParam<std::tuple<std::string, std::string, std::string>> {};

// Every primary ray of every tile, in the renderer's order (rows of the tile), as batches of
// several sizes (a whole tile, a row, a ray, sizes across rows): the binned answers against
// intersect() on the same backend, found, t and object alike.
TEST_P(BinnedPrimary, EveryPrimaryRayHitsWhatIntersectHits) {
  const auto& [sceneName, hierarchy, sorted] = GetParam();
  const Scene scene = sceneNamed(sceneName);
  Config config;
  config.set("hierarchy.type", hierarchy);
  config.set("projectionextents.value", "1");
  config.set("projectionextents.binned", "1");
  config.set("projectionextents.sorted", sorted);
  const auto backend = makeBackend("thesis", scene, config);
  const CameraFrame cam(scene.camera, kWidth, kHeight);
  const std::unique_ptr<FrameData> frame = backend->beginFrame(cam.view());
  const RayBatch batch{RayBatch::Kind::PrimaryTile, frame.get()};
  size_t rays = 0, hits = 0, wrong = 0;
  std::string first;
  for (int y0 = 0; y0 < kHeight; y0 += 16)
    for (int x0 = 0; x0 < kWidth; x0 += 16) {
      std::vector<Ray> tile;
      for (int y = y0; y < std::min(y0 + 16, kHeight); ++y)
        for (int x = x0; x < std::min(x0 + 16, kWidth); ++x) tile.push_back(cam.primary(x, y));
      const int n = int(tile.size());
      std::vector<Hit> want(size_t(n), Hit{-1.0f, 12345u});
      std::vector<char> wantFound(size_t(n), 0);
      for (int i = 0; i < n; ++i) {
        wantFound[size_t(i)] = backend->intersect(tile[size_t(i)], want[size_t(i)]);
        ++rays, hits += wantFound[size_t(i)];
      }
      for (int size : {n, 16, 1, 7, 40}) {
        for (int base = 0; base < n; base += size) {
          const int m = std::min(size, n - base);
          std::vector<Hit> got(size_t(m), Hit{-1.0f, 12345u});
          bool found[256];
          backend->intersectMany(tile.data() + base, got.data(), found, m, batch);
          for (int i = 0; i < m; ++i) {
            const Hit& w = want[size_t(base + i)];
            const bool wf = wantFound[size_t(base + i)] != 0;
            const bool same =
                found[i] == wf && got[size_t(i)].t == w.t && got[size_t(i)].object == w.object;
            if (!same && wrong++ == 0)
              first = "tile (" + std::to_string(x0) + "," + std::to_string(y0) + ") ray " +
                      std::to_string(base + i) + ": got " + std::to_string(found[i]) + " t " +
                      std::to_string(got[size_t(i)].t) + " object " +
                      std::to_string(got[size_t(i)].object) + ", intersect " + std::to_string(wf) +
                      " t " + std::to_string(w.t) + " object " + std::to_string(w.object);
          }
        }
      }
    }
  EXPECT_EQ(wrong, 0u) << first;
  EXPECT_GT(hits, rays / 20) << "the test's rays should hit something";
}

INSTANTIATE_TEST_SUITE_P(Scenes, BinnedPrimary,
                         ::testing::Combine(::testing::Values("scene1", "scene2", "scene3",
                                                              "random2000", "around_eye",
                                                              "around_eye_few"),
                                            ::testing::Values("bvh", "none"),
                                            ::testing::Values("0", "1")),
                         [](const auto& p) {
                           return std::get<0>(p.param) + "_" + std::get<1>(p.param) +
                                  (std::get<2>(p.param) == "1" ? "_sorted" : "");
                         });

// The rows of an aligned tile are answered in lanes; rays over two bins, or not from the eye,
// are left to the one-by-one path (which gives the same hits).
TEST(BinnedPrimary, AlignedRowsGoThroughTheLanes) {
  const Scene scene = thesisScene("scene3.xml");
  const auto backend =
      thesisWith(scene, {{"projectionextents.value", "1"}, {"projectionextents.binned", "1"}});
  const CameraFrame cam(scene.camera, 640, 480);
  const std::unique_ptr<FrameData> frame = backend->beginFrame(cam.view());
  const auto* pf = dynamic_cast<const PrimaryFrame*>(frame.get());
  ASSERT_NE(pf, nullptr);
  Hit hits[16];
  bool found[16];
  int inLanes = 0, rows = 0;
  for (int y = 0; y < 480; y += 7)
    for (int x0 = 0; x0 < 640; x0 += 16) {
      Ray row[16];
      for (int i = 0; i < 16; ++i) row[i] = cam.primary(x0 + i, y);
      inLanes += pf->binnedPacket(row, hits, found, 16, nullptr), ++rows;
    }
  EXPECT_EQ(inLanes, rows);
  Ray across[16], moved[16];
  for (int i = 0; i < 16; ++i) {
    across[i] = cam.primary(8 + i, 100);  // pixels 8..23: two bins
    moved[i] = cam.primary(16 + i, 100);
    moved[i].org.x += 1.0f;
  }
  EXPECT_FALSE(pf->binnedPacket(across, hits, found, 16, nullptr));
  EXPECT_FALSE(pf->binnedPacket(moved, hits, found, 16, nullptr));
  EXPECT_FALSE(pf->binnedPacket(moved + 15, hits, found, 1, nullptr));
}

// §3.1 on the BVH: a primary tile's packet answers with the frame's per-sphere terms only when
// all its rays start at the eye; a packet with one ray moved off it (or all) gets the per-ray
// hits all the same.
TEST(PrimaryTerms, PacketsOffTheEyeGetThePerRayHits) {
  const Scene scene = thesisScene("scene3.xml");
  const auto backend = thesisWith(scene, {{"hierarchy.type", "bvh"}, {"primary.precompute", "1"}});
  const CameraFrame cam(scene.camera, 160, 120);
  const std::unique_ptr<FrameData> frame = backend->beginFrame(cam.view());
  ASSERT_NE(dynamic_cast<const PrimaryFrame*>(frame.get()), nullptr);
  int hit = 0;
  for (int moved : {0, 1, 16})  // rays moved off the eye: none, the eighth, every one
    for (int y = 0; y < 120; y += 3)
      for (int x0 = 0; x0 < 160; x0 += 16) {
        Ray row[16];
        Hit got[16], want[16];
        bool found[16];
        for (int i = 0; i < 16; ++i) {
          row[i] = cam.primary(x0 + i, y);
          if (moved == 16 || (moved == 1 && i == 7)) row[i].org += vec3(0.6f, -0.3f, 0.2f);
        }
        backend->intersectMany(row, got, found, 16, {RayBatch::Kind::PrimaryTile, frame.get()});
        for (int i = 0; i < 16; ++i) {
          const bool f = backend->intersect(row[i], want[i]);
          ASSERT_EQ(found[i], f) << moved << " " << x0 + i << "," << y;
          if (!f) continue;
          ++hit;
          ASSERT_TRUE(got[i].t == want[i].t && got[i].object == want[i].object)
              << moved << " " << x0 + i << "," << y;
        }
      }
  EXPECT_GT(hit, 1000);
}

// projectionextents.binned=auto bins a frame only when the scene has at most a sixteenth as many
// spheres as the frame has pixels; otherwise the BVH's packets answer, with the same hits.
TEST(BinnedPrimary, AutoBinsOnlyWhileTheyPay) {
  const Scene scene = makeRandomScene(2000, 2, 7);
  Config config;
  config.set("hierarchy.type", "bvh");
  config.set("projectionextents.value", "1");
  config.set("projectionextents.binned", "auto");
  const auto backend = makeBackend("thesis", scene, config);
  for (const auto& [w, h, binned] :
       {std::tuple{64, 48, false}, std::tuple{kWidth, kHeight, true}}) {
    const CameraFrame cam(scene.camera, w, h);
    const std::unique_ptr<FrameData> frame = backend->beginFrame(cam.view());
    EXPECT_EQ(dynamic_cast<const PrimaryFrame*>(frame.get()) != nullptr, binned) << w << "x" << h;
    Ray row[16];
    Hit got[16], want[16];
    bool found[16];
    for (int y = 0; y < h; y += 5)
      for (int x0 = 0; x0 + 16 <= w; x0 += 16) {
        for (int i = 0; i < 16; ++i) row[i] = cam.primary(x0 + i, y);
        backend->intersectMany(row, got, found, 16, {RayBatch::Kind::PrimaryTile, frame.get()});
        for (int i = 0; i < 16; ++i) {
          want[i] = Hit{-1.0f, 12345u};
          const bool f = backend->intersect(row[i], want[i]);
          ASSERT_EQ(found[i], f);
          if (f) {
            ASSERT_TRUE(got[i].t == want[i].t && got[i].object == want[i].object)
                << x0 + i << "," << y;
          }
        }
      }
  }
}

// §6.1 follows the path it replaces: on the BVH (packets) its extents are binned in lanes with
// projectionextents.binned left at 0 (or left to the packets where the bins do not pay); on the
// flat baseline they stay ray by ray. The image is the BVH path's either way.
TEST(BinnedPrimary, ExtentsOnTheBvhRunInLanes) {
  const auto frameOf = [](const Scene& scene, const char* hierarchy, int w, int h) {
    Config config;
    config.set("hierarchy.type", hierarchy);
    config.set("projectionextents.value", "1");
    const auto backend = makeBackend("thesis", scene, config);
    const std::unique_ptr<FrameData> frame =
        backend->beginFrame(CameraFrame(scene.camera, w, h).view());
    const auto* pf = dynamic_cast<const PrimaryFrame*>(frame.get());
    return pf ? (pf->binnedOn() ? std::string("binned") : std::string("rays"))
              : std::string("packets");
  };
  const Scene scene3 = thesisScene("scene3.xml"), many = makeRandomScene(2000, 2, 7);
  EXPECT_EQ(frameOf(scene3, "bvh", 640, 480), "binned");
  EXPECT_EQ(frameOf(scene3, "none", 640, 480), "rays");
  EXPECT_EQ(frameOf(many, "bvh", 64, 48), "packets");  // 2000 spheres > 64*48/16
  EXPECT_EQ(frameOf(many, "none", 64, 48), "rays");
  const std::vector<std::string> bvh = {"hierarchy.type=bvh", "resolution.width=160",
                                        "resolution.height=120"};
  for (const char* name : {"scene1.xml", "scene3.xml", "scene3_close.xml"})
    tt::testing::expectSameRender(thesisScene(name), name, bvh, {}, {"projectionextents.value=1"});
}

// The image under the binned extents is the BVH path's (preset fast) bit for bit, sorted or not.
TEST(BinnedPrimary, ImageEqualsTheBvhPath) {
  const std::vector<std::string> fast = {"hierarchy.type=bvh", "light.rangechecking=1",
                                         "camera.steps=1", "resolution.width=320",
                                         "resolution.height=240"};
  for (const char* name : {"scene1.xml", "scene2.xml", "scene3.xml"}) {
    const Scene scene = thesisScene(name);
    for (const char* sorted : {"projectionextents.sorted=0", "projectionextents.sorted=1"})
      tt::testing::expectSameRender(
          scene, std::string(name) + " " + sorted, fast, {},
          {"projectionextents.value=1", "projectionextents.binned=1", sorted});
  }
}

}  // namespace
