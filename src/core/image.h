// A float RGB image, row 0 at the top.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/color.h"

namespace tt {

class Image {
 public:
  Image() = default;
  Image(int width, int height) : w_(width), h_(height), px_(size_t(width) * height, Color(0)) {}
  int width() const { return w_; }
  int height() const { return h_; }
  Color& at(int x, int y) { return px_[size_t(y) * w_ + x]; }
  const Color& at(int x, int y) const { return px_[size_t(y) * w_ + x]; }
  const std::vector<Color>& pixels() const { return px_; }

 private:
  int w_ = 0, h_ = 0;
  std::vector<Color> px_;
};

// Writes PNG (clamped to [0,1], x255 rounded, no gamma) or EXR (floats), by the path's extension,
// through a temporary file in the same folder renamed on success: a failure leaves no file and
// an existing file is replaced only on success. Throws std::runtime_error naming the path.
void writeImage(const Image& img, const std::string& path);

// Reads any image OpenImageIO reads, as float RGB. Throws std::runtime_error naming the path.
Image readImage(const std::string& path);

}  // namespace tt
