#include "bench/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "metrics/statistics.h"
#include "util/strings.h"

namespace tt::plot {

namespace {
// 10^k as an axis label: 0.01 ... 100000 in plain digits, 1e6 beyond.
std::string decade(int k) {
  if (k >= -3 && k <= 5) return util::formatted("%g", std::pow(10.0, k));
  return "1e" + std::to_string(k);
}
}  // namespace

PowerFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> a, b;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (x[i] > 0 && y[i] > 0 && std::isfinite(x[i]) && std::isfinite(y[i]))
      a.push_back(std::log(x[i])), b.push_back(std::log(y[i]));
  PowerFit f{kNaN, kNaN, kNaN, int(a.size())};
  if (a.size() < 2) return f;
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double saa = 0, sab = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    saa += (a[i] - ma) * (a[i] - ma);
    sab += (a[i] - ma) * (b[i] - mb);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa == 0) return f;
  f.exponent = sab / saa;
  f.coefficient = std::exp(mb - f.exponent * ma);
  double ssRes = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double r = b[i] - (mb + f.exponent * (a[i] - ma));
    ssRes += r * r;
  }
  f.r2 = sbb > 0 ? 1.0 - ssRes / sbb : kNaN;
  return f;
}

bool overlaps(const Box& a, const Box& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

double labelWidth(const std::string& text) {
  return kCharW * double(text.size());
}

std::vector<Placed> placeLabels(const std::vector<double>& px, const std::vector<double>& py,
                                const std::vector<double>& widths, const Box& area, double markerR,
                                double columnX, double columnTop) {
  const size_t n = std::min({px.size(), py.size(), widths.size()});
  std::vector<Box> markers;
  for (size_t i = 0; i < n; ++i)
    markers.push_back({px[i] - markerR, py[i] - markerR, 2 * markerR, 2 * markerR});
  auto inside = [&area](const Box& b) {
    return b.x >= area.x && b.y >= area.y && b.x + b.w <= area.x + area.w &&
           b.y + b.h <= area.y + area.h;
  };
  std::vector<Placed> out(n);
  std::vector<Box> placed;  // the labels inside `area` so far
  int rows = 0;
  for (size_t i = 0; i < n; ++i) {
    const double w = widths[i], h = kLabelH, g = markerR + 2;
    // Right, left, above, below, then the diagonals, then the same a row further out.
    std::vector<Box> candidates;
    for (double far : {0.0, kLabelH, 2 * kLabelH}) {
      candidates.push_back({px[i] + g + far, py[i] - h / 2, w, h});
      candidates.push_back({px[i] - g - far - w, py[i] - h / 2, w, h});
      candidates.push_back({px[i] - w / 2, py[i] - g - far - h, w, h});
      candidates.push_back({px[i] - w / 2, py[i] + g + far, w, h});
      candidates.push_back({px[i] + g + far, py[i] - g - far - h, w, h});
      candidates.push_back({px[i] + g + far, py[i] + g + far, w, h});
      candidates.push_back({px[i] - g - far - w, py[i] - g - far - h, w, h});
      candidates.push_back({px[i] - g - far - w, py[i] + g + far, w, h});
    }
    bool done = false;
    for (Box c : candidates) {
      // Whole units: the SVG prints them exactly, so boxes that touch here do not overlap there.
      c.x = std::round(c.x), c.y = std::round(c.y);
      if (!inside(c)) continue;
      bool free = true;
      for (const Box& b : placed) free = free && !overlaps(b, c);
      for (const Box& m : markers) free = free && !overlaps(m, c);
      if (!free) continue;
      out[i] = {c, false};
      placed.push_back(c);
      done = true;
      break;
    }
    if (!done) out[i] = {{columnX, columnTop + rows++ * (kLabelH + 2), w, h}, true};
  }
  return out;
}

const char* seriesColor(size_t i) {
  static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  return colors[i % 6];
}

std::string svgLogLog(const std::string& title, const std::string& xLabel,
                      const std::string& yLabel, const std::vector<Series>& series) {
  double xmin = INFINITY, xmax = 0, ymin = INFINITY, ymax = 0;
  for (const Series& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (s.x[i] > 0 && s.y[i] > 0 && std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
        ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
      }
  if (!(xmax > 0)) xmin = 1, xmax = 10, ymin = 1, ymax = 10;  // nothing to draw: an empty frame
  const int x0 = int(std::floor(std::log10(xmin))), y0 = int(std::floor(std::log10(ymin)));
  const int x1 = std::max(x0 + 1, int(std::ceil(std::log10(xmax))));
  const int y1 = std::max(y0 + 1, int(std::ceil(std::log10(ymax))));
  const double W = 560, L = 70, R = 20, T = 30, PH = 300, B = 45;
  const double H = T + PH + B + 16.0 * double(series.size()) + 6;
  auto X = [&](double v) { return L + (std::log10(v) - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double v) { return T + PH - (std::log10(v) - y0) / (y1 - y0) * PH; };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n"
    << "<text x='" << W / 2 << "' y='18' text-anchor='middle' font-size='13'>"
    << util::htmlEscape(title) << "</text>\n";
  for (int k = x0; k <= x1; ++k) {
    const double x = X(std::pow(10.0, k));
    o << "<line x1='" << x << "' y1='" << T << "' x2='" << x << "' y2='" << T + PH
      << "' stroke='#ddd'/>\n<text x='" << x << "' y='" << T + PH + 15 << "' text-anchor='middle'>"
      << decade(k) << "</text>\n";
    for (int m = 2; m < 10 && k < x1; ++m)
      o << "<line x1='" << X(m * std::pow(10.0, k)) << "' y1='" << T + PH << "' x2='"
        << X(m * std::pow(10.0, k)) << "' y2='" << T + PH - 4 << "' stroke='black'/>\n";
  }
  for (int k = y0; k <= y1; ++k) {
    const double y = Y(std::pow(10.0, k));
    o << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y
      << "' stroke='#ddd'/>\n<text x='" << L - 5 << "' y='" << y + 4 << "' text-anchor='end'>"
      << decade(k) << "</text>\n";
    for (int m = 2; m < 10 && k < y1; ++m)
      o << "<line x1='" << L << "' y1='" << Y(m * std::pow(10.0, k)) << "' x2='" << L + 4
        << "' y2='" << Y(m * std::pow(10.0, k)) << "' stroke='black'/>\n";
  }
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << PH
    << "' fill='none' stroke='black'/>\n"
    << "<text x='" << (L + W - R) / 2 << "' y='" << T + PH + 32 << "' text-anchor='middle'>"
    << util::htmlEscape(xLabel) << "</text>\n"
    << "<text x='16' y='" << T + PH / 2 << "' transform='rotate(-90 16 " << T + PH / 2
    << ")' text-anchor='middle'>" << util::htmlEscape(yLabel) << "</text>\n";
  for (size_t si = 0; si < series.size(); ++si) {
    const Series& s = series[si];
    const char* col = seriesColor(si);
    const PowerFit f = fitPowerLaw(s.x, s.y);
    double sx0 = INFINITY, sx1 = 0;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!(s.x[i] > 0 && s.y[i] > 0 && std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) continue;
      sx0 = std::min(sx0, s.x[i]), sx1 = std::max(sx1, s.x[i]);
      o << "<circle class='pt' cx='" << X(s.x[i]) << "' cy='" << Y(s.y[i]) << "' r='3.5' fill='"
        << col << "'><title>" << util::htmlEscape(s.name) << ": " << util::formatted("%g", s.x[i])
        << ", " << util::formatted("%.4g", s.y[i]) << "</title></circle>\n";
    }
    std::string legend = s.name + ": ";
    if (std::isfinite(f.exponent)) {
      const double ya = f.coefficient * std::pow(sx0, f.exponent);
      const double yb = f.coefficient * std::pow(sx1, f.exponent);
      o << "<line class='fit' x1='" << X(sx0) << "' y1='" << Y(ya) << "' x2='" << X(sx1) << "' y2='"
        << Y(yb) << "' stroke='" << col << "' stroke-dasharray='5 3'/>\n";
      legend += "~ N^" + util::formatted("%.2f", f.exponent) + ", R\u00b2 " +
                (std::isfinite(f.r2) ? util::formatted("%.4f", f.r2) : std::string("-"));
    } else {
      legend += "no fit";
    }
    legend += " (" + std::to_string(f.points) + " points)";
    o << "<text class='legend' x='" << L << "' y='" << T + PH + 50 + 16.0 * double(si) << "' fill='"
      << col << "'>&#9679; " << util::htmlEscape(legend) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace tt::plot
