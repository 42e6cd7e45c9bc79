// core/image: the PNG (libpng) and EXR (OpenEXR) writers against OpenImageIO's, the image module
// (OpenImageIO opened on first use), and which verbs load it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/image.h"
#include "core/image_io.h"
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
  const fs::path bad = dir.path() / "bad.png";
  std::ofstream(bad) << "not a png";
  try {
    readImage(bad.string());
    ADD_FAILURE() << "read a broken file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(imageio::loaded());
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
  // Reading does: diff opens the module (and OpenImageIO under it) on first use.
  const std::string libs = loadedLibraries("diff " + png + " " + png);
  EXPECT_NE(libs.find(imageio::kModuleFile), std::string::npos) << libs;
  EXPECT_NE(libs.find("libOpenImageIO"), std::string::npos) << libs;
}

}  // namespace
}  // namespace tt
