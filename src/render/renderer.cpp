#include "render/renderer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "backends/common/primitives.h"
#include "backends/common/simd_records.h"
#include "core/error.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "render/parallel.h"
#include "render/subsample.h"
#include "render/tracer.h"

namespace tt {

void RenderStats::add(const RenderStats& o) {
  primaryRays += o.primaryRays;
  shadowRays += o.shadowRays;
  reflectionRays += o.reflectionRays;
  objectTests += o.objectTests;
  boundTests += o.boundTests;
  shadowBlocked += o.shadowBlocked;
  shadowCacheHits += o.shadowCacheHits;
  shadowCacheTests += o.shadowCacheTests;
  skippedPixels += o.skippedPixels;
  filledPixels += o.filledPixels;
  nonFinite += o.nonFinite;
  tileSeconds += o.tileSeconds;
  primarySeconds += o.primarySeconds;
  shadowSeconds += o.shadowSeconds;
  reflectionSeconds += o.reflectionSeconds;
  setupSeconds += o.setupSeconds;
  tilesSeconds += o.tilesSeconds;
  finishSeconds += o.finishSeconds;
}

FrameProfile frameProfile(const RenderStats& s, double writeSeconds) {
  FrameProfile p;
  const double ms = 1e3;
  p.setup = s.setupSeconds * ms;
  const double tiles = s.tilesSeconds * ms;
  if (s.tileSeconds > 0) {
    const double k = tiles / s.tileSeconds;
    p.primary = s.primarySeconds * k;
    p.shadow = s.shadowSeconds * k;
    p.reflection = s.reflectionSeconds * k;
  }
  p.shading = std::max(0.0, tiles - p.primary - p.shadow - p.reflection);
  p.output = (s.finishSeconds + writeSeconds) * ms;
  p.total = p.setup + p.primary + p.shadow + p.reflection + p.shading + p.output;
  return p;
}

static constexpr int kTile = 16;

// The primary rays of one tile, row by row: by the per-pixel formula, or (thesis §3.2) by adding
// the right step along the row, starting each row from topLeft + y * downStep + x0 * rightStep.
// The steps are doubles rounded once per ray, so both give the same floats (barring a value
// within ~1e-16 of a rounding boundary).
// Either way the raw directions come first (per pixel, or the double additions in their order)
// and the rays are made from them in lanes (CameraFrame::raysAlong: rayAlong's floats).
// §3.2's raw directions of a tile, row by row: each row from topLeft + y * downStep + x0 *
// rightStep, then adding rightStep along it. All sixteen rows side by side (rows past y1 repeat
// the last), so that a column is one vector step of every row's chain of additions, stored
// column by column and then transposed into the rows (the same additions, the same floats).
static void steppedDirections(const CameraFrame& cam, int x0, int y0, int x1, int y1, float* rx,
                              float* ry, float* rz) {
  const dvec3 right = cam.rightStep(), down = cam.downStep();
  const int w = x1 - x0, h = y1 - y0;
  alignas(64) double bx[kTile], by[kTile], bz[kTile];
  for (int q = 0; q < kTile; ++q) {
    const dvec3 raw = cam.topLeft() + double(std::min(y0 + q, y1 - 1)) * down + double(x0) * right;
    bx[q] = raw.x, by[q] = raw.y, bz[q] = raw.z;
  }
  alignas(64) float cx[kTile * kTile], cy[kTile * kTile], cz[kTile * kTile];  // [column][row]
  for (int x = 0; x < w; ++x) {
    float* __restrict ox = cx + x * kTile;
    float* __restrict oy = cy + x * kTile;
    float* __restrict oz = cz + x * kTile;
#pragma GCC unroll 1  // (a loop the vectorizer takes: unrolled, it stays 16 scalar steps)
    for (int q = 0; q < kTile; ++q) {
      ox[q] = float(bx[q]), oy[q] = float(by[q]), oz[q] = float(bz[q]);  // vec3(raw)
      bx[q] += right.x, by[q] += right.y, bz[q] += right.z;
    }
  }
  if (w == kTile && h == kTile) {  // a whole tile: rows 0-7, then 8-15, by record transposes
    static_assert(kTile == 16);
    alignas(64) static constexpr int32_t kColumns[16] = {0,   16,  32,  48,  64,  80,  96,  112,
                                                         128, 144, 160, 176, 192, 208, 224, 240};
    for (auto [from, to] : {std::pair{cx, rx}, std::pair{cy, ry}, std::pair{cz, rz}})
      for (int half = 0; half < 2; ++half) {
        simd::f16 row[8];  // row[j] lane i = from[16 i + 8 half + j]: row 8 half + j, column i
        simd::loadRecordsAt(from + 8 * half, kColumns, row);
        for (int j = 0; j < 8; ++j) simd::store16(to + kTile * (8 * half + j), row[j]);
      }
    return;
  }
  for (int q = 0; q < h; ++q)
    for (int x = 0; x < w; ++x) {
      const int k = q * w + x;
      rx[k] = cx[x * kTile + q], ry[k] = cy[x * kTile + q], rz[k] = cz[x * kTile + q];
    }
}

int tileRays(const CameraFrame& cam, bool steps, int x0, int y0, int x1, int y1, Ray* rays) {
  alignas(64) float rx[kTile * kTile], ry[kTile * kTile], rz[kTile * kTile];
  if (steps)
    steppedDirections(cam, x0, y0, x1, y1, rx, ry, rz);
  else  // the per-pixel formula (CameraFrame::primary)
    cam.rawDirections(x0, y0, x1, y1, rx, ry, rz);
  const int n = (y1 - y0) * (x1 - x0);
  for (int k = n; k < (n + 15) / 16 * 16; ++k) rx[k] = ry[k] = 0.0f, rz[k] = 1.0f;  // padding
  cam.raysAlong(rx, ry, rz, n, rays);
  return n;
}

static Color finite(Tracer& tracer, Color c) {
  if (std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b)) return c;
  ++tracer.stats().nonFinite;
  return Color(0.0f);
}

