// twintrace view: the camera controller's math, the frame loop (headless frames equal render's,
// reload keeps the last good frame, a cancelled frame stops), the benchmark's output, the verb's
// refusals, and the real window under Xvfb (its screenshot equals render's image; a key sent with
// xdotool moves the camera).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "core/image.h"
#include "regress/regression.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "support.h"
#include "util/files.h"
#include "view/benchmark.h"
#include "view/budget.h"
#include "view/camera_control.h"
#include "view/compose.h"
#include "view/frame_loop.h"
#include "view/headless.h"

using namespace tt;
using tt::testing::runShell;
using tt::testing::runTwintrace;
using tt::testing::TempDir;

namespace {

const std::string kSource = TT_SOURCE_DIR;
const std::string kScene1 = kSource + "/scenes/scene1.xml";

Camera testCamera() {
  Camera c;
  c.eye = vec3(10, 5, -20);
  c.target = vec3(1, 2, 3);
  c.up = vec3(0, 1, 0);
  return c;
}

float distance(const Camera& c) {
  return glm::length(c.eye - c.target);
}

bool samePixels(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() && a.pixels() == b.pixels();
}

void expectSameCamera(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.eye, b.eye);
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.up, b.up);
  EXPECT_EQ(a.nearPlane, b.nearPlane);
  EXPECT_EQ(a.farPlane, b.farPlane);
  EXPECT_EQ(a.fovDegrees, b.fovDegrees);
}

view::ModelSpec specFor(const std::string& input, std::vector<std::string> sets = {}) {
  view::ModelSpec spec;
  spec.input = input;
  spec.sets = std::move(sets);
  return spec;
}

// The first line of `text` that contains `key`, from `key` on ("" if none).
std::string lineWith(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  return at == std::string::npos ? "" : text.substr(at, text.find('\n', at) - at);
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Sets the file's time a second past its last value, so the reload sees a change at once.
void touchLater(const std::string& path) {
  namespace fs = std::filesystem;
  static fs::file_time_type next = fs::last_write_time(path);
  next = std::max(next, fs::last_write_time(path)) + std::chrono::seconds(1);
  fs::last_write_time(path, next);
}

}  // namespace

// ---- camera controller ---------------------------------------------------------------------

TEST(ViewCamera, OrbitKeepsTheDistanceAndTheTarget) {
  view::CameraController c(testCamera());
  c.orbit(0.7f, 0.0f);
  EXPECT_NEAR(distance(c.camera()), distance(testCamera()), 1e-3f);
  EXPECT_EQ(c.camera().target, testCamera().target);
  EXPECT_NEAR(c.camera().eye.y, testCamera().eye.y, 1e-3f);  // yaw turns about the up axis
  EXPECT_GT(glm::length(c.camera().eye - testCamera().eye), 1.0f);
}

TEST(ViewCamera, OrbitPitchRaisesTheEyeAndStopsBeforeThePole) {
  view::CameraController c(testCamera());
  c.orbit(0.0f, 0.3f);
  EXPECT_GT(c.camera().eye.y, testCamera().eye.y);
  EXPECT_NEAR(distance(c.camera()), distance(testCamera()), 1e-3f);
  c.orbit(0.0f, 10.0f);  // far past the pole: clamped
  const vec3 dir = glm::normalize(c.camera().eye - c.camera().target);
  EXPECT_LT(glm::dot(dir, vec3(0, 1, 0)), 0.9999f);
  EXPECT_GT(glm::dot(dir, vec3(0, 1, 0)), 0.999f);
}

TEST(ViewCamera, FlyMovesEyeAndTargetTogether) {
  view::CameraController c(testCamera());
  c.fly(0.5f, 0.0f, 0.0f);
  const vec3 moved = c.camera().eye - testCamera().eye;
  EXPECT_NEAR(glm::length(c.camera().target - testCamera().target - moved), 0.0f, 1e-4f);
  const vec3 view = glm::normalize(testCamera().target - testCamera().eye);
  EXPECT_NEAR(glm::dot(moved, view), 0.5f * distance(testCamera()), 1e-3f);
  c.reset();
  c.fly(0.0f, 0.1f, 0.0f);  // strafing: perpendicular to the view
  EXPECT_NEAR(glm::dot(c.camera().eye - testCamera().eye, view), 0.0f, 1e-4f);
}

TEST(ViewCamera, DollyScalesTheDistanceAndResetReturnsHome) {
  view::CameraController c(testCamera());
  c.dolly(2.0f);
  EXPECT_NEAR(distance(c.camera()), distance(testCamera()) * 0.81f, 1e-3f);
  c.dolly(-2.0f);
  EXPECT_NEAR(distance(c.camera()), distance(testCamera()), 1e-3f);
  c.dolly(1000.0f);  // never through the target
  EXPECT_GT(distance(c.camera()), 0.0f);
  c.reset();
  expectSameCamera(c.camera(), testCamera());
}

