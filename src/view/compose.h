// What the window shows of a frame: A alone, B alone, A|B split at a divider, |A-B| amplified, or
// the LDR-FLIP error map (metrics/image_metrics: black none, red, yellow, white the most);
// the count of pixels whose 8-bit values differ and the A/B frame-time ratio. No window needed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/renderer.h"

namespace tt::view {

enum class ViewMode { A, B, Split, Flicker, Diff, Flip };
constexpr int kViewModes = 6;
const char* viewModeName(ViewMode mode);

struct ComposeOptions {
  ViewMode mode = ViewMode::A;
  float divider = 0.5f;      // Split: the fraction of the width shown from A
  bool flickerShowsB = false;  // Flicker: the phase the window's clock picked
  float gain = 8.0f;         // Diff: |A-B| times this
};

// The image to show. Without a B image (not comparing) every mode shows A.
Image compose(const Image& a, const Image& b, const ComposeOptions& options);

// Pixels whose PNG bytes (clamp(c,0,1)*255 rounded, as writeImage) differ in any channel.
uint64_t differingPixels(const Image& a, const Image& b);

// Where a frame's CPU time went, in percent of its tiles' time (RenderStats: batched calls).
struct TimeSplit {
  double primary = 0, shadow = 0, reflection = 0, rest = 0;  // rest: shading, unbatched rays
};
TimeSplit timeSplit(const RenderStats& s);

// RGBA bytes of `img`, quantized as writeImage quantizes PNG: what the window uploads.
std::vector<uint8_t> toRgba8(const Image& img);

}  // namespace tt::view