// Whether no channel of c[0..n) is NaN or infinite (one pass without branches: |x| <= max).
static bool allFinite(const Color* c, int n) {
  constexpr float kMax = std::numeric_limits<float>::max();
  int bad = 0;
  for (int k = 0; k < n; ++k)
    bad |= int(!(std::fabs(c[k].r) <= kMax)) | int(!(std::fabs(c[k].g) <= kMax)) |
           int(!(std::fabs(c[k].b) <= kMax));
  return bad == 0;
}

static void renderTile(Tracer& tracer, const CameraFrame& cam, const RenderOptions& s, Image& img,
                       int x0, int y0) {
  const int x1 = std::min(x0 + kTile, img.width()), y1 = std::min(y0 + kTile, img.height());
  static_assert(kTile * kTile <= kMaxShadePoints);
  Tracer::TileRays& buffers = tracer.tileRays();
  Ray* rays = buffers.rays;
  Hit* hits = buffers.hits;
  bool* found = buffers.found;
  const int n = tileRays(cam, s.cameraSteps, x0, y0, x1, y1, rays);
  tracer.tracePrimary(rays, hits, found, n);
  TileBatch& batch = tracer.tileBatch();
  if (batch.any()) tracer.traceTile(rays, hits, found, n, batch);
  int i = 0;
  if (batch.shaded) {  // lanes: traceTile shaded every pixel of the tile
    const Color* colors = batch.lane->color.data();
    if (allFinite(colors, n)) {  // the rows as they are (else pixel by pixel)
      for (int y = y0; y < y1; ++y, i += x1 - x0)
        std::copy(colors + i, colors + i + (x1 - x0), &img.at(x0, y));
      return;
    }
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x, ++i) img.at(x, y) = finite(tracer, colors[i]);
    return;
  }
  for (int y = y0; y < y1; ++y) {
    bool skipNext = false;  // §4.1.3: the toggle, reset at each row of the tile
    for (int x = x0; x < x1; ++x, ++i) {
      if (skipNext) {
        img.at(x, y) = img.at(x - 1, y);
        ++tracer.stats().skippedPixels;
        skipNext = false;
        continue;
      }
      bool shadowed = false;
      img.at(x, y) =
          finite(tracer, batch.any() ? tracer.shadeTile(batch, i, rays[i], hits[i], found[i])
                                     : tracer.shadePrimary(rays[i], hits[i], found[i], shadowed));
      skipNext = s.skipPixels && shadowed;
    }
  }
}

