#include "metrics/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/image_read.h"

namespace tt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One channel plane, row-major.
struct Plane {
  int w = 0, h = 0;
  std::vector<float> v;
  Plane(int width, int height) : w(width), h(height), v(size_t(width) * height, 0.0f) {}
  float& at(int x, int y) { return v[size_t(y) * w + x]; }
  float at(int x, int y) const { return v[size_t(y) * w + x]; }
  float clamped(int x, int y) const {  // border replicate
    return at(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1));
  }
};

// Separable correlation: rows with kx, then columns with ky (both 2r+1 taps), border replicate.
// Equal to the 2D correlation with kx(i)*ky(j), replicate borders included.
Plane sepFilter(const Plane& in, const std::vector<double>& kx, const std::vector<double>& ky,
                int r) {
  Plane tmp(in.w, in.h), out(in.w, in.h);
  for (int y = 0; y < in.h; ++y)
    for (int x = 0; x < in.w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i) s += kx[size_t(i + r)] * in.clamped(x + i, y);
      tmp.at(x, y) = float(s);
    }
  for (int y = 0; y < in.h; ++y)
    for (int x = 0; x < in.w; ++x) {
      double s = 0.0;
      for (int j = -r; j <= r; ++j) s += ky[size_t(j + r)] * tmp.clamped(x, y + j);
      out.at(x, y) = float(s);
    }
  return out;
}

// Colour transforms (sRGB primaries, D65 white).
constexpr double kWhite[3] = {0.950428545, 1.0, 1.088900371};

double srgbToLinear(double c) {
  return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92;
}

void linToXyz(const double rgb[3], double xyz[3]) {
  xyz[0] = (10135552.0 * rgb[0] + 8788810.0 * rgb[1] + 4435075.0 * rgb[2]) / 24577794.0;
  xyz[1] = (2613072.0 * rgb[0] + 8788810.0 * rgb[1] + 887015.0 * rgb[2]) / 12288897.0;
  xyz[2] = (1425312.0 * rgb[0] + 8788810.0 * rgb[1] + 70074185.0 * rgb[2]) / 73733382.0;
}

void xyzToLin(const double xyz[3], double rgb[3]) {
  rgb[0] = 3.241003275 * xyz[0] - 1.537398934 * xyz[1] - 0.498615861 * xyz[2];
  rgb[1] = -0.969224334 * xyz[0] + 1.875930071 * xyz[1] + 0.041554224 * xyz[2];
  rgb[2] = 0.055639423 * xyz[0] - 0.204011202 * xyz[1] + 1.057148933 * xyz[2];
}

// Opponent space YCxCz: linear in XYZ, so spatial filtering in it is meaningful.
void xyzToYcxcz(const double xyz[3], double o[3]) {
  const double x = xyz[0] / kWhite[0], y = xyz[1] / kWhite[1], z = xyz[2] / kWhite[2];
  o[0] = 116.0 * y - 16.0;
  o[1] = 500.0 * (x - y);
  o[2] = 200.0 * (y - z);
}

void ycxczToXyz(const double o[3], double xyz[3]) {
  const double y = (o[0] + 16.0) / 116.0;
  xyz[0] = (y + o[1] / 500.0) * kWhite[0];
  xyz[1] = y * kWhite[1];
  xyz[2] = (y - o[2] / 200.0) * kWhite[2];
}

// CIELAB, then Hunt's adjustment (chroma scaled by 0.01 L).
void linToHuntLab(const double rgb[3], double lab[3]) {
  double xyz[3];
  linToXyz(rgb, xyz);
  constexpr double d = 6.0 / 29.0;
  double f[3];
  for (int i = 0; i < 3; ++i) {
    const double t = xyz[i] / kWhite[i];
    f[i] = t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
  }
  const double L = 116.0 * f[1] - 16.0;
  lab[0] = L;
  lab[1] = 0.01 * L * 500.0 * (f[0] - f[1]);
  lab[2] = 0.01 * L * 200.0 * (f[1] - f[2]);
}

double hyab(const double a[3], const double b[3]) {
  return std::abs(a[0] - b[0]) + std::hypot(a[1] - b[1], a[2] - b[2]);
}