TEST(ViewCamera, OrbitPathComesBackAfterOneTurn) {
  const Camera c = orbitCamera(testCamera(), 6.28318531f);
  EXPECT_NEAR(glm::length(c.eye - testCamera().eye), 0.0f, 1e-3f);
}

TEST(ViewCamera, PrintedCameraParsesBackToTheSameFloats) {
  view::CameraController c(testCamera());
  c.orbit(0.123f, 0.456f);
  c.fly(0.01f, 0.02f, 0.03f);
  const std::string xml = "<scene>\n" + view::cameraXml(c.camera()) + "</scene>\n";
  const Scene s = parseScene(xml, "printed");
  expectSameCamera(s.camera, c.camera());
}

// ---- frames ----------------------------------------------------------------------------------

TEST(ViewFrames, ComposeSplitDiffAndDifferingPixels) {
  Image a(4, 1), b(4, 1);
  for (int x = 0; x < 4; ++x) a.at(x, 0) = Color(0.5f), b.at(x, 0) = Color(0.5f);
  b.at(3, 0) = Color(0.25f);
  EXPECT_EQ(view::differingPixels(a, b), 1u);
  view::ComposeOptions o;
  o.mode = view::ViewMode::Split;
  o.divider = 0.5f;
  const Image split = view::compose(a, b, o);
  EXPECT_EQ(split.at(1, 0), a.at(1, 0));
  EXPECT_EQ(split.at(3, 0), b.at(3, 0));
  o.mode = view::ViewMode::Diff;
  o.gain = 4.0f;
  EXPECT_EQ(view::compose(a, b, o).at(3, 0), Color(1.0f));
  EXPECT_EQ(view::compose(a, b, o).at(0, 0), Color(0.0f));
  EXPECT_TRUE(samePixels(view::compose(a, Image(), o), a));  // not comparing: A
  o.mode = view::ViewMode::Flip;
  const Image flip = view::compose(a, b, o);
  EXPECT_GT(flip.at(3, 0).r, 0.0f);                              // the differing pixel glows
  EXPECT_TRUE(samePixels(view::compose(a, a, o), Image(4, 1)));  // equal images: black
}

TEST(ViewFrames, HeadlessFrameEqualsThePipelinesFromAnyCamera) {
  view::FrameLoop loop(specFor(kScene1, {"resolution.width=96", "resolution.height=72"}));
  loop.controller().orbit(0.4f, 0.1f);
  loop.controller().dolly(1.0f);
  loop.request();
  const std::optional<view::Frame> f = loop.wait();
  ASSERT_TRUE(f);
  const Pipeline& p = *loop.model()->a;
  EXPECT_TRUE(samePixels(f->a, p.render(loop.controller().camera())));
  EXPECT_GT(f->statsA.primaryRays, 0u);
  const RenderStats& s = f->statsA;  // the frame-time split: batched calls inside tile time
  EXPECT_GT(s.primarySeconds, 0.0);
  EXPECT_GT(s.shadowSeconds, 0.0);
  EXPECT_LE(s.primarySeconds + s.shadowSeconds + s.reflectionSeconds, s.tileSeconds);
  const view::TimeSplit t = view::timeSplit(s);
  EXPECT_NEAR(t.primary + t.shadow + t.reflection + t.rest, 100.0, 1e-6);
}

