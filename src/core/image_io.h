// OpenImageIO behind a module: libtwintrace_oiio.so (src/core/oiio/) is opened on first use, so a
// process that only writes a frame (PNG through libpng, EXR through OpenEXR: core/image.cpp)
// never loads OpenImageIO and the ~250 libraries Debian's build of it pulls in. Reading any
// image, the pixel comparison (ImageBufAlgo::compare) and |A-B| go through here.
// Plain types only cross the module boundary (same compiler and libstdc++ on both sides).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tt::imageio {

// Interleaved float pixels of any channel count; (x, y) the data window's origin.
struct Pixels {
  int x = 0, y = 0, width = 0, height = 0, channels = 0;
  std::vector<float> data;
};

// ImageBufAlgo::compare's result.
struct Comparison {
  double meanError = 0.0, rmsError = 0.0, psnr = 0.0, maxError = 0.0;
  int maxX = 0, maxY = 0;
  uint64_t nfail = 0, nwarn = 0;
};

// The module's table (twintrace_oiio_api() returns it). Functions return false and set `error`
// on failure; they do not throw across the boundary.
struct Api {
  int abi;  // kAbi of the module's build
  bool (*read)(const std::string& path, Pixels& out, std::string& error);
  // Writes through OpenImageIO (format by extension), UINT8 when !asFloat (values 0..255).
  bool (*write)(const std::string& path, const Pixels& in, bool asFloat, std::string& error);
  bool (*compare)(const Pixels& a, const Pixels& b, float fail, float warn, Comparison& out,
                  std::string& error);
  // ImageBufAlgo::mul(ImageBufAlgo::absdiff(a, b), gain).
  bool (*absdiffScaled)(const Pixels& a, const Pixels& b, float gain, Pixels& out,
                        std::string& error);
};
constexpr int kAbi = 1;
constexpr const char* kModuleFile = "libtwintrace_oiio.so";

// The loaded module's table (opened once, thread-safe); throws std::runtime_error naming the
// paths tried when the module cannot be loaded.
const Api& api();
// Whether this process has loaded the module (for tests of what a verb pays).
bool loaded();

// Calls api() and throws std::runtime_error("PATH: ...") on failure.
Pixels read(const std::string& path);

}  // namespace tt::imageio

extern "C" const tt::imageio::Api* twintrace_oiio_api();
