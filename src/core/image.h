// A float RGB image, row 0 at the top.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image_io.h"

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

// Writes PNG (clamped to [0,1], x255 rounded, no gamma; libpng) or EXR (floats; OpenEXR), by the
// path's extension, through a temporary file in the same folder renamed on success: a failure
// leaves no file and an existing file is replaced only on success. The files equal what
// OpenImageIO writes (tests/test_image.cpp), without loading it. Throws std::runtime_error naming
// the path.
void writeImage(const Image& img, const std::string& path);

// Reads PNG and EXR natively (core/image_read.h), any other image OpenImageIO reads through its
// module (core/image_io.h), as float RGB. Throws
// std::runtime_error naming the path.
Image readImage(const std::string& path);

// The PNG's bytes: RGB interleaved, round(clamp(c, 0, 1) * 255).
std::vector<uint8_t> toBytes(const Image& img);

// Module pixels as float RGB (one channel: grey; more than three: the first three), and back
// (clamped to [0, 1] when `clamp`).
Image toImage(const imageio::Pixels& p);
imageio::Pixels toPixels(const Image& img, bool clamp = false);

}  // namespace tt