// Contrast-sensitivity filter of one opponent channel: a sum of two Gaussians over degrees of
// visual angle, the 2D kernel normalised to unit sum; all three share the radius of the widest.
// Each Gaussian is separable, so the filter is a weighted sum of separable passes.
Plane csfFilter(const Plane& in, double ppd, int channel) {
  static const double p[3][4] = {{1.0, 0.0047, 0.0, 1e-5},    // achromatic
                                 {1.0, 0.0053, 0.0, 1e-5},    // red-green
                                 {34.1, 0.04, 13.5, 0.025}};  // blue-yellow
  const int r = int(std::ceil(3.0 * std::sqrt(0.04 / (2.0 * kPi * kPi)) * ppd));
  const double* c = p[channel];
  std::vector<double> e[2];
  double weight[2], total = 0.0;
  for (int t = 0; t < 2; ++t) {
    const double a = c[2 * t], b = c[2 * t + 1];
    double s = 0.0;
    for (int i = -r; i <= r; ++i) {
      e[t].push_back(std::exp(-kPi * kPi * (double(i) * i) / (ppd * ppd * b)));
      s += e[t].back();
    }
    weight[t] = a * std::sqrt(kPi / b);
    total += weight[t] * s * s;
  }
  Plane out(in.w, in.h);
  for (int t = 0; t < 2; ++t) {
    if (weight[t] == 0.0) continue;
    const Plane part = sepFilter(in, e[t], e[t], r);
    const float wt = float(weight[t] / total);
    for (size_t i = 0; i < out.v.size(); ++i) out.v[i] += wt * part.v[i];
  }
  return out;
}

// Edge (first derivative) or point (second derivative) detector of a Gaussian along x, positive
// weights summing to 1 and negative to -1. The sign depends on x only, so the normalised kernel
// is still h(x) * g(y): one separable pass (transposed for the y direction).
void featureKernels(double ppd, bool edge, std::vector<double>& h, std::vector<double>& g, int& r) {
  const double sd = 0.5 * 0.082 * ppd;
  r = int(std::ceil(3.0 * sd));
  h.clear();
  g.clear();
  double pos = 0.0, neg = 0.0, gs = 0.0;
  for (int i = -r; i <= r; ++i) {
    const double gi = std::exp(-(double(i) * i) / (2.0 * sd * sd));
    g.push_back(gi);
    gs += gi;
    h.push_back(edge ? -i * gi : (double(i) * i / (sd * sd) - 1.0) * gi);
    (h.back() > 0 ? pos : neg) += h.back();
  }
  // 2D sums of the positive and negative parts are pos*gs and neg*gs.
  for (double& v : h) v = v > 0 ? v / (pos * gs) : (v < 0 ? v / (-neg * gs) : 0.0);
}

struct Prepared {
  Plane hl, ha, hb;   // Hunt-adjusted L*a*b* of the CSF-filtered image
  Plane edge, point;  // feature magnitudes of the normalised achromatic channel
  Prepared(int w, int h) : hl(w, h), ha(w, h), hb(w, h), edge(w, h), point(w, h) {}
};

Prepared prepare(const Image& img, double ppd) {
  const int w = img.width(), h = img.height();
  Plane o[3] = {Plane(w, h), Plane(w, h), Plane(w, h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double rgb[3], xyz[3], opp[3];
      for (int c = 0; c < 3; ++c)
        rgb[c] = srgbToLinear(std::clamp(double(img.at(x, y)[c]), 0.0, 1.0));
      linToXyz(rgb, xyz);
      xyzToYcxcz(xyz, opp);
      for (int c = 0; c < 3; ++c) o[c].at(x, y) = float(opp[c]);
    }
  Prepared p(w, h);
  // Colour pipeline: CSF filtering per opponent channel, back to linear RGB clamped to the unit
  // cube, then Hunt-adjusted L*a*b*.
  const Plane f[3] = {csfFilter(o[0], ppd, 0), csfFilter(o[1], ppd, 1), csfFilter(o[2], ppd, 2)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double opp[3] = {f[0].at(x, y), f[1].at(x, y), f[2].at(x, y)};
      double xyz[3], rgb[3], lab[3];
      ycxczToXyz(opp, xyz);
      xyzToLin(xyz, rgb);
      for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
      linToHuntLab(rgb, lab);
      p.hl.at(x, y) = float(lab[0]);
      p.ha.at(x, y) = float(lab[1]);
      p.hb.at(x, y) = float(lab[2]);
    }
  // Feature pipeline on the achromatic channel normalised to [0, 1].
  Plane ny(w, h);
  for (size_t i = 0; i < ny.v.size(); ++i) ny.v[i] = (o[0].v[i] + 16.0f) / 116.0f;
  int r = 0;
  std::vector<double> eh, eg, ph, pg;
  featureKernels(ppd, true, eh, eg, r);
  featureKernels(ppd, false, ph, pg, r);
  const Plane gx = sepFilter(ny, eh, eg, r), gy = sepFilter(ny, eg, eh, r);
  const Plane qx = sepFilter(ny, ph, pg, r), qy = sepFilter(ny, pg, ph, r);
  for (size_t i = 0; i < ny.v.size(); ++i) {
    p.edge.v[i] = std::hypot(gx.v[i], gy.v[i]);
    p.point.v[i] = std::hypot(qx.v[i], qy.v[i]);
  }
  return p;
}

}  // namespace

double flipDefaultPixelsPerDegree() {
  return 0.7 * 3840.0 / 0.7 * kPi / 180.0;
}

