#include "core/image_read.h"

#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace tt::imageio {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// The rows of a PNG after libpng's expansions: 8 or 16 bits, 1-4 channels.
struct PngRows {
  int width = 0, height = 0, channels = 0, depth = 0;
  std::vector<png_byte> bytes;
};

void readPngRows(FILE* file, PngRows& out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("libpng cannot start");
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng's error path: nothing with a destructor is made below
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("not a readable PNG file");
  }
  png_init_io(png, file);
  png_read_info(png, info);
  png_set_expand(png);  // palette -> RGB, grey below 8 bits -> 8, tRNS -> alpha
  png_set_swap(png);    // 16-bit samples in this machine's order (little-endian x86)
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out.width = int(png_get_image_width(png, info));
  out.height = int(png_get_image_height(png, info));
  out.channels = png_get_channels(png, info);
  out.depth = png_get_bit_depth(png, info);
  const size_t stride = png_get_rowbytes(png, info);
  out.bytes.resize(stride * size_t(out.height));
  std::vector<png_bytep> rows(size_t(out.height));
  for (int y = 0; y < out.height; ++y) rows[size_t(y)] = out.bytes.data() + stride * size_t(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
}

Pixels readPng(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for reading");
  PngRows rows;
  try {
    readPngRows(file.get(), rows);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  Pixels p;
  p.width = rows.width, p.height = rows.height, p.channels = rows.channels;
  p.data.resize(size_t(p.width) * p.height * p.channels);
  if (rows.depth == 16) {
    const auto* v = reinterpret_cast<const uint16_t*>(rows.bytes.data());
    for (size_t i = 0; i < p.data.size(); ++i) p.data[i] = float(v[i]) * (1.0f / 65535.0f);
  } else {
    for (size_t i = 0; i < p.data.size(); ++i) p.data[i] = float(rows.bytes[i]) * (1.0f / 255.0f);
  }
  return p;
}

// The channels an EXR is read by natively: R G B (A) or Y; empty when it has neither.
std::vector<std::string> exrChannels(const Imf::ChannelList& list) {
  auto has = [&](const char* n) { return list.findChannel(n) != nullptr; };
  if (has("R") && has("G") && has("B")) {
    std::vector<std::string> c = {"R", "G", "B"};
    if (has("A")) c.push_back("A");
    size_t n = 0;
    for (auto it = list.begin(); it != list.end(); ++it) ++n;
    return n == c.size() ? c : std::vector<std::string>{};  // others: the module orders them
  }
  size_t n = 0;
  for (auto it = list.begin(); it != list.end(); ++it) ++n;
  return has("Y") && n == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{};
}

bool readExr(const std::string& path, Pixels& p) {
  try {
    Imf::InputFile in(path.c_str());
    const std::vector<std::string> names = exrChannels(in.header().channels());
    if (names.empty()) return false;
    const Imath::Box2i dw = in.header().dataWindow();
    p.x = dw.min.x, p.y = dw.min.y;
    p.width = dw.max.x - dw.min.x + 1, p.height = dw.max.y - dw.min.y + 1;
    p.channels = int(names.size());
    p.data.assign(size_t(p.width) * p.height * p.channels, 0.0f);
    const size_t xs = sizeof(float) * size_t(p.channels), ys = xs * size_t(p.width);
    char* origin = reinterpret_cast<char*>(p.data.data()) - ptrdiff_t(dw.min.x) * ptrdiff_t(xs) -
                   ptrdiff_t(dw.min.y) * ptrdiff_t(ys);
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < names.size(); ++c)
      fb.insert(names[c].c_str(), Imf::Slice(Imf::FLOAT, origin + c * sizeof(float), xs, ys));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return true;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

bool allFinite(const Pixels& p) {
  return std::all_of(p.data.begin(), p.data.end(), [](float v) { return std::isfinite(v); });
}

}  // namespace

Pixels readPixels(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") {
    Pixels p = readPng(path);
    if (p.channels % 2 == 1) return p;
    return read(path);  // with alpha: OpenImageIO's read premultiplies it; the module's floats
  }
  Pixels p;
  if (ext == ".exr" && readExr(path, p)) return p;
  return read(path);
}

Comparison comparePixels(const Pixels& a, const Pixels& b, float fail, float warn) {
  Comparison r;
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::runtime_error("compare: the images differ in size or channels");
  if (!allFinite(a) || !allFinite(b)) {  // NaN and Inf follow ImageBufAlgo's own rules: ask it
    std::string error;
    if (!api().compare(a, b, fail, warn, r, error)) throw std::runtime_error("compare: " + error);
    return r;
  }
  double total = 0.0, totalSq = 0.0;
  const int nc = a.channels;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      bool warned = false, failed = false;
      const size_t at = (size_t(y) * a.width + x) * nc;
      for (int c = 0; c < nc; ++c) {
        const float av = a.data[at + c], bv = b.data[at + c];
        const double f = std::fabs(av - bv);  // in float, as ImageBufAlgo, summed in double
        total += f;
        totalSq += f * f;
        if (f > r.maxError) r.maxError = f, r.maxX = x + a.x, r.maxY = y + a.y;
        if (!warned && f > warn) ++r.nwarn, warned = true;
        if (!failed && f > fail) ++r.nfail, failed = true;
      }
    }
  const double values = double(a.width) * a.height * nc;
  r.meanError = values > 0 ? total / values : 0.0;
  r.rmsError = values > 0 ? std::sqrt(totalSq / values) : 0.0;
  r.psnr = r.rmsError > 0 ? 20.0 * std::log10(1.0 / r.rmsError) : INFINITY;
  return r;
}

Pixels absdiffScaled(const Pixels& a, const Pixels& b, float gain) {
  Pixels d = a;
  for (size_t i = 0; i < d.data.size(); ++i) d.data[i] = std::fabs(a.data[i] - b.data[i]) * gain;
  return d;
}

}  // namespace tt::imageio