// The viewer re-bases by itself: scene 1 moved 1e7 away from a file camera left at the origin;
// flying the camera to the moved spheres (1e7 away from the pipeline's origin) gives a model
// centred on the new eye, whose frame equals a fresh Pipeline centred there, bit for bit, and the
// unmoved scene's image (within 0.01% of the pixels by 2/255). Without the re-base, the old
// pipeline's frame is off by more than 1% of them.
TEST(ViewFrames, FarCameraRebasesTheModel) {
  TempDir dir("view_far");
  std::string xml = *util::readText(kScene1);
  const Scene unmoved = parseScene(xml, kScene1);
  for (const char* tag : {"<position ", "<eye ", "<target "}) {
    for (size_t at = xml.find(tag); at != std::string::npos; at = xml.find(tag, at + 1)) {
      for (const char* axis : {"x=\"", "y=\"", "z=\""}) {
        const size_t v = xml.find(axis, at) + 3, end = xml.find('"', v);
        const double moved = std::stod(xml.substr(v, end - v)) + 1e7;
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", moved);
        xml.replace(v, end - v, buf);
      }
    }
  }
  const Scene there = parseScene(xml, kScene1);
  const size_t cam = xml.find("<camera>"), camEnd = xml.find("</camera>");
  xml.replace(cam, camEnd - cam,
              "<camera> <eye x=\"0\" y=\"0\" z=\"-10\"/> <target x=\"0\" y=\"0\" z=\"0\"/> <fov "
              "value=\"60\"/> ");
  const std::string file = dir / "far.xml";
  writeFile(file, xml);
  view::FrameLoop loop(specFor(file, {"resolution.width=160", "resolution.height=120"}));
  const std::shared_ptr<const view::Model> before = loop.model();
  EXPECT_EQ(before->a->origin(), dvec3(0, 0, -10));
  Camera c = there.camera;
  c.eyeExact = dvec3(c.eye);  // as the controller holds it: floats in the file's frame
  c.targetExact = dvec3(c.target);
  loop.controller().set(c);
  loop.request();
  const std::optional<view::Frame> f = loop.wait();
  ASSERT_TRUE(f);
  EXPECT_NE(loop.model(), before);
  EXPECT_EQ(loop.model()->a->origin(), dvec3(c.eye));
  const Pipeline fresh(before->scene, before->config, dvec3(c.eye));
  EXPECT_TRUE(samePixels(f->a, fresh.render(c)));
  Config config = before->config;
  const Image truth = quantize8(Pipeline(unmoved, config).render());
  auto over2 = [&](const Image& img) {
    size_t n = 0;
    for (size_t i = 0; i < img.pixels().size(); ++i) {
      const Color d = glm::abs(img.pixels()[i] - truth.pixels()[i]);
      n += std::max({d.r, d.g, d.b}) > 2.5f / 255.0f;
    }
    return n;
  };
  EXPECT_LE(over2(quantize8(f->a)), truth.pixels().size() / 10000);
  EXPECT_GT(over2(quantize8(before->a->render(c))), truth.pixels().size() / 100);
}

TEST(ViewFrames, CompareRendersBothBackends) {
  view::ModelSpec spec = specFor(kScene1, {"resolution.width=64", "resolution.height=48"});
  spec.compareBackend = "embree";
  view::FrameLoop loop(spec);
  loop.request();
  const std::optional<view::Frame> f = loop.wait();
  ASSERT_TRUE(f);
  EXPECT_EQ(loop.model()->b->backend().name(), "embree");
  Config config = loop.model()->config;
  config.set("backend.name", "embree");
  EXPECT_TRUE(samePixels(f->b, Pipeline(loop.model()->scene, config).render()));
}

TEST(ViewFrames, CancelledFrameSkipsItsTiles) {
  const Scene scene = loadScene(kScene1);
  const Pipeline p(scene, Config());
  const std::atomic<bool> cancel{true};
  FrameControl control;
  control.cancel = &cancel;
  const Image img = p.render(scene.camera, nullptr, control);
  for (const Color& c : img.pixels()) ASSERT_EQ(c, Color(0.0f));
}

// tileDone sees every pixel once, already final: the tiles put together are the frame.
TEST(ViewFrames, FinishedTilesMakeTheFrame) {
  const Scene scene = loadScene(kScene1);
  for (const std::string sampling : {"0", "1"}) {
    Config config;
    config.set("resolution.width", "70");  // not a multiple of the tile sizes
    config.set("resolution.height", "45");
    config.set("sampling.type", sampling);
    const Pipeline p(scene, config);
    Image tiles(70, 45);
    std::vector<int> seen(70 * 45, 0);
    std::mutex mutex;
    FrameControl control;
    control.tileDone = [&](const Image& img, int x0, int y0, int x1, int y1) {
      std::lock_guard lock(mutex);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) tiles.at(x, y) = img.at(x, y), ++seen[size_t(y) * 70 + x];
    };
    const Image frame = p.render(scene.camera, nullptr, control);
    EXPECT_TRUE(samePixels(tiles, frame)) << "sampling.type=" << sampling;
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), 70 * 45);
  }
}

TEST(ViewFrames, ReloadKeepsTheLastGoodFrameOnABrokenFile) {
  TempDir dir("view_reload");
  const std::string scene = dir / "scene.xml";
  const std::string good = *util::readText(kScene1);
  writeFile(scene, good);
  view::FrameLoop loop(specFor(scene, {"resolution.width=48", "resolution.height=36"}));
  loop.request();
  const std::optional<view::Frame> first = loop.wait();
  ASSERT_TRUE(first);

  writeFile(scene, good.substr(0, good.size() / 2));  // half-written
  touchLater(scene);
  ::testing::internal::CaptureStderr();
  EXPECT_TRUE(loop.checkReload());
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(loop.error().find("scene.xml:"), std::string::npos) << loop.error();
  // On stderr too, whether a window shows it or not (the panel may be folded).
  EXPECT_NE(said.find("reload: " + loop.error()), std::string::npos) << said;
  loop.request();
  const std::optional<view::Frame> kept = loop.wait();
  ASSERT_TRUE(kept);
  EXPECT_TRUE(samePixels(kept->a, first->a));

  std::string moved = good;
  moved.replace(moved.find("<fov value=\"50\"/>"), 17, "<fov value=\"40\"/>");
  writeFile(scene, moved);
  touchLater(scene);
  EXPECT_TRUE(loop.checkReload());
  EXPECT_EQ(loop.error(), "");
  EXPECT_EQ(loop.controller().camera().fovDegrees, 40.0f);  // the file's new camera
  loop.request();
  const std::optional<view::Frame> next = loop.wait();
  ASSERT_TRUE(next);
  EXPECT_FALSE(samePixels(next->a, first->a));
}

