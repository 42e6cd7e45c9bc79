// The Whitted integrator: primary rays, Phong shading per light with hard shadows, reflections to
// the configured depth, and the thesis's frame, shadow and sampling optimizations as switches.
// Parallel over fixed tiles, so the image is the same for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "backends/table.h"
#include "core/image.h"
#include "core/intersect.h"
#include "core/offset.h"
#include "scene/config.h"
#include "scene/options.h"
#include "scene/scene.h"

namespace tt {

struct RenderStats {
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t reflectionRays = 0;
  uint64_t objectTests = 0;
  uint64_t boundTests = 0;
  uint64_t shadowBlocked = 0;     // shadow rays that found an occluder
  uint64_t shadowCacheHits = 0;   // shadow rays answered by the occluder cache
  uint64_t shadowCacheTests = 0;  // object tests spent on the cache
  uint64_t skippedPixels = 0;     // pixels copied by skip-pixels (§4.1.3)
  uint64_t filledPixels = 0;      // pixels filled by sub-sampling instead of traced (§6.2)
  uint64_t culledObjects = 0;     // objects out of the primary-ray set (§5.3)
  uint64_t unlitObjects = 0;      // objects no light reaches (§3.3, with range checking)
  uint64_t nonFinite = 0;  // pixels whose colour was NaN/Inf (replaced by black); must stay 0
  double seconds = 0.0;
  // Where the frame's time went, in CPU seconds summed over the render threads: all tiles, and
  // the batched traversal calls in them (a tile's primary rays, its shadow batches, its reflection
  // batch). Rays traced one at a time (shadow caching, sub-sampling, deeper reflections) are not
  // timed apart: they count in tile time with the shading.
  // With RenderOptions::profile, the rays traced one at a time are timed too (into shadow and
  // reflection seconds).
  double tileSeconds = 0.0, primarySeconds = 0.0, shadowSeconds = 0.0, reflectionSeconds = 0.0;
  // Wall-clock parts of the frame (seconds = setup + tiles + finish): the per-frame setup (image,
  // camera, the backend's beginFrame, light reach, tracers), the tiles, and what follows them
  // (the extents overlay, gathering the stats).
  double setupSeconds = 0.0, tilesSeconds = 0.0, finishSeconds = 0.0;
  void add(const RenderStats& o);
};

// `render --profile`: one frame's wall time split into its parts, in milliseconds. The tiles'
// wall time is shared out by the render threads' CPU split (RenderStats: primary, shadow and
// reflection traversal; shading is the rest of the tile time: ray generation, surface points,
// light terms, gathering batches, Phong, writing pixels). Output is `finish` plus the caller's
// image writing. The parts sum to total.
struct FrameProfile {
  double setup = 0, primary = 0, shadow = 0, reflection = 0, shading = 0, output = 0, total = 0;
};
FrameProfile frameProfile(const RenderStats& s, double writeSeconds = 0.0);

class CameraFrame;
class LightReach;
// The primary rays of the pixels [x0, x1) x [y0, y1) (at most 256), row by row, into rays; their
// count. With `steps` (camera.steps, thesis §3.2) each row adds the right step in double, all
// the tile's rows side by side; else the per-pixel formula (CameraFrame::primary).
int tileRays(const CameraFrame& cam, bool steps, int x0, int y0, int x1, int y1, Ray* rays);

// The viewer's hold on a frame in flight. When `cancel` becomes true, tiles not yet started are
// skipped (checked once per tile): the frame returns early and is incomplete. `tileDone` is called
// after each tile, on the render thread that drew it, with the image and the tile's pixels
// [x0, x1) x [y0, y1), which no other thread writes (the rest of the image is being written).
// `reach`: the scene's light reach (§3.3) when computed once for the scene (Pipeline does), else
// render computes it for the frame.
struct FrameControl {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const Image& img, int x0, int y0, int x1, int y1)> tileDone;
  const LightReach* reach = nullptr;
};

// One frame of `scene` seen from `camera` (render through a Pipeline: it runs the analysis and
// builds the backend once).
Image render(const Scene& scene, const Camera& camera, const Backend& backend,
             const RenderOptions& settings, RenderStats* stats = nullptr,
             const FrameControl* control = nullptr);
inline Image render(const Scene& scene, const Backend& backend, const RenderOptions& settings,
                    RenderStats* stats = nullptr) {
  return render(scene, scene.camera, backend, settings, stats);
}

}  // namespace tt
