// core/image: the PNG (libpng) and EXR (OpenEXR) writers against OpenImageIO's, the image module
// (OpenImageIO opened on first use), and which verbs load it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "core/image.h"
#include "core/image_io.h"
#include "core/image_read.h"
#include "support.h"

namespace tt {
namespace {

namespace fs = std::filesystem;
using testing::CmdResult;
using testing::runShell;
using testing::runTwintrace;
using testing::TempDir;

// Values that probe the quantization and the float path: rounding halves, out of range, tiny,
// huge and negative values, every 8-bit level.
Image probeImage() {
  Image img(37, 23);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const int i = y * img.width() + x;
      Color& c = img.at(x, y);
      c[0] = float(i % 256) / 255.0f;
      c[1] = (float(i % 255) + 0.5f) / 255.0f;
      c[2] = std::ldexp(float(i) - 400.0f, (i % 40) - 20);
    }
  img.at(0, 0) = Color(-1.0f, 2.0f, 1e-40f);
  img.at(1, 0) = Color(std::numeric_limits<float>::max(), std::numeric_limits<float>::min(), -0.0f);
  return img;
}

// What OpenImageIO wrote for twintrace before the writers moved out of it: the same bytes (PNG)
// or floats (EXR) through ImageOutput (the module's write).
void writeWithOiio(const Image& img, const std::string& path) {
  imageio::Pixels p;
  p.width = img.width();
  p.height = img.height();
  p.channels = 3;
  const bool exr = fs::path(path).extension() == ".exr";
  if (exr) {
    p = toPixels(img);
  } else {
    for (uint8_t b : toBytes(img)) p.data.push_back(float(b));
  }
  std::string error;
  ASSERT_TRUE(imageio::api().write(path, p, exr, error)) << error;
}

// oiiotool's description of a file without its name and time stamp: format, channels, types,
// compression, windows, colour space.
std::string info(const fs::path& file) {
  const CmdResult r = runShell("oiiotool --info -v " + file.string());
  EXPECT_EQ(r.code, 0) << r.out;
  std::istringstream in(r.out);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.find("DateTime") == std::string::npos && line.find("Reading") == std::string::npos)
      kept += line.substr(line.find(file.string()) == 0 ? file.string().size() : 0) + "\n";
  return kept;
}

bool samePixels(const imageio::Pixels& a, const imageio::Pixels& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.x != b.x ||
      a.y != b.y)
    return false;
  for (size_t i = 0; i < a.data.size(); ++i)  // bit for bit (NaN-safe, -0 != +0)
    if (std::memcmp(&a.data[i], &b.data[i], sizeof(float))) return false;
  return true;
}

// toBytes rounds as std::lround(clamp(v, 0, 1) * 255) did, at every rounding boundary k + 0.5
// (a few floats either side), at the ends and beyond them, and at NaN.
TEST(Image, ToBytesRoundsAsLround) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> values = {
      0.0f,   -0.0f,   1.0f, -1.0f, 2.0f,
      1e-45f, -1e-45f, inf,  -inf,  std::numeric_limits<float>::quiet_NaN()};
  for (int k = 0; k <= 255; ++k) {
    float v = (float(k) + 0.5f) / 255.0f;
    for (int step = 0; step < 4; ++step) v = std::nextafter(v, 0.0f);
    for (int step = 0; step < 9; ++step, v = std::nextafter(v, 2.0f)) values.push_back(v);
  }
  Image img(int(values.size()), 1);
  for (size_t i = 0; i < values.size(); ++i)
    img.at(int(i), 0) =
        Color(values[i], values[(i + 1) % values.size()], values[(i + 2) % values.size()]);
  const std::vector<uint8_t> bytes = toBytes(img);
  ASSERT_EQ(bytes.size(), values.size() * 3);
  for (size_t i = 0; i < bytes.size(); ++i) {
    const float v = values[(i / 3 + i % 3) % values.size()];
    const long want = std::isnan(v) ? 0 : std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f);
    EXPECT_EQ(int(bytes[i]), int(want)) << "value " << v;
  }
}