template <class TileFn>
#ifdef TT_TSAN
// The ThreadSanitizer build: the tiles through render/parallel.h's std::thread loop.
static void forEachTile(const RenderOptions& settings, int tile, const std::atomic<bool>* cancel,
                        TileFn fn) {
  const int tilesX = (settings.width + tile - 1) / tile;
  const int tilesY = (settings.height + tile - 1) / tile;
  parallelFor(settings.threads, tilesX * tilesY, [&](int t) {
    if (cancel && cancel->load(std::memory_order_relaxed)) return;
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    fn((t % tilesX) * tile, (t / tilesX) * tile);
  });
}
#else
static void forEachTile(const RenderOptions& settings, int tile, const std::atomic<bool>* cancel,
                        TileFn fn) {
  const int tilesX = (settings.width + tile - 1) / tile;
  const int tilesY = (settings.height + tile - 1) / tile;
  tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tilesY, 1, 0, tilesX, 1),
                      [&](const tbb::blocked_range2d<int>& r) {
                        // Denormals cost time and change nothing visible: flush them on every
                        // render thread.
                        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
                        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
                        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
                          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
                            if (cancel && cancel->load(std::memory_order_relaxed)) return;
                            fn(tx * tile, ty * tile);
                          }
                      });
  });
}
#endif

Image render(const Scene& scene, const Camera& camera, const Backend& backend,
             const RenderOptions& settings, RenderStats* stats, const FrameControl* control) {
  const auto start = std::chrono::steady_clock::now();
  Image img(settings.width, settings.height);
  const CameraFrame cam(camera, settings.width, settings.height);
  const std::unique_ptr<FrameData> frameData = backend.beginFrame(cam.view());
  const bool reuse = settings.lightRangeChecking && control && control->reach;
  const LightReach own = settings.lightRangeChecking && !reuse ? LightReach(scene) : LightReach();
  const LightReach& reach = reuse ? *control->reach : own;
  const FrameShared frame{scene, backend, *frameData, settings, reach};
  tbb::enumerable_thread_specific<Tracer> tracers(std::cref(frame));
  const std::atomic<bool>* cancel = control ? control->cancel : nullptr;
  const auto tilesStart = std::chrono::steady_clock::now();
  using Clock = std::chrono::steady_clock::time_point;
  const bool split = timesSplit(settings);  // a clock read per tile only for the split
  const auto tileDone = [&](int x0, int y0, int size) {
    if (control && control->tileDone)
      control->tileDone(img, x0, y0, std::min(x0 + size, img.width()),
                        std::min(y0 + size, img.height()));
  };
  if (settings.sampling.adaptive) {
    const int square = settings.sampling.size * std::max(1, 32 / settings.sampling.size);
    forEachTile(settings, square, cancel, [&](int x0, int y0) {
      Tracer& t = tracers.local();
      const auto t0 = split ? std::chrono::steady_clock::now() : Clock{};
      subsampleTile(t, cam, settings, img, x0, y0, square);
      if (split) t.stats().tileSeconds += secondsSince(t0);
      tileDone(x0, y0, square);
    });
  } else {
    forEachTile(settings, kTile, cancel, [&](int x0, int y0) {
      Tracer& t = tracers.local();
      const auto t0 = split ? std::chrono::steady_clock::now() : Clock{};
      renderTile(t, cam, settings, img, x0, y0);
      if (split) t.stats().tileSeconds += secondsSince(t0);
      tileDone(x0, y0, kTile);
    });
  }
  const auto tilesEnd = std::chrono::steady_clock::now();
  if (settings.showExtents) drawExtents(scene, cam.view(), img);
  if (stats) {
    *stats = {};
    for (Tracer& t : tracers) stats->add(t.stats());
    stats->culledObjects = frameData->report.culledObjects;
    stats->unlitObjects = reach.enabled() ? reach.unlitCount() : 0;
    const auto end = std::chrono::steady_clock::now();
    stats->seconds = std::chrono::duration<double>(end - start).count();
    stats->setupSeconds = std::chrono::duration<double>(tilesStart - start).count();
    stats->tilesSeconds = std::chrono::duration<double>(tilesEnd - tilesStart).count();
    stats->finishSeconds = stats->seconds - stats->setupSeconds - stats->tilesSeconds;
  }
  return img;
}

}  // namespace tt
