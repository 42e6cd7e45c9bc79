#include "core/image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/image_io.h"
#include "core/image_read.h"
#include "util/files.h"
#include "util/modules.h"

namespace tt {

namespace fs = std::filesystem;

static std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Each channel clamped to [0, 1], times 255, rounded half away from zero: std::lround's byte,
// as floor(v + 0.5) in double (exact for v in [0, 255], so no libm call and the loop vectorizes).
// NaN gives 0, as lround's LONG_MIN did cast to a byte.
std::vector<uint8_t> toBytes(const Image& img) {
  static_assert(sizeof(Color) == 3 * sizeof(float), "pixels are packed RGB floats");
  const float* c = reinterpret_cast<const float*>(img.pixels().data());
  const size_t n = img.pixels().size() * 3;
  std::vector<uint8_t> bytes(n);
  for (size_t i = 0; i < n; ++i) {
    const float v = std::clamp(c[i], 0.0f, 1.0f) * 255.0f;
    bytes[i] = static_cast<uint8_t>(int(v >= 0.0f ? double(v) + 0.5 : 0.0));
  }
  return bytes;
}

namespace {

// 8-bit RGB through libpng with OpenImageIO 2.4's chunks: IHDR, an oFFs of (0, 0) pixels, no
// gamma or sRGB chunk. The compressed stream differs: libpng's default filters with zlib's
// run-length strategy, which writes a 640x480 frame of scene 3 in ~9 ms instead of ~32 ms at
// zlib's default strategy, for a file ~11% larger (134 KB, not 121 KB).
void writePng(const Image& img, const std::string& path) {
  const std::vector<uint8_t> bytes = toBytes(img);
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error(path + ": libpng cannot start");
  }
  if (setjmp(png_jmpbuf(png))) {  // libpng's error path: nothing with a destructor lives here
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": libpng write failed");
  }
  png_init_io(png, file.get());
  png_set_compression_level(png, 6);
  png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, png_uint_32(img.width()), png_uint_32(img.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  png_write_info(png, info);
  const size_t stride = size_t(img.width()) * 3;
  for (int y = 0; y < img.height(); ++y) png_write_row(png, bytes.data() + size_t(y) * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get()))
    throw std::runtime_error(path + ": write failed");
}

// Float RGB through OpenEXR, as OpenImageIO 2.4 writes it: ZIP compression, channels R G B
// (FLOAT), the default windows and aspect, and capDate (local time, "YYYY:MM:DD HH:MM:SS").
void writeExr(const Image& img, const std::string& path) {
  Imf::Header header(img.width(), img.height());
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char date[32];
  std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &local);
  Imf::addCapDate(header, date);
  Imf::FrameBuffer fb;
  const size_t xs = sizeof(Color), ys = xs * size_t(img.width());
  char* base = const_cast<char*>(reinterpret_cast<const char*>(img.pixels().data()));
  for (int c = 0; c < 3; ++c)
    fb.insert(c == 0   ? "R"
              : c == 1 ? "G"
                       : "B",
              Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
  try {
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(img.height());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace

void writeImage(const Image& img, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr")
    throw std::runtime_error(path + ": unknown image extension '" + ext + "' (use .png or .exr)");
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw std::runtime_error(path + ": folder '" + dir.string() + "' does not exist");
  try {
    util::writeAtomically(path, [&](const std::string& tmp) {
      ext == ".png" ? writePng(img, tmp) : writeExr(img, tmp);
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write the image (" + e.what() + ")");
  }
}

Image toImage(const imageio::Pixels& p) {
  Image img(p.width, p.height);
  const int nc = p.channels;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const float* q = &p.data[(size_t(y) * p.width + x) * nc];
      img.at(x, y) = nc >= 3 ? Color(q[0], q[1], q[2]) : Color(q[0]);
    }
  return img;
}

imageio::Pixels toPixels(const Image& img, bool clamp) {
  imageio::Pixels p;
  p.width = img.width();
  p.height = img.height();
  p.channels = 3;
  p.data.resize(img.pixels().size() * 3);
  for (size_t i = 0; i < img.pixels().size(); ++i)
    for (int c = 0; c < 3; ++c)
      p.data[i * 3 + c] = clamp ? std::clamp(img.pixels()[i][c], 0.0f, 1.0f) : img.pixels()[i][c];
  return p;
}

Image readImage(const std::string& path) {
  return toImage(imageio::readPixels(path));
}

namespace imageio {

namespace {
const Api* gApi = nullptr;
std::once_flag gOnce;
std::string gError;
}  // namespace

const Api& api() {
  std::call_once(gOnce, [] {
    try {
      void* h = util::openModule(kModuleFile, reinterpret_cast<const void*>(&api));
      auto entry = reinterpret_cast<const Api* (*)()>(
          util::moduleSymbol(h, "twintrace_oiio_api", kModuleFile));
      const Api* a = entry();
      if (a->abi != kAbi)
        throw std::runtime_error(std::string(kModuleFile) + ": interface " +
                                 std::to_string(a->abi) + ", this build needs " +
                                 std::to_string(kAbi));
      gApi = a;
    } catch (const std::exception& e) {
      gError = e.what();
    }
  });
  if (!gApi) throw std::runtime_error(gError);
  return *gApi;
}

bool loaded() {
  return gApi != nullptr;
}

Pixels read(const std::string& path) {
  Pixels p;
  std::string error;
  if (!api().read(path, p, error)) throw std::runtime_error(path + ": " + error);
  return p;
}

}  // namespace imageio

}  // namespace tt
