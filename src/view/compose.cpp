#include "view/compose.h"

#include <algorithm>
#include <cmath>

#include "metrics/image_metrics.h"

namespace tt::view {

const char* viewModeName(ViewMode mode) {
  switch (mode) {
    case ViewMode::A: return "A";
    case ViewMode::B: return "B";
    case ViewMode::Split: return "A|B";
    case ViewMode::Flicker: return "flicker";
    case ViewMode::Diff: return "diff";
    case ViewMode::Flip: return "FLIP";
  }
  return "?";
}

static uint8_t byteOf(float c) { return uint8_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

static Image split(const Image& a, const Image& b, float divider) {
  Image out = a;
  const int cut = int(std::lround(std::clamp(divider, 0.0f, 1.0f) * float(a.width())));
  for (int y = 0; y < a.height(); ++y)
    for (int x = cut; x < a.width(); ++x) out.at(x, y) = b.at(x, y);
  return out;
}

static Image difference(const Image& a, const Image& b, float gain) {
  Image out(a.width(), a.height());
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) out.at(x, y) = glm::abs(a.at(x, y) - b.at(x, y)) * gain;
  return out;
}

static Image flipMap(const Image& a, const Image& b) {
  const std::vector<float> e = flipErrorMap(a, b);
  Image out(a.width(), a.height());
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float v = e[size_t(y) * size_t(a.width()) + size_t(x)];  // a heat ramp
      out.at(x, y) = glm::clamp(Color(3.0f * v, 3.0f * v - 1.0f, 3.0f * v - 2.0f), 0.0f, 1.0f);
    }
  return out;
}

Image compose(const Image& a, const Image& b, const ComposeOptions& options) {
  if (b.width() != a.width() || b.height() != a.height()) return a;
  switch (options.mode) {
    case ViewMode::A: return a;
    case ViewMode::B: return b;
    case ViewMode::Split: return split(a, b, options.divider);
    case ViewMode::Flicker: return options.flickerShowsB ? b : a;
    case ViewMode::Diff: return difference(a, b, options.gain);
    case ViewMode::Flip: return flipMap(a, b);
  }
  return a;
}

uint64_t differingPixels(const Image& a, const Image& b) {
  if (b.width() != a.width() || b.height() != a.height()) return 0;
  uint64_t n = 0;
  for (size_t i = 0; i < a.pixels().size(); ++i) {
    const Color& p = a.pixels()[i];
    const Color& q = b.pixels()[i];
    n += byteOf(p.r) != byteOf(q.r) || byteOf(p.g) != byteOf(q.g) || byteOf(p.b) != byteOf(q.b);
  }
  return n;
}

TimeSplit timeSplit(const RenderStats& s) {
  if (s.tileSeconds <= 0) return {};
  const double k = 100.0 / s.tileSeconds;
  TimeSplit t{s.primarySeconds * k, s.shadowSeconds * k, s.reflectionSeconds * k, 0.0};
  t.rest = std::max(0.0, 100.0 - t.primary - t.shadow - t.reflection);
  return t;
}

std::vector<uint8_t> toRgba8(const Image& img) {
  std::vector<uint8_t> out;
  out.reserve(img.pixels().size() * 4);
  for (const Color& c : img.pixels()) {
    out.push_back(byteOf(c.r));
    out.push_back(byteOf(c.g));
    out.push_back(byteOf(c.b));
    out.push_back(255);
  }
  return out;
}

}  // namespace tt::view
