// Whole images: thesis vs embree on the three thesis scenes, and thread-count independence.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/pipeline.h"
#include "render/surfaces.h"
#include "scene/loader.h"
#include "scene/presets.h"

using namespace tt;

namespace {

struct PixelDiff {
  int over = 0;  // pixels with a channel differing by more than 1/255
  float maxError = 0.0f;
};

PixelDiff compare(const Image& a, const Image& b) {
  PixelDiff d;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const Color e =
        glm::abs(glm::clamp(a.pixels()[i], 0.0f, 1.0f) - glm::clamp(b.pixels()[i], 0.0f, 1.0f));
    const float m = std::max(e.r, std::max(e.g, e.b));
    d.maxError = std::max(d.maxError, m);
    d.over += m > 1.0f / 255.0f;
  }
  return d;
}

Image renderWith(const std::string& sceneFile, const std::string& backend, int threads,
                 RenderStats* stats = nullptr) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + sceneFile);
  Config config;
  config.set("threads.value", std::to_string(threads));
  config.set("backend.name", backend);
  return Pipeline(scene, config).render(stats);
}

}  // namespace

class ThesisScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ThesisScene, EmbreeImageEqualsHandWritten) {
  RenderStats st;
  const Image a = renderWith(GetParam(), "thesis", 0, &st);
  const Image b = renderWith(GetParam(), "embree", 0);
  const PixelDiff d = compare(a, b);
  const int pixels = a.width() * a.height();
  std::printf("[ figure   ] %s: thesis vs embree: %d of %d pixels over 1/255, max error %.5f\n",
              GetParam().c_str(), d.over, pixels, d.maxError);
  EXPECT_LE(d.over, pixels / 10000);  // DESIGN.md: at most 0.01% of pixels over 1/255
  EXPECT_EQ(st.nonFinite, 0u);
  EXPECT_EQ(st.primaryRays, uint64_t(pixels));
  EXPECT_GT(st.shadowRays, 0u);
}

TEST_P(ThesisScene, ImageIsTheSameOnAnyThreadCount) {
  const Image one = renderWith(GetParam(), "thesis", 1);
  const Image two = renderWith(GetParam(), "thesis", 2);
  EXPECT_EQ(one.pixels(), two.pixels());
}

TEST_P(ThesisScene, ImageIsLitAndNotEmpty) {
  const Image img = renderWith(GetParam(), "embree", 0);
  double sum = 0.0;
  for (const Color& c : img.pixels()) sum += c.r + c.g + c.b;
  EXPECT_GT(sum / img.pixels().size(), 0.15);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ThesisScene,
                         ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml"),
                         [](const auto& p) { return p.param.substr(0, 6); });

// The tile's surface points in SoA lanes (render/surfaces.h) against one point at a time, bit for
// bit: point, normal, offset origin, object and material of every primary hit and of every
// reflected hit, on the thesis scenes and the stress scenes (far, grazing, inside, touching), for
// each offset method.
class SurfaceLanes : public ::testing::TestWithParam<std::string> {};