// A config file's scene is watched too; the error names the scene file's line.
TEST(ViewFrames, ReloadWatchesTheConfigsScene) {
  TempDir dir("view_reload_config");
  const std::string scene = dir / "s.xml", config = dir / "c.xml";
  const std::string good = *util::readText(kScene1);
  writeFile(scene, good);
  writeFile(config,
            "<rayman><system><resolution width=\"40\" height=\"30\"/><scene name=\"s.xml\"/>"
            "</system></rayman>\n");
  view::FrameLoop loop(specFor(config));
  EXPECT_EQ(loop.model()->files.size(), 2u);
  std::string broken = good;
  broken.replace(broken.find("<fov value=\"50\"/>"), 17, "<fov value=\"abc\"/>");
  writeFile(scene, broken);
  touchLater(scene);
  EXPECT_TRUE(loop.checkReload());
  EXPECT_NE(loop.error().find("s.xml:6"), std::string::npos) << loop.error();
  EXPECT_EQ(loop.model()->a->settings().width, 40);  // the last good model
}

TEST(ViewFrames, LiveSwitchRebuildsAndABadOneKeepsTheModel) {
  view::FrameLoop loop(specFor(kScene1, {"resolution.width=48", "resolution.height=36"}));
  ASSERT_TRUE(loop.setOverride("shadow.use", "0"));
  ASSERT_TRUE(loop.setPreset("bvh"));
  loop.request();
  const std::optional<view::Frame> f = loop.wait();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->statsA.shadowRays, 0u);
  Config config = loop.model()->config;
  EXPECT_EQ(config.str("hierarchy.type"), "bvh");
  EXPECT_TRUE(samePixels(f->a, Pipeline(loop.model()->scene, config).render()));
  const auto before = loop.model();
  EXPECT_FALSE(loop.setOverride("reflection.depth", "-5"));
  EXPECT_NE(loop.error().find("reflection.depth"), std::string::npos) << loop.error();
  EXPECT_EQ(loop.model(), before);
}