std::vector<float> flipErrorMap(const Image& reference, const Image& test, double ppd) {
  if (reference.width() != test.width() || reference.height() != test.height())
    throw std::invalid_argument("flip: images differ in size");
  constexpr double qc = 0.7, qf = 0.5, pc = 0.4, pt = 0.95;
  const Prepared a = prepare(reference, ppd), b = prepare(test, ppd);
  double green[3], blue[3];
  const double g[3] = {0, 1, 0}, bl[3] = {0, 0, 1};
  linToHuntLab(g, green);
  linToHuntLab(bl, blue);
  const double cmax = std::pow(hyab(green, blue), qc);
  std::vector<float> out(a.hl.v.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const double la[3] = {a.hl.v[i], a.ha.v[i], a.hb.v[i]};
    const double lb[3] = {b.hl.v[i], b.ha.v[i], b.hb.v[i]};
    const double e = std::pow(hyab(la, lb), qc);
    const double ec = e < pc * cmax ? pt / (pc * cmax) * e
                                    : pt + (e - pc * cmax) / (cmax - pc * cmax) * (1.0 - pt);
    const double df =
        std::max(std::abs(a.edge.v[i] - b.edge.v[i]), std::abs(a.point.v[i] - b.point.v[i]));
    const double ef = std::pow(df / std::sqrt(2.0), qf);
    out[i] = float(std::clamp(std::pow(ec, 1.0 - ef), 0.0, 1.0));
  }
  return out;
}

double meanFlip(const Image& reference, const Image& test, double ppd) {
  const std::vector<float> m = flipErrorMap(reference, test, ppd);
  double s = 0.0;
  for (float v : m) s += v;
  return m.empty() ? 0.0 : s / double(m.size());
}

Color magma(float v) {
  static const float kMagma[17][3] = {
      {0.0015f, 0.0005f, 0.0139f}, {0.0396f, 0.0311f, 0.1335f}, {0.1131f, 0.0655f, 0.2768f},
      {0.2117f, 0.0620f, 0.4186f}, {0.3167f, 0.0717f, 0.4854f}, {0.4147f, 0.1104f, 0.5047f},
      {0.5128f, 0.1482f, 0.5076f}, {0.6136f, 0.1818f, 0.4985f}, {0.7164f, 0.2150f, 0.4753f},
      {0.8169f, 0.2559f, 0.4365f}, {0.9043f, 0.3196f, 0.3881f}, {0.9609f, 0.4183f, 0.3596f},
      {0.9867f, 0.5356f, 0.3822f}, {0.9961f, 0.6537f, 0.4462f}, {0.9969f, 0.7696f, 0.5349f},
      {0.9924f, 0.8843f, 0.6401f}, {0.9871f, 0.9914f, 0.7495f}};
  const float x = std::clamp(std::isfinite(v) ? v : 1.0f, 0.0f, 1.0f) * 16.0f;
  const int i = std::min(int(x), 15);
  const float t = x - float(i);
  Color c;
  for (int k = 0; k < 3; ++k) c[k] = kMagma[i][k] + t * (kMagma[i + 1][k] - kMagma[i][k]);
  return c;
}

Image flipMapImage(const Image& reference, const Image& test, double ppd) {
  const std::vector<float> m = flipErrorMap(reference, test, ppd);
  Image out(reference.width(), reference.height());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) out.at(x, y) = magma(m[size_t(y) * out.width() + x]);
  return out;
}

PixelDiff diffPixels(const imageio::Pixels& a, const imageio::Pixels& b, float fail, float warn) {
  const imageio::Comparison r = imageio::comparePixels(a, b, fail, warn);  // ImageBufAlgo's, natively
  PixelDiff d;
  d.meanError = r.meanError;
  d.rmsError = r.rmsError;
  d.psnr = r.rmsError > 0.0 ? r.psnr : std::numeric_limits<double>::infinity();
  d.maxError = r.maxError;
  d.maxX = r.maxX;
  d.maxY = r.maxY;
  d.overFail = r.nfail;
  d.overWarn = r.nwarn;
  return d;
}

PixelDiff diffPixels(const Image& a, const Image& b, float fail, float warn, bool clamp) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("compare: images differ in size");
  return diffPixels(toPixels(a, clamp), toPixels(b, clamp), fail, warn);
}

ErrorMetrics errorMetrics(const Image& reference, const Image& test, bool withFlip) {
  const float over = 1.0f / 255.0f;
  const PixelDiff d = diffPixels(test, reference, over, over, true);
  ErrorMetrics m;
  m.meanAbs = d.meanError;
  m.rmse = d.rmsError;
  m.maxError = d.maxError;
  m.psnr = d.psnr;
  m.pixelsOver = d.overFail;
  m.flip = withFlip ? meanFlip(reference, test) : std::numeric_limits<double>::quiet_NaN();
  return m;
}

Image quantize8(const Image& img) {
  Image q(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        q.at(x, y)[ch] = float(std::lround(std::clamp(img.at(x, y)[ch], 0.0f, 1.0f) * 255.0f)) / 255.0f;
  return q;
}

}  // namespace tt