TEST(ImageWriters, ReadBackAsOpenImageIOsFiles) {
  TempDir dir("image");
  const Image img = probeImage();
  for (const char* ext : {".png", ".exr"}) {
    const fs::path mine = dir.path() / (std::string("mine") + ext),
                   oiio = dir.path() / (std::string("oiio") + ext);
    writeImage(img, mine.string());
    writeWithOiio(img, oiio.string());
    EXPECT_TRUE(samePixels(imageio::read(mine.string()), imageio::read(oiio.string()))) << ext;
    EXPECT_EQ(info(mine), info(oiio)) << ext;
  }
  // (The PNGs' compressed streams differ: libpng's default filters are not OpenImageIO's.)
  // The EXR keeps every float bit: what was rendered is what reads back.
  const imageio::Pixels back = imageio::read((dir.path() / "mine.exr").string());
  EXPECT_TRUE(samePixels(back, toPixels(img)));
}

TEST(ImageWriters, RenderedFramesReadBackAsOpenImageIOsFiles) {
  TempDir dir("image_render");
  for (const char* ext : {".png", ".exr"}) {
    const fs::path out = dir.path() / (std::string("r") + ext),
                   oiio = dir.path() / (std::string("o") + ext);
    const CmdResult r =
        runTwintrace(std::string("render ") + TT_SOURCE_DIR +
                     "/scenes/scene3.xml --width 64 --height 48 -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    const Image frame = toImage(imageio::read(out.string()));
    writeWithOiio(frame, oiio.string());
    EXPECT_TRUE(samePixels(imageio::read(out.string()), imageio::read(oiio.string()))) << ext;
    EXPECT_EQ(info(out), info(oiio)) << ext;
  }
}

TEST(ImageModule, ReadsThroughTheModuleAndNamesBadFiles) {
  TempDir dir("image_module");
  const fs::path bad = dir.path() / "bad.tif";  // PNG and EXR are read natively
  std::ofstream(bad) << "not a png";
  try {
    readImage(bad.string());
    ADD_FAILURE() << "read a broken file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(imageio::loaded());
}

// PNG and EXR read without the module give the module's floats bit for bit: the references, a
// rendered EXR, the probe image, and grey, grey+alpha and RGBA PNGs the module wrote.
TEST(ImageNative, ReadsEqualTheModule) {
  TempDir dir("image_native");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(TT_SOURCE_DIR) + "/reference"))
    if (e.path().extension() == ".png") files.push_back(e.path().string());
  const Image probe = probeImage();
  for (const char* name : {"probe.png", "probe.exr"}) {
    files.push_back((dir.path() / name).string());
    writeImage(probe, files.back());
  }
  for (int channels : {1, 2, 4}) {
    imageio::Pixels p;
    p.width = 19, p.height = 7, p.channels = channels;
    for (int i = 0; i < p.width * p.height * channels; ++i) p.data.push_back(float((i * 37) % 256));
    files.push_back((dir.path() / ("c" + std::to_string(channels) + ".png")).string());
    std::string error;
    ASSERT_TRUE(imageio::api().write(files.back(), p, false, error)) << error;
  }
  ASSERT_GE(files.size(), 10u);
  for (const std::string& f : files) EXPECT_TRUE(samePixels(imageio::readPixels(f), imageio::read(f))) << f;
  EXPECT_THROW(imageio::readPixels((dir.path() / "missing.png").string()), std::runtime_error);
}