// The window's background builds (issue 22): the calls return at once, finishBuild adopts the
// model, and a change asked for during a build is built on top of it, not on the model showing.
TEST(ViewFrames, BackgroundBuildsKeepEveryChangeAskedFor) {
  view::FrameLoop loop(specFor(kScene1, {"resolution.width=48", "resolution.height=36"}));
  loop.buildInBackground(true);
  const auto before = loop.model();
  ASSERT_TRUE(loop.setOverride("shadow.use", "0"));
  EXPECT_TRUE(loop.building());
  ASSERT_TRUE(loop.setPreset("bvh"));  // asked during the first build: queued on top of it
  ASSERT_TRUE(loop.setOverride("reflection.depth", "0"));  // replaces the queued one, keeps both
  EXPECT_EQ(loop.model(), before) << "the model showing changes only in finishBuild";
  for (int i = 0; i < 6000 && loop.building(); ++i) {
    loop.finishBuild();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(loop.building());
  const Config& c = loop.model()->config;
  EXPECT_EQ(c.str("shadow.use"), "0");
  EXPECT_EQ(c.str("hierarchy.type"), "bvh");
  EXPECT_EQ(c.str("reflection.depth"), "0");
  EXPECT_TRUE(loop.error().empty()) << loop.error();
  ASSERT_TRUE(loop.setOverride("reflection.depth", "-5"));  // accepted now, refused when built
  while (!loop.finishBuild()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_NE(loop.error().find("reflection.depth"), std::string::npos) << loop.error();
  EXPECT_EQ(loop.model()->config.str("reflection.depth"), "0") << "the last good model stays";
}

// A config file opened without a preset: the panel's "preset fast" offer comes with its time.
TEST(ViewFrames, AConfigFileMeasuresItsFastestLosslessPreset) {
  view::FrameLoop scene(specFor(kScene1, {"resolution.width=32", "resolution.height=24"}));
  EXPECT_TRUE(std::isnan(scene.fastestLosslessMs())) << "a scene file has it already";
  view::FrameLoop config(specFor(kSource + "/scenes/scene1_config.xml",
                                 {"resolution.width=32", "resolution.height=24"}));
  double ms = config.fastestLosslessMs();
  for (int i = 0; i < 12000 && std::isnan(ms); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ms = config.fastestLosslessMs();
  }
  EXPECT_GT(ms, 0.0);
  EXPECT_TRUE(std::isnan(view::FrameLoop([] {
                           view::ModelSpec s = specFor(kSource + "/scenes/scene1_config.xml", {});
                           s.preset = "fast";
                           return s;
                         }())
                             .fastestLosslessMs()))
      << "with a preset there is nothing to offer";
}

TEST(ViewFrames, BenchmarkFollowsThePath) {
  view::FrameLoop loop(specFor(kScene1, {"resolution.width=32", "resolution.height=24"}));
  const view::CameraPath orbit("orbit", loop.controller().home());
  const view::BenchmarkResult r = view::runBenchmark(loop, 1, 4, orbit);
  ASSERT_EQ(r.ms.size(), 4u);
  EXPECT_LE(r.minMs, r.medianMs);
  EXPECT_LE(r.medianMs, r.maxMs);
  EXPECT_GT(r.mraysPerS, 0.0);
  EXPECT_NE(orbit.at(1, 4).eye, orbit.at(0, 4).eye);
  expectSameCamera(loop.controller().camera(), loop.controller().home());  // reset afterwards
}

// ---- the verb ---------------------------------------------------------------------------------

TEST(ViewCommand, HeadlessScreenshotEqualsRender) {
  TempDir dir("view_cmd");
  for (const std::string backend : {"thesis", "embree"}) {
    const std::string flags =
        " --backend " + backend + " --width 80 --height 60 --set shadow.caching=1";
    const auto v = runTwintrace("view " + kScene1 + " --headless --frames 2 --screenshot " +
                                (dir / "v.png") + flags);
    ASSERT_EQ(v.code, 0) << v.out;
    const auto r = runTwintrace("render " + kScene1 + " -o " + (dir / "r.png") + flags);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(samePixels(readImage(dir / "v.png"), readImage(dir / "r.png"))) << backend;
  }
}

TEST(ViewCommand, BenchmarkPrintsTheSummary) {
  const std::string base = "view " + kScene1 + " --headless --width 40 --height 30 --benchmark 1 3";
  const auto text = runTwintrace(base + " --path orbit");
  ASSERT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find("path orbit, 1 warm-up + 3 frames"), std::string::npos) << text.out;
  double v[5];
  EXPECT_EQ(std::sscanf(lineWith(text.out, "frame: ").c_str(),
                        "frame: min %lf ms, median %lf ms, max %lf ms; %lf fps; %lf Mrays/s", &v[0],
                        &v[1], &v[2], &v[3], &v[4]),
            5)
      << text.out;
  EXPECT_EQ(
      std::sscanf(lineWith(text.out, "CPU time: ").c_str(),
                  "CPU time: primary %lf%%, shadow %lf%%, reflection %lf%%, shading+rest %lf%%",
                  &v[0], &v[1], &v[2], &v[3]),
      4)
      << text.out;
  const auto json = runTwintrace(base + " --json");
  ASSERT_EQ(json.code, 0) << json.out;
  for (const char* key :
       {"\"median_ms\": ", "\"fps\": ", "\"mrays_per_s\": ", "\"path\": \"static\""})
    EXPECT_NE(json.out.find(key), std::string::npos) << key << "\n" << json.out;
  const std::string ms = json.out.substr(json.out.find("\"ms\": ["));
  EXPECT_EQ(std::count(ms.begin(), ms.end(), ','), 2) << json.out;  // three frame times
  EXPECT_NE(ms.find("]}"), std::string::npos) << json.out;
}

// bench's moving-camera case beside the static one: the same image kept (the scene's camera), the
// header says which.
TEST(ViewCommand, BenchOrbitCase) {
  const std::string base = "bench " + kScene1 +
                           " --width 32 --height 24 --runs 2 --warmup 0 --backends thesis "
                           "--presets none --no-flip";
  for (const std::string camera : {"static", "orbit"}) {
    const auto r = runTwintrace(base + " --camera " + camera);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("camera " + camera), std::string::npos) << r.out;
  }
  EXPECT_NE(runTwintrace(base + " --camera sideways").code, 0);
}

TEST(ViewCommand, PathFileAndItsErrors) {
  TempDir dir("view_path");
  writeFile(dir / "path.txt", "# eye target\n150 120 -280 0 0 0\n100 120 -280 0 0 0\n");
  const std::string small = " --width 32 --height 24";
  const auto ok =
      runTwintrace("view " + kScene1 + small + " --benchmark 0 2 --path " + (dir / "path.txt"));
  EXPECT_EQ(ok.code, 0) << ok.out;
  writeFile(dir / "bad.txt", "150 120 -280 0 0\n");
  const auto bad = runTwintrace("view " + kScene1 + " --benchmark 0 2 --path " + (dir / "bad.txt"));
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("bad.txt:1:"), std::string::npos) << bad.out;
}

