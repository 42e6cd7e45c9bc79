// `twintrace diff` once its arguments are parsed: two images read (PNG and EXR without
// OpenImageIO, core/image_read.h), compared in one pass (diffPixels), the figures printed
// idiff-style and, if asked, the difference image written.
#pragma once

#include <cstdio>
#include <string>

namespace tt {

struct DiffRequest {
  std::string a, b, output;  // output: "" for no difference image
  float warn = 1e-6f, fail = 1e-6f;
  double warnPercent = 0.0, failPercent = 0.0;
  float scale = 0.0f;       // 0: scale so the largest difference is white
  std::string map = "abs";  // what `output` shows: abs | flip
  bool flip = false;        // also the mean FLIP error
};

enum class DiffVerdict { Pass, Warn, Fail, SizesDiffer, Unreadable };

// Prints the comparison to `out` (a reason to `err` when it cannot compare).
DiffVerdict diffImages(const DiffRequest& request, std::FILE* out, std::FILE* err);

}  // namespace tt