// The native comparison and |A-B| equal ImageBufAlgo's: every pair of references of one size,
// and a reference against itself with a few values changed, NaN and Inf among them.
TEST(ImageNative, CompareAndAbsdiffEqualTheModule) {
  const std::string ref = std::string(TT_SOURCE_DIR) + "/reference/";
  std::vector<std::pair<imageio::Pixels, imageio::Pixels>> pairs;
  const imageio::Pixels s1 = imageio::readPixels(ref + "scene1.png"), s2 = imageio::readPixels(ref + "scene2.png");
  pairs.emplace_back(s1, s2);
  imageio::Pixels changed = s1;
  for (size_t i = 0; i < changed.data.size(); i += 97) changed.data[i] += float(i % 7) * 0.003f;
  changed.data[5] = NAN;
  changed.data[11] = INFINITY;
  pairs.emplace_back(s1, changed);
  pairs.emplace_back(s1, s1);
  for (const auto& [a, b] : pairs)
    for (float fail : {0.0f, 0.004f, 0.02f, 1.0f})
      for (float warn : {0.0f, 0.002f, 0.01f}) {
        imageio::Comparison oiio;
        std::string error;
        ASSERT_TRUE(imageio::api().compare(a, b, fail, warn, oiio, error)) << error;
        const imageio::Comparison mine = imageio::comparePixels(a, b, fail, warn);
        const std::string at = "fail " + std::to_string(fail) + " warn " + std::to_string(warn);
        EXPECT_DOUBLE_EQ(mine.meanError, oiio.meanError) << at;
        // The squares' sum is rounded in another order: equal to 1e-12 (diff prints 6 digits).
        auto close = [](double x, double y, double tol) {
          return x == y || (std::isnan(x) && std::isnan(y)) || std::fabs(x - y) <= tol;
        };
        EXPECT_TRUE(close(mine.rmsError, oiio.rmsError, 1e-12 * oiio.rmsError)) << at;
        EXPECT_TRUE(close(mine.psnr, oiio.psnr, 1e-9)) << at;
        EXPECT_EQ(mine.maxError, oiio.maxError) << at;
        EXPECT_EQ(mine.maxX, oiio.maxX) << at;
        EXPECT_EQ(mine.maxY, oiio.maxY) << at;
        EXPECT_EQ(mine.nfail, oiio.nfail) << at;
        EXPECT_EQ(mine.nwarn, oiio.nwarn) << at;
      }
  imageio::Pixels oiio;
  std::string error;
  ASSERT_TRUE(imageio::api().absdiffScaled(s1, s2, 3.5f, oiio, error)) << error;
  EXPECT_TRUE(samePixels(imageio::absdiffScaled(s1, s2, 3.5f), oiio));
}

// The libraries a run of twintrace loads (ld.so's own list).
std::string loadedLibraries(const std::string& args) {
  return runShell("LD_DEBUG=files " + std::string(TT_BINARY) + " " + args +
                  " 2>&1 >/dev/null | grep 'file='")
      .out;
}

TEST(ImageModule, WritingAFrameDoesNotLoadOpenImageIO) {
  TempDir dir("image_libs");
  const std::string scene = std::string(TT_SOURCE_DIR) + "/scenes/scene1.xml";
  const std::string png = (dir.path() / "a.png").string(), exr = (dir.path() / "a.exr").string();
  const std::string render = "render " + scene + " --width 16 --height 16 -o ";
  for (const std::string& args :
       {std::string("--help"), std::string("--version"), render + png, render + exr}) {
    const std::string libs = loadedLibraries(args);
    EXPECT_NE(libs.find("libc.so"), std::string::npos) << args << ": no ld.so list\n" << libs;
    EXPECT_EQ(libs.find("OpenImageIO"), std::string::npos) << args << "\n" << libs;
  }
  ASSERT_TRUE(fs::exists(png) && fs::exists(exr));
  // Nor does diff of PNG or EXR files (read natively), with its |A-B| map.
  for (const std::string& args : {"diff " + png + " " + png, "diff " + exr + " " + exr + " -o " + png}) {
    const std::string libs = loadedLibraries(args);
    EXPECT_NE(libs.find("libc.so"), std::string::npos) << args << ": no ld.so list\n" << libs;
    EXPECT_EQ(libs.find("OpenImageIO"), std::string::npos) << args << "\n" << libs;
  }
  // Another format opens the module (and OpenImageIO under it) on first use.
  const std::string tif = (dir.path() / "a.tif").string();
  imageio::Pixels p = toPixels(readImage(png), true);
  for (float& v : p.data) v = std::round(v * 255.0f);
  std::string error;
  ASSERT_TRUE(imageio::api().write(tif, p, false, error)) << error;
  const std::string libs = loadedLibraries("diff " + tif + " " + png);
  EXPECT_NE(libs.find(imageio::kModuleFile), std::string::npos) << libs;
  EXPECT_NE(libs.find("libOpenImageIO"), std::string::npos) << libs;
}

}  // namespace
}  // namespace tt