TEST(ViewCommand, RefusesBadOptions) {
  for (const std::string args :
       {"--frames -1", "--benchmark 0 0", "--json", "--compare embree --compare-preset bvh",
        "--view sideways", "--preset nosuch", "--set nosuch.key=1", "--width 0",
        "--compare nosuch"}) {
    const auto r = runTwintrace("view " + kScene1 + " --headless " + args);
    EXPECT_NE(r.code, 0) << args << "\n" << r.out;
    EXPECT_EQ(r.out.find("Segmentation"), std::string::npos) << r.out;
  }
}

TEST(ViewCommand, NoDisplayNamesHeadless) {
  const auto r =
      runShell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(TT_BINARY) + " view " + kScene1);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--headless"), std::string::npos) << r.out;
}

// ---- view --budget (issue 22): the rung picker over injected times, then the verb --------------

namespace {
// Feeds `picker` frames of `msAt(rung)` each, moving, on a clock of the frames' own times.
std::vector<int> rungsFor(view::RungPicker& picker, int frames,
                          const std::function<double(int)>& msAt, double& clock) {
  std::vector<int> rungs;
  for (int i = 0; i < frames; ++i) {
    const int r = picker.rung();
    rungs.push_back(r);
    clock += msAt(r) / 1000.0;
    picker.frame(r, msAt(r), true, clock);
  }
  return rungs;
}
}  // namespace

TEST(ViewBudget, OverBudgetClimbsARungASecondAndASmallSceneStaysLossless) {
  double clock = 0.0;
  view::RungPicker slow(16.7, 5);
  const std::vector<int> r = rungsFor(
      slow, 60, [](int) { return 200.0; }, clock);  // 5 frames a second
  for (size_t i = 1; i < r.size(); ++i) EXPECT_LE(r[i] - r[i - 1], 1) << i;
  int changes = 0;
  for (size_t i = 1; i < r.size(); ++i) changes += r[i] != r[i - 1];
  EXPECT_EQ(r.back(), 4) << "over budget everywhere: the lossiest rung";
  EXPECT_EQ(changes, 4);
  for (size_t i = 5; i < r.size(); ++i)  // at most one change in any 5 frames (1 s)
    EXPECT_LE(std::set<int>(r.begin() + long(i) - 5, r.begin() + long(i) + 1).size(), 2u) << i;
  clock = 0.0;
  view::RungPicker fast(16.7, 5);
  for (int rung : rungsFor(
           fast, 200, [](int) { return 2.0; }, clock))
    EXPECT_EQ(rung, 0);
}

TEST(ViewBudget, SettlesOnTheFirstRungThatFitsAndDoesNotFlap) {
  double clock = 0.0;
  view::RungPicker p(16.7, 6);
  const auto msAt = [](int rung) { return 40.0 / (rung + 1); };  // 40, 20, 13.3, 10, 8, 6.7 ms
  const std::vector<int> r = rungsFor(p, 2000, msAt, clock);
  EXPECT_EQ(r.back(), 2);
  const auto firstAt2 = std::find(r.begin(), r.end(), 2);
  for (auto it = firstAt2; it != r.end(); ++it)
    ASSERT_EQ(*it, 2) << "flapped at frame " << (it - r.begin());
  // the same times give the same rungs, frame for frame
  double again = 0.0;
  view::RungPicker q(16.7, 6);
  EXPECT_EQ(rungsFor(q, 2000, msAt, again), r);
}

TEST(ViewBudget, AtRestItRefinesToLosslessAndResumesItsRungWhenMoving) {
  view::RungPicker p(16.7, 4);
  double t = 0.0;
  for (int i = 0; i < 40; ++i) t += 0.1, p.frame(p.rung(), 50.0, true, t);  // climbs to 3
  ASSERT_EQ(p.rung(), 3);
  p.frame(3, 10.0, false, t += 0.1);
  EXPECT_EQ(p.rung(), 3) << "still for less than 0.5 s";
  p.frame(3, 10.0, false, t += 0.5);
  EXPECT_TRUE(p.resting());
  EXPECT_EQ(p.rung(), 0) << "at rest: lossless";
  p.frame(0, 90.0, false, t += 0.1);  // the lossless frame, slow: no matter at rest
  EXPECT_EQ(p.rung(), 0);
  p.frame(0, 90.0, true, t += 0.1);  // moving again: the refining frame's time is not rung 3's
  EXPECT_EQ(p.rung(), 3);
}