TEST_P(SurfaceLanes, EqualOnePointAtATime) {
  const Scene file = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/" + GetParam());
  const Pipeline pipeline(file, Config{});
  const Scene& scene = pipeline.scene();
  const CameraFrame cam(scene.camera, 61, 47);  // odd sizes: partly filled lane chunks
  std::vector<Ray> rays;
  for (int y = 0; y < 47; ++y)
    for (int x = 0; x < 61; ++x) rays.push_back(cam.primary(x, y));
  const auto same = [](const vec3& a, const vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (OffsetMethod m :
       {OffsetMethod::ErrorBound, OffsetMethod::IntegerUlp, OffsetMethod::Epsilon}) {
    std::vector<Ray> current = rays;
    for (int bounce = 0; bounce < 2; ++bounce) {
      const size_t count = current.size();
      const int n = int(count);
      std::vector<Hit> hits(count);
      std::unique_ptr<bool[]> found(new bool[count]);
      int hitCount = 0;
      for (int i = 0; i < n; ++i)
        hitCount += found[size_t(i)] =
            pipeline.backend().intersect(current[size_t(i)], hits[size_t(i)]);
      ASSERT_GT(hitCount, 0);
      std::vector<SurfacePoint> lanes(count), single(count);
      surfacePointsInto(scene, SphereMethod::Robust, m, 1e-3f, current.data(), hits.data(),
                        found.get(), n, lanes.data());
      std::vector<Ray> next;
      for (int i = 0; i < n; ++i) {
        if (!found[size_t(i)]) continue;
        surfacePointInto(scene, SphereMethod::Robust, m, 1e-3f, current[size_t(i)], hits[size_t(i)],
                         single[size_t(i)]);
        const SurfacePoint &a = lanes[size_t(i)], &b = single[size_t(i)];
        ASSERT_TRUE(same(a.p, b.p) && same(a.normal, b.normal) && same(a.leave, b.leave))
            << GetParam() << " point " << i << " bounce " << bounce;
        ASSERT_EQ(a.object, b.object);
        ASSERT_EQ(a.material, b.material);
        Ray r;
        r.org = b.leave;
        r.dir = glm::normalize(glm::reflect(current[size_t(i)].dir, b.normal));
        next.push_back(r);
      }
      current = next;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SurfaceLanes,
                         ::testing::Values("scene1.xml", "scene2.xml", "scene3.xml",
                                           "stress_far.xml", "stress_grazing.xml",
                                           "stress_inside.xml", "stress_touching.xml",
                                           "stress_floor.xml"));

// camera.steps' tile rays (all rows side by side, then transposed) against the rows added one
// after another: the same additions in double per row, so the same rays bit for bit, on tiles
// of every height from 1 to 16, whole (16 wide) and 13 and 3 wide (not a multiple of the lanes).
TEST(Render, SteppedTileRaysAreTheRowByRowSums) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  const CameraFrame cam(scene.camera, 163, 117);
  const auto bits = [](const Ray& r) {
    return std::vector<uint32_t>{std::bit_cast<uint32_t>(r.org.x), std::bit_cast<uint32_t>(r.org.y),
                                 std::bit_cast<uint32_t>(r.org.z), std::bit_cast<uint32_t>(r.dir.x),
                                 std::bit_cast<uint32_t>(r.dir.y), std::bit_cast<uint32_t>(r.dir.z),
                                 std::bit_cast<uint32_t>(r.tMin),  std::bit_cast<uint32_t>(r.tMax)};
  };
  for (int h = 1; h <= 16; ++h)
    for (const int x0 : {0, 147, 150, 160}) {
      const int y0 = 100, x1 = std::min(x0 + 16, 163), y1 = std::min(y0 + h, 117);
      alignas(64) float rx[256], ry[256], rz[256];
      int n = 0;
      const dvec3 right = cam.rightStep(), down = cam.downStep();
      for (int y = y0; y < y1; ++y) {
        dvec3 raw = cam.topLeft() + double(y) * down + double(x0) * right;
        for (int x = x0; x < x1; ++x, raw += right, ++n)
          rx[n] = float(raw.x), ry[n] = float(raw.y), rz[n] = float(raw.z);
      }
      for (int k = n; k < 256; ++k) rx[k] = ry[k] = 0.0f, rz[k] = 1.0f;
      std::vector<Ray> want(256), got(256);
      cam.raysAlong(rx, ry, rz, n, want.data());
      ASSERT_EQ(tileRays(cam, true, x0, y0, x1, y1, got.data()), n);
      for (int k = 0; k < n; ++k)
        EXPECT_EQ(bits(got[size_t(k)]), bits(want[size_t(k)]))
            << "h " << h << " x0 " << x0 << " ray " << k;
      ASSERT_EQ(tileRays(cam, false, x0, y0, x1, y1, got.data()), n);  // the per-pixel formula
      for (int k = 0; k < n; ++k)
        EXPECT_EQ(bits(got[size_t(k)]), bits(cam.primary(x0 + k % (x1 - x0), y0 + k / (x1 - x0))));
    }
}

// The time split (tile, primary, shadow, reflection seconds): a frame reads those clocks only
// with RenderOptions::timeSplit (the viewer) or profile (render --profile); without, the seconds
// stay 0. The image is the same bit for bit either way, and so are the ray counts.
TEST(Render, TheTimeSplitIsTimedOnlyWhenAsked) {
  const Scene scene = loadScene(std::string(TT_SOURCE_DIR) + "/scenes/scene3.xml");
  Config config;
  config.set("resolution.width", "96");
  config.set("resolution.height", "72");
  Pipeline p(scene, config);
  RenderStats off, split, profiled;
  const Image a = p.render(&off);
  p.setTimeSplit(true);
  const Image b = p.render(&split);
  p.setTimeSplit(false);
  p.setProfiling(true);
  const Image c = p.render(&profiled);
  EXPECT_EQ(off.tileSeconds, 0.0);
  EXPECT_EQ(off.primarySeconds, 0.0);
  EXPECT_EQ(off.shadowSeconds, 0.0);
  EXPECT_EQ(off.reflectionSeconds, 0.0);
  for (const RenderStats* s : {&split, &profiled}) {
    EXPECT_GT(s->tileSeconds, 0.0);
    EXPECT_GT(s->primarySeconds, 0.0);
    EXPECT_GT(s->shadowSeconds, 0.0);
    EXPECT_GT(s->reflectionSeconds, 0.0);  // scene 3's spheres reflect
    EXPECT_LE(s->primarySeconds + s->shadowSeconds + s->reflectionSeconds, s->tileSeconds);
    EXPECT_EQ(s->primaryRays, off.primaryRays);
    EXPECT_EQ(s->shadowRays, off.shadowRays);
  }
  ASSERT_EQ(a.pixels().size(), b.pixels().size());
  EXPECT_EQ(std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Color)),
            0);
  EXPECT_EQ(std::memcmp(a.pixels().data(), c.pixels().data(), a.pixels().size() * sizeof(Color)),
            0);
}

// A scene file renders with the fastest lossless switches its contents pick
// (applySceneFileDefaults): every scene file of scenes/ gives --preset none's image bit for bit, at
// 160x120.
TEST(SceneFileDefaults, EverySceneFileRendersThePresetNoneImage) {
  const auto presets = loadPresets(std::string(TT_SOURCE_DIR) + "/tools/presets.txt");
  const Preset* none = findPreset(presets, "none");
  ASSERT_NE(none, nullptr);
  int checked = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(TT_SOURCE_DIR) + "/scenes")) {
    const std::string path = e.path().string();
    if (e.path().extension() != ".xml" || isConfigFile(path)) continue;
    const Scene scene = loadScene(path);
    Config base, chosen;
    applyPreset(base, *none);
    applySceneFileDefaults(scene, chosen);
    for (Config* c : {&base, &chosen}) c->setResolution(160, 120, "test");
    EXPECT_TRUE(chosen.options().structure.type != Structure::None || scene.spheres.size() <= 1)
        << path;
    const Image a = Pipeline(scene, base).render(), b = Pipeline(scene, chosen).render();
    ASSERT_EQ(a.pixels().size(), b.pixels().size());
    EXPECT_EQ(std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Color)),
              0)
        << path;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}
