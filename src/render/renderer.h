// The Whitted integrator: primary rays, Phong shading per light with hard shadows, reflections to
// the configured depth, and the thesis's frame, shadow and sampling optimizations as switches.
// Parallel over fixed tiles, so the image is the same for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "backends/backend.h"
#include "core/image.h"
#include "core/intersect.h"
#include "core/offset.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

struct SamplingSettings {
  bool adaptive = false;    // §6.2 adaptive sub-sampling (sampling.type=1)
  int size = 4;             // grid size N
  float threshold = 0.1f;   // max channel difference from the corners' mean
  bool interpolate = true;  // bilinear fill (else flat fill with the corners' mean)
  bool full = false;        // Ludwig's variant: trace the whole square once over threshold
  bool show = false;        // mark traced sample points (thesis fig. 6.3.2)
};

struct RenderSettings {
  int width = 320;
  int height = 240;
  bool shading = true;
  bool shadows = true;
  int reflectionDepth = 1;
  float reflectionDistance = 0.0f;                 // §4.2 cut-off on distance travelled; 0: none
  int threads = 0;                                 // 0: all cores
  OffsetMethod offset = OffsetMethod::ErrorBound;  // pbrt: the stress study's winner
  float offsetEpsilon = 1e-3f;
  SphereMethod sphereMethod = SphereMethod::Robust;
  bool cameraSteps = false;         // §3.2
  bool lightRangeChecking = false;  // §3.3
  int shadowCache = 0;              // §4.1.2: occluders remembered per light (0: off)
  bool skipPixels = false;          // §4.1.3 (lossy)
  bool shadowBatch = true;          // primary hits' shadow rays per tile through occludedMany
  bool reflectionBatch = true;      // primary hits' reflection rays per tile through intersectMany
  bool reflectedShadowBatch =
      false;                    // with both: the reflected hits' shadow rays through occludedMany
  bool shadingBatch = true;     // with every batch that applies: Phong of a tile in SoA lanes
  bool skipDarkLights = false;  // no shadow ray for a light with zero diffuse and specular
  bool showExtents = false;     // §6.1: draw the projective extents
  bool profile = false;         // time rays traced one at a time too (render --profile)
  // Time the tiles and the batched traversal calls (RenderStats' tile, primary, shadow and
  // reflection seconds: the viewer's split); on with profile too. Off, a frame reads no clock
  // per tile and those seconds stay 0.
  bool timeSplit = false;
  SamplingSettings sampling;
};

// Reads the render settings out of a config. Throws InputError on an unknown enum value.
RenderSettings renderSettings(const Config& config);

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
  // With RenderSettings::profile, the rays traced one at a time are timed too (into shadow and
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
// The primary rays of the pixels [x0, x1) x [y0, y1) (at most 256), row by row, into rays; their
// count. With `steps` (camera.steps, thesis §3.2) each row adds the right step in double, four
// rows side by side; else the per-pixel formula (CameraFrame::primary).
int tileRays(const CameraFrame& cam, bool steps, int x0, int y0, int x1, int y1, Ray* rays);

// The viewer's hold on a frame in flight. When `cancel` becomes true, tiles not yet started are
// skipped (checked once per tile): the frame returns early and is incomplete. `tileDone` is called
// after each tile, on the render thread that drew it, with the image and the tile's pixels
// [x0, x1) x [y0, y1), which no other thread writes (the rest of the image is being written).
struct FrameControl {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const Image& img, int x0, int y0, int x1, int y1)> tileDone;
};

// One frame of `scene` seen from `camera` (render through a Pipeline: it runs the analysis and
// builds the backend once).
Image render(const Scene& scene, const Camera& camera, const Backend& backend,
             const RenderSettings& settings, RenderStats* stats = nullptr,
             const FrameControl* control = nullptr);
inline Image render(const Scene& scene, const Backend& backend, const RenderSettings& settings,
                    RenderStats* stats = nullptr) {
  return render(scene, scene.camera, backend, settings, stats);
}

}  // namespace tt