// The verb, headless along an orbit: a backend slowed by the test hook (20 ms a tile) walks the
// ladder lossier; scene 1 at 32x24 keeps rung 0 (fast, lossless) on any machine.
TEST(ViewBudget, HeadlessSlowedBackendGoesLossierSmallSceneStaysLossless) {
  const std::string args =
      " --headless --budget 16.7 --path orbit --frames 30 --width 32 --height 24 -q";
  const auto slow = runShell("TWINTRACE_TEST_TILE_DELAY_US=20000 " + std::string(TT_BINARY) +
                             " view " + kScene1 + args);
  ASSERT_EQ(slow.code, 0) << slow.out;
  std::vector<int> rungs;  // "frame K: budget 16.7 ms: rung R/N ...", in order
  for (size_t at = slow.out.find(" rung "); at != std::string::npos;
       at = slow.out.find(" rung ", at + 1))
    rungs.push_back(std::atoi(slow.out.c_str() + at + 6));
  ASSERT_EQ(rungs.size(), 30u) << slow.out;
  EXPECT_EQ(rungs.front(), 0);
  EXPECT_GE(rungs.back(), 1) << "a slow backend: lossier\n" << slow.out;
  for (size_t i = 1; i < rungs.size(); ++i)
    EXPECT_GE(rungs[i], rungs[i - 1]) << "over budget: never back";
  const auto small = runTwintrace("view " + kScene1 + args);
  ASSERT_EQ(small.code, 0) << small.out;
  EXPECT_EQ(small.out.find(" rung 1/"), std::string::npos) << small.out;
  EXPECT_NE(small.out.find("frame 29: budget 16.7 ms: rung 0/"), std::string::npos) << small.out;
  EXPECT_NE(runTwintrace("view " + kScene1 + " --headless --budget 16.7 --fps 60").code, 0);
  EXPECT_NE(runTwintrace("view " + kScene1 + " --headless --budget 16.7 --compare embree").code, 0);
}

// ---- the real window, under Xvfb with Mesa's llvmpipe ----------------------------------------

namespace {

// The window tests need xvfb-run and xdotool (tools/setup.sh installs them): without them they
// fail.
bool haveXvfb() {
  const bool have = runShell("command -v xvfb-run && command -v xdotool").code == 0;
  EXPECT_TRUE(have) << "xvfb-run or xdotool missing; run tools/setup.sh";
  return have;
}

// xvfb-run -a searches a free display from -n: start each test elsewhere, so that tests run in
// parallel by CTest do not race for the same display. The timeout only ends a hung test: it is
// far above what a starved machine needs (40 s under nice 19 against two busy loops).
tt::testing::CmdResult underXvfb(const std::string& script, int display) {
  const std::string first = std::to_string(100 + (::getpid() % 400) * 2 + display);
  return runShell("timeout 900 xvfb-run -a -n " + first + " -s '-screen 0 1280x800x24' sh -c '" +
                  script + "'");
}

}  // namespace

