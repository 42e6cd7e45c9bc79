#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include "util/files.h"

namespace tt {

namespace fs = std::filesystem;

static std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

static std::vector<uint8_t> toBytes(const Image& img) {
  std::vector<uint8_t> bytes(img.pixels().size() * 3);
  size_t i = 0;
  for (const Color& c : img.pixels())
    for (int ch = 0; ch < 3; ++ch)
      bytes[i++] = static_cast<uint8_t>(std::lround(std::clamp(c[ch], 0.0f, 1.0f) * 255.0f));
  return bytes;
}

static void writeWith(const Image& img, const std::string& path, const std::string& ext) {
  auto out = OIIO::ImageOutput::create(ext.substr(1));
  if (!out) throw std::runtime_error(path + ": cannot write images of type '" + ext + "'");
  const bool isFloat = ext == ".exr";
  OIIO::ImageSpec spec(img.width(), img.height(), 3, isFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec)) throw std::runtime_error(path + ": " + out->geterror());
  bool ok;
  if (isFloat) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, img.pixels().data());
  } else {
    const std::vector<uint8_t> bytes = toBytes(img);
    ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  const std::string err = ok ? "" : out->geterror();
  if (!out->close() || !ok) throw std::runtime_error(path + ": write failed " + err);
}

void writeImage(const Image& img, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr")
    throw std::runtime_error(path + ": unknown image extension '" + ext + "' (use .png or .exr)");
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw std::runtime_error(path + ": folder '" + dir.string() + "' does not exist");
  try {
    util::writeAtomically(path, [&](const std::string& tmp) { writeWith(img, tmp, ext); });
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write the image (" + e.what() + ")");
  }
}

Image readImage(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  std::vector<float> data(size_t(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data()))
    throw std::runtime_error(path + ": " + in->geterror());
  Image img(spec.width, spec.height);
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x) {
      const float* p = &data[(size_t(y) * spec.width + x) * channels];
      img.at(x, y) = channels >= 3 ? Color(p[0], p[1], p[2]) : Color(p[0]);
    }
  return img;
}

}  // namespace tt
