// libtwintrace_oiio.so: the only code that calls OpenImageIO (see core/image_io.h). Built as a
// MODULE, opened by imageio::api() on first use.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <filesystem>

#include "core/image_io.h"

namespace tt::imageio {

namespace {

OIIO::ImageSpec specOf(const Pixels& p, OIIO::TypeDesc type) {
  OIIO::ImageSpec spec(p.width, p.height, p.channels, type);
  spec.x = p.x;
  spec.y = p.y;
  return spec;
}

OIIO::ImageBuf bufOf(const Pixels& p) {
  OIIO::ImageBuf buf(specOf(p, OIIO::TypeDesc::FLOAT));
  if (!p.data.empty()) buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, p.data.data());
  return buf;
}

// The spec's window and channels, the pixels zeroed.
void shapeAs(const OIIO::ImageSpec& s, Pixels& out) {
  out.x = s.x;
  out.y = s.y;
  out.width = s.width;
  out.height = s.height;
  out.channels = s.nchannels;
  out.data.assign(size_t(s.width) * s.height * s.nchannels, 0.0f);
}

bool pixelsOf(const OIIO::ImageBuf& buf, Pixels& out, std::string& error) {
  shapeAs(buf.spec(), out);
  if (out.data.empty() || buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, out.data.data()))
    return true;
  error = buf.geterror();
  return false;
}

bool readImpl(const std::string& path, Pixels& out, std::string& error) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    error = "cannot read image: " + OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  shapeAs(spec, out);
  if (in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.data.data())) return true;
  error = in->geterror();
  return false;
}

bool writeImpl(const std::string& path, const Pixels& in, bool asFloat, std::string& error) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    error =
        "cannot write images of type '" + std::filesystem::path(path).extension().string() + "'";
    return false;
  }
  if (!out->open(path, specOf(in, asFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8))) {
    error = out->geterror();
    return false;
  }
  bool ok;
  if (asFloat) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, in.data.data());
  } else {
    std::vector<uint8_t> bytes(in.data.size());
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(in.data[i]);
    ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  if (!ok) error = out->geterror();
  if (!out->close() && ok) {
    error = out->geterror();
    ok = false;
  }
  return ok;
}

// As before the module, the result is used whatever compare's error flag says.
bool compareImpl(const Pixels& a, const Pixels& b, float fail, float warn, Comparison& out,
                 std::string&) {
  const auto r = OIIO::ImageBufAlgo::compare(bufOf(a), bufOf(b), fail, warn);
  out.meanError = r.meanerror;
  out.rmsError = r.rms_error;
  out.psnr = r.PSNR;
  out.maxError = r.maxerror;
  out.maxX = r.maxx;
  out.maxY = r.maxy;
  out.nfail = uint64_t(r.nfail);
  out.nwarn = uint64_t(r.nwarn);
  return true;
}

bool absdiffScaledImpl(const Pixels& a, const Pixels& b, float gain, Pixels& out,
                       std::string& error) {
  const OIIO::ImageBuf d =
      OIIO::ImageBufAlgo::mul(OIIO::ImageBufAlgo::absdiff(bufOf(a), bufOf(b)), gain);
  if (d.has_error()) {
    error = d.geterror();
    return false;
  }
  return pixelsOf(d, out, error);
}

const Api kApi{kAbi, readImpl, writeImpl, compareImpl, absdiffScaledImpl};

}  // namespace

}  // namespace tt::imageio

extern "C" __attribute__((visibility("default"))) const tt::imageio::Api* twintrace_oiio_api() {
  return &tt::imageio::kApi;
}
