#include "render/subsample.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tt {

namespace {

// Samples of one tile, traced at most once each; covers the tile plus its far edges.
class TileSamples {
 public:
  TileSamples(Tracer& tracer, const CameraFrame& cam, int x0, int y0, int size, int w, int h)
      : tracer_(tracer), cam_(cam), x0_(x0), y0_(y0), side_(size + 1), w_(w), h_(h),
        color_(size_t(side_) * side_), object_(size_t(side_) * side_), done_(size_t(side_) * side_) {}

  const Color& color(int x, int y) { return get(x, y), color_[index(x, y)]; }
  uint32_t object(int x, int y) { return get(x, y), object_[index(x, y)]; }
  bool traced(int x, int y) const { return done_[index(x, y)]; }
  int clampX(int x) const { return std::min(x, w_ - 1); }
  int clampY(int y) const { return std::min(y, h_ - 1); }

 private:
  size_t index(int x, int y) const { return size_t(y - y0_) * side_ + size_t(x - x0_); }
  void get(int x, int y) {
    const size_t i = index(x, y);
    if (done_[i]) return;
    color_[i] = tracer_.tracePixel(cam_.primary(x, y), object_[i]);
    if (!std::isfinite(color_[i].r) || !std::isfinite(color_[i].g) || !std::isfinite(color_[i].b)) {
      ++tracer_.stats().nonFinite;
      color_[i] = Color(0.0f);
    }
    done_[i] = 1;
  }

  Tracer& tracer_;
  const CameraFrame& cam_;
  int x0_, y0_, side_, w_, h_;
  std::vector<Color> color_;
  std::vector<uint32_t> object_;
  std::vector<uint8_t> done_;
};

struct Square {
  int x0, y0, x1, y1;  // corners (inclusive, clamped); the square owns [x0, x1) x [y0, y1)
};

bool corners_agree(TileSamples& t, const Square& q, float threshold) {
  const int xs[4] = {q.x0, q.x1, q.x0, q.x1}, ys[4] = {q.y0, q.y0, q.y1, q.y1};
  const uint32_t obj = t.object(q.x0, q.y0);
  Color mean(0.0f);
  for (int i = 0; i < 4; ++i) {
    if (t.object(xs[i], ys[i]) != obj) return false;
    mean += 0.25f * t.color(xs[i], ys[i]);
  }
  for (int i = 0; i < 4; ++i) {
    const Color d = glm::abs(t.color(xs[i], ys[i]) - mean);
    if (std::max(d.r, std::max(d.g, d.b)) > threshold) return false;
  }
  return true;
}

void fill(TileSamples& t, const Square& q, int xEnd, int yEnd, bool interpolate, bool show,
          Image& img, RenderStats& stats) {
  const Color c00 = t.color(q.x0, q.y0), c10 = t.color(q.x1, q.y0);
  const Color c01 = t.color(q.x0, q.y1), c11 = t.color(q.x1, q.y1);
  const Color mean = 0.25f * (c00 + c10 + c01 + c11);
  const float sx = float(std::max(1, q.x1 - q.x0)), sy = float(std::max(1, q.y1 - q.y0));
  for (int y = q.y0; y < yEnd; ++y)
    for (int x = q.x0; x < xEnd; ++x) {
      if (t.traced(x, y)) {
        img.at(x, y) = t.color(x, y);
        continue;
      }
      const float fx = float(x - q.x0) / sx, fy = float(y - q.y0) / sy;
      const Color bil = glm::mix(glm::mix(c00, c10, fx), glm::mix(c01, c11, fx), fy);
      img.at(x, y) = show ? Color(0.0f) : interpolate ? bil : mean;
      ++stats.filledPixels;
    }
}

void traceAll(TileSamples& t, int x0, int y0, int xEnd, int yEnd, Image& img) {
  for (int y = y0; y < yEnd; ++y)
    for (int x = x0; x < xEnd; ++x) img.at(x, y) = t.color(x, y);
}

// The square [x0, x0+w) x [y0, y0+h) with corners at x0+w, y0+h (clamped to the image).
// Odd sizes split into unequal halves, so width and height are kept apart.
void square(TileSamples& t, const SamplingOptions& s, int x0, int y0, int w, int h, Image& img,
            RenderStats& stats) {
  const int xEnd = std::min(x0 + w, img.width()), yEnd = std::min(y0 + h, img.height());
  if (x0 >= xEnd || y0 >= yEnd) return;
  const Square q{x0, y0, t.clampX(x0 + w), t.clampY(y0 + h)};
  if (w <= 1 && h <= 1) return traceAll(t, x0, y0, xEnd, yEnd, img);
  if (corners_agree(t, q, s.threshold)) return fill(t, q, xEnd, yEnd, s.interpolate, s.show, img, stats);
  if (s.full) return traceAll(t, x0, y0, xEnd, yEnd, img);
  const int hw = (w + 1) / 2, hh = (h + 1) / 2;
  square(t, s, x0, y0, hw, hh, img, stats);
  square(t, s, x0 + hw, y0, w - hw, hh, img, stats);
  square(t, s, x0, y0 + hh, hw, h - hh, img, stats);
  square(t, s, x0 + hw, y0 + hh, w - hw, h - hh, img, stats);
}

}  // namespace

void subsampleTile(Tracer& tracer, const CameraFrame& cam, const RenderOptions& settings,
                   Image& img, int x0, int y0, int size) {
  TileSamples t(tracer, cam, x0, y0, size, img.width(), img.height());
  const int n = settings.sampling.size;
  for (int y = y0; y < std::min(y0 + size, img.height()); y += n)
    for (int x = x0; x < std::min(x0 + size, img.width()); x += n)
      square(t, settings.sampling, x, y, n, n, img, tracer.stats());
}

}  // namespace tt
