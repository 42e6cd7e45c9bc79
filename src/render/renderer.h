// The Whitted integrator: primary rays, Phong shading per light with hard shadows, reflections to
// the configured depth. Parallel over fixed tiles, so the image is the same for any thread count.
#pragma once

#include <cstdint>

#include "backends/backend.h"
#include "core/image.h"
#include "core/offset.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

struct RenderSettings {
  int width = 320;
  int height = 240;
  bool shading = true;
  bool shadows = true;
  int reflectionDepth = 1;
  int threads = 0;  // 0: all cores
  OffsetMethod offset = OffsetMethod::IntegerUlp;
  float offsetEpsilon = 1e-3f;
};

// Reads the render settings out of a config. Throws InputError on an unknown enum value.
RenderSettings renderSettings(const Config& config);

struct RenderStats {
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t reflectionRays = 0;
  uint64_t objectTests = 0;
  uint64_t boundTests = 0;
  uint64_t nonFinite = 0;  // pixels whose colour was NaN/Inf (replaced by black); must stay 0
  double seconds = 0.0;
  void add(const RenderStats& o);
};

Image render(const Scene& scene, Backend& backend, const RenderSettings& settings,
             RenderStats* stats = nullptr);

}  // namespace tt