TEST(ViewWindow, ScreenshotEqualsRender) {
  if (!haveXvfb()) return;  // failed above
  TempDir dir("view_window");
  const std::string flags = " --width 120 --height 90";
  const auto w = underXvfb(std::string(TT_BINARY) + " view " + kScene1 + flags +
                               " --frames 3 --screenshot " + (dir / "w.png"),
                           0);
  ASSERT_EQ(w.code, 0) << w.out;
  EXPECT_NE(w.out.find("read back from the window"), std::string::npos) << w.out;
  const auto r = runTwintrace("render " + kScene1 + flags + " -o " + (dir / "r.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(samePixels(readImage(dir / "w.png"), readImage(dir / "r.png")));
}

// C prints the camera; W flies; a drag orbits; the window shrunk to 1x1 keeps running; Esc quits.
// No sleeps paced to the machine (under load a key sent before the window had the focus was
// lost): the script waits for the window to be visible, and after each step presses C until a
// new camera is printed (`shown`), so every step is seen by the viewer before the next is sent.
// A C pressed twice prints the same camera twice: the test compares the distinct cameras in turn.
TEST(ViewWindow, KeySentWithXdotoolMovesTheCamera) {
  if (!haveXvfb()) return;  // failed above
  TempDir dir("view_keys");
  const std::string out = dir / "view.txt";
  const std::string script =
      std::string(TT_BINARY) + " view " + kScene1 + " --width 160 --height 120 >" + out +
      " 2>&1 & pid=$!; "
      "prints() { grep -c \"<camera>\" " +
      out +
      "; }; "
      "shown() { n=$(prints); while [ \"$(prints)\" -le \"$n\" ]; do xdotool windowfocus $wid "
      "2>/dev/null; "
      "xdotool key c; i=0; while [ $i -lt 40 ] && [ \"$(prints)\" -le \"$n\" ]; do sleep 0.05; "
      "i=$((i+1)); done; "
      "done; }; "
      "wid=$(xdotool search --sync --onlyvisible --name \"twintrace view\" | head -1); "
      "xdotool windowfocus --sync $wid; shown; "
      "xdotool key w; shown; "
      "xdotool mousemove --window $wid 140 100; shown; "
      "kill -STOP $pid; xdotool mousedown 1; xdotool mousemove --window $wid 100 80; xdotool "
      "mouseup 1; "
      "kill -CONT $pid; shown; "
      "xdotool windowsize $wid 1 1; shown; xdotool windowsize $wid 300 200; shown; "
      "xdotool key Escape; wait $pid; rc=$?; cat " +
      out + "; exit $rc";
  const auto r = underXvfb(script, 1);
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<std::string> eyes;  // each distinct <eye .../> in turn
  for (size_t at = r.out.find("<eye "); at != std::string::npos; at = r.out.find("<eye ", at + 1)) {
    const std::string eye = r.out.substr(at, r.out.find("/>", at) + 2 - at);
    if (eyes.empty() || eyes.back() != eye) eyes.push_back(eye);
  }
  ASSERT_EQ(eyes.size(), 3u) << r.out;  // the start, after the key, after the drag (resizes: none)
  EXPECT_EQ(eyes[0], "<eye x=\"150\" y=\"120\" z=\"-280\"/>");
  EXPECT_NE(eyes[0], eyes[1]);  // the key
  EXPECT_NE(eyes[1], eyes[2]);  // the drag
}

// Without --width/--height the render follows the window: the image area is the window less the
// panel beside it (340 px wide at scale 1, Xvfb's), and Tab hides the panel, giving the image the
// whole width. The script presses Space (a screenshot of the window's pixels) until the newest
// screenshot has the size asked for; `file` reads a PNG's size.
TEST(ViewWindow, TheRenderFollowsTheWindowAndThePanelSitsBesideIt) {
  if (!haveXvfb()) return;  // failed above
  TempDir dir("view_resize");
  const std::string waitFor =
      "waitsize() { n=0; while [ $n -lt 300 ]; do xdotool key space; sleep 0.1; n=$((n+1)); "
      "f=$(ls twintrace_view_*.png 2>/dev/null | tail -1); "
      "[ -n \"$f\" ] && file \"$f\" | grep -q \"$1\" && echo \"size $1\" && return; done; echo "
      "\"never $1\"; }; ";
  const std::string script =
      "cd " + dir.str() + "; " + std::string(TT_BINARY) + " view " + kScene1 +
      " >view.txt 2>&1 & pid=$!; " + waitFor +
      "wid=$(xdotool search --sync --onlyvisible --name \"twintrace view\" | head -1); "
      "xdotool windowsize $wid 540 150; waitsize \"200 x 150\"; "
      "xdotool key Tab; waitsize \"540 x 150\"; "
      "xdotool key Escape; wait $pid; rc=$?; cat view.txt; exit $rc";
  const auto r = underXvfb(script, 2);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("size 200 x 150"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("size 540 x 150"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("never"), std::string::npos) << r.out;
}

// A rebuild never freezes the window (issue 22): the watched scene file is replaced by one of 1e6
// spheres (seconds to parse and build), and while it builds on its own thread the window still
// takes a Space (the screenshot is written by the next redraw) and a C (the camera printed), both
// before the viewer says the rebuild is done. Built on the window's thread, they would come after.
TEST(ViewWindow, ARebuildRunsOffTheWindowsThreadAndTheWindowKeepsDrawing) {
  if (!haveXvfb()) return;  // failed above
  TempDir dir("view_build");
  const std::string make = "python3 " + kSource + "/tools/make_random_scene.py ";
  const std::string waitFor =  // until view.txt has TEXT: polls for 2.5 minutes at most
      "waitfor() { n=0; while ! grep -q \"$1\" view.txt && [ $n -lt 3000 ]; do sleep 0.05; "
      "n=$((n+1)); done; }; ";
  const std::string script =
      "cd " + dir.str() + "; " + make + "100 watched.xml >/dev/null && " + make +
      "1000000 big.xml --layout field >/dev/null || exit 9; " + waitFor + std::string(TT_BINARY) +
      " view watched.xml --width 160 --height 120 >view.txt 2>&1 & pid=$!; "
      "wid=$(xdotool search --sync --onlyvisible --name \"twintrace view\" | head -1); "
      "mv big.xml watched.xml && touch watched.xml; waitfor reloading; "
      "xdotool key space; waitfor screenshot:; xdotool key c; waitfor \"<camera>\"; waitfor "
      "\"rebuilt in\"; "
      "xdotool key Escape; wait $pid; rc=$?; cat view.txt; exit $rc";
  const auto r = underXvfb(script, 3);
  ASSERT_EQ(r.code, 0) << r.out;
  const size_t reloading = r.out.find("reloading"), shot = r.out.find("screenshot:"),
               camera = r.out.find("<camera>"), rebuilt = r.out.find("rebuilt in");
  ASSERT_NE(rebuilt, std::string::npos) << r.out;
  EXPECT_LT(reloading, shot) << r.out;
  EXPECT_LT(shot, rebuilt) << "no redraw while building:\n" << r.out;
  EXPECT_LT(camera, rebuilt) << "a key waited for the build:\n" << r.out;
}
