#include "render/renderer.h"

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "render/camera.h"
#include "render/tracer.h"

namespace tt {

static OffsetMethod offsetMethodOf(const std::string& name) {
  if (name == "ulp") return OffsetMethod::IntegerUlp;
  if (name == "epsilon") return OffsetMethod::Epsilon;
  if (name == "none") return OffsetMethod::None;
  throw InputError("offset.method: expected ulp, epsilon or none, got '" + name + "'");
}

RenderSettings renderSettings(const Config& config) {
  RenderSettings s;
  s.width = config.integer("resolution.width");
  s.height = config.integer("resolution.height");
  if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
    throw InputError("resolution: width and height must be in [1, 16384], got " +
                     std::to_string(s.width) + "x" + std::to_string(s.height));
  s.shading = config.flag("shading.use");
  s.shadows = config.flag("shadow.use");
  s.reflectionDepth = config.integer("reflection.depth");
  if (s.reflectionDepth < 0 || s.reflectionDepth > 64)
    throw InputError("reflection.depth: must be in [0, 64], got " + std::to_string(s.reflectionDepth));
  s.threads = config.integer("threads.value");
  s.offset = offsetMethodOf(config.str("offset.method"));
  s.offsetEpsilon = float(config.number("offset.epsilon"));
  return s;
}

void RenderStats::add(const RenderStats& o) {
  primaryRays += o.primaryRays;
  shadowRays += o.shadowRays;
  reflectionRays += o.reflectionRays;
  objectTests += o.objectTests;
  boundTests += o.boundTests;
  nonFinite += o.nonFinite;
}

static constexpr int kTile = 16;

static void renderTile(Tracer& tracer, const CameraFrame& cam, Image& img, int x0, int y0) {
  // Denormals cost time and change nothing visible: flush them on every render thread.
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const int x1 = std::min(x0 + kTile, img.width()), y1 = std::min(y0 + kTile, img.height());
  Ray rays[kTile * kTile];
  Hit hits[kTile * kTile];
  bool found[kTile * kTile];
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) rays[n++] = cam.primary(x, y);
  tracer.tracePrimary(rays, hits, found, n);
  n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++n) {
      Color c = tracer.shadePrimary(rays[n], hits[n], found[n]);
      if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b)) {
        ++tracer.stats().nonFinite;
        c = Color(0.0f);
      }
      img.at(x, y) = c;
    }
}

Image render(const Scene& scene, Backend& backend, const RenderSettings& settings,
             RenderStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  Image img(settings.width, settings.height);
  const CameraFrame cam(scene.camera, settings.width, settings.height);
  backend.beginFrame(cam.eye());
  tbb::enumerable_thread_specific<Tracer> tracers(std::cref(scene), std::cref(backend),
                                                  std::cref(settings));
  const int tilesX = (settings.width + kTile - 1) / kTile;
  const int tilesY = (settings.height + kTile - 1) / kTile;
  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                      [&](const tbb::blocked_range2d<int>& r) {
                        Tracer& tracer = tracers.local();
                        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
                          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx)
                            renderTile(tracer, cam, img, tx * kTile, ty * kTile);
                      });
  });
  if (stats) {
    *stats = {};
    for (Tracer& t : tracers) stats->add(t.stats());
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

}  // namespace tt
