// Image error metrics for `twintrace bench`: OpenImageIO's compare (mean, RMS, PSNR, max, pixels
// over a threshold) and mean LDR-FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for
// Alternating Images"), implemented here from the paper because OpenImageIO 2.4 has none.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"

namespace tt {

struct ErrorMetrics {
  double meanAbs = 0.0;   // mean absolute error over pixels and channels
  double rmse = 0.0;
  double psnr = 0.0;      // dB; +inf when the images are equal
  double maxError = 0.0;  // largest channel difference
  uint64_t pixelsOver = 0;  // pixels with a channel difference over 1/255
  double flip = 0.0;      // mean LDR-FLIP in [0, 1]; NaN when not measured (withFlip false)
};

// Compares `test` with `reference` (same size), both clamped to [0, 1] first (what a PNG shows).
// Throws std::invalid_argument when the sizes differ.
ErrorMetrics compareImages(const Image& reference, const Image& test, bool withFlip = true);

// Default observer of the FLIP paper: a 0.7 m wide 4K monitor seen from 0.7 m (67 px/degree).
double flipDefaultPixelsPerDegree();

// Per-pixel LDR-FLIP error map (row-major, width*height values in [0, 1]). The inputs are read
// as sRGB-encoded colours clamped to [0, 1].
std::vector<float> flipErrorMap(const Image& reference, const Image& test,
                                double pixelsPerDegree = flipDefaultPixelsPerDegree());
double meanFlip(const Image& reference, const Image& test,
                double pixelsPerDegree = flipDefaultPixelsPerDegree());

}  // namespace tt
