// The bench's writers: the table, JSON, CSV, the HTML report and the --scale report.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench/bench.h"
#include "bench/bench_json.h"
#include "bench/plot.h"
#include "bench/scale.h"
#include "metrics/statistics.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt::bench {

namespace fs = std::filesystem;


static std::string pct(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%+.1f%%", 100.0 * v);
  return b;
}

static std::string num(double v, const char* fmt = "%.6g") {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-";
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

static double mrays(const RenderStats& s, double ms) {
  return double(s.primaryRays + s.shadowRays + s.reflectionRays) / (ms * 1e3);
}

void printTable(const BenchPlan& plan, const std::vector<Result>& results, std::FILE* out) {
  std::string scene;
  for (const Result& r : results) {
    if (r.scene != scene) {
      scene = r.scene;
      const Config& c = plan.scenes.front().config;
      std::fprintf(out, "\n%s  (%dx%d, %d runs after %d warm-up, threads %s, camera %s; "
                        "speed-up = 1 - t/t_base, median of paired runs; error vs thesis/none, ref: pixels "
                        "over 1/255 vs the reference)\n",
                   r.scene.c_str(), c.options().render.width, c.options().render.height, plan.runs, plan.warmup,
                   c.options().render.threads == 0 ? "all" : std::to_string(c.options().render.threads).c_str(),
                   plan.orbit ? "orbit" : "static");
      std::fprintf(out, "%-13s %-18s %-5s %9s %8s %8s %7s %9s %9s %8s %8s %8s %7s %7s %7s %8s\n", "backend",
                   "preset", "kind", "median ms", "min", "max", "Mray/s", "prim", "shadow", "refl",
                   "vs none", "vs thes", "PSNR", ">1/255", "ref", "FLIP");
    }
    std::fprintf(out,
                 "%-13s %-18s %-5s %9.2f %8.2f %8.2f %7.1f %9llu %9llu %8llu %8s %8s %7s %7llu %7llu %8s%s\n",
                 r.backend.c_str(), r.preset.c_str(), r.lossy ? "lossy" : "exact", r.medianMs, r.minMs,
                 r.maxMs, mrays(r.stats, r.medianMs), (unsigned long long)r.stats.primaryRays,
                 (unsigned long long)r.stats.shadowRays, (unsigned long long)r.stats.reflectionRays,
                 pct(r.speedupVsNone).c_str(), pct(r.speedupVsThesis).c_str(),
                 num(r.error.psnr, "%.1f").c_str(), (unsigned long long)r.error.pixelsOver,
                 (unsigned long long)r.truth.pixelsOver,
                 num(r.error.flip, "%.5f").c_str(),  // "-" when not measured (--no-flip)
                 r.noEffect ? "  (=none: same counts+image)" : "");
    if (!r.notApplicable.empty()) std::fprintf(out, "%33s(does not apply to %s: %s)\n", "", r.backend.c_str(),
                                                util::join(r.notApplicable, ", ").c_str());
  }
}

static std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  char b[48];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// A value that may not have been measured (NaN): an empty CSV field then.
static std::string csvMaybe(double v) { return std::isnan(v) ? "" : jnum(v); }

void writeJson(const BenchPlan& plan, const std::vector<Result>& results, const std::string& path) {
  util::writeTextAtomically(path, benchJson(plan, results).dump(2) + "\n");
}

void writeCsv(const std::vector<Result>& results, const std::string& path) {
  std::ostringstream o;
  o << "scene,backend,preset,lossy,run,ms,primary_rays,shadow_rays,reflection_rays,object_tests,"
       "bound_tests,speedup_vs_none,speedup_vs_thesis,mae,rmse,psnr,max_error,pixels_over_1_255,flip\n";
  for (const Result& r : results)
    for (size_t k = 0; k < r.ms.size(); ++k)
      o << util::csvField(r.scene) << ',' << util::csvField(r.backend) << ',' << util::csvField(r.preset) << ','
        << (r.lossy ? 1 : 0) << ',' << k << ','
        << jnum(r.ms[k]) << ',' << r.stats.primaryRays << ',' << r.stats.shadowRays << ','
        << r.stats.reflectionRays << ',' << r.stats.objectTests << ',' << r.stats.boundTests << ','
        << jnum(r.speedupVsNone) << ',' << jnum(r.speedupVsThesis) << ',' << jnum(r.error.meanAbs) << ','
        << jnum(r.error.rmse) << ',' << jnum(r.error.psnr) << ',' << jnum(r.error.maxError) << ','
        << r.error.pixelsOver << ',' << csvMaybe(r.error.flip) << '\n';
  util::writeTextAtomically(path, o.str());
}

using util::htmlEscape;

// One scene's scatter of median frame time (x) against the error vs the reference backend (y):
// mean FLIP, or the mean absolute error when FLIP was not computed (--no-flip); the Pareto front
// per backend. Point labels never overlap (plot::placeLabels): those with no free place beside
// their point go to a column on the right, joined to it by a thin line.
static std::string svgPlot(const std::vector<const Result*>& rs, const std::vector<std::string>& backends,
                           bool flip) {
  auto err = [flip](const Result* r) { return flip ? r->truth.flip : r->truth.meanAbs; };
  const char* errName = flip ? "FLIP" : "MAE";
  const double L = 70, T = 20, PW = 500, PH = 330, B = 50;
  double xmax = 0, ymax = 0;
  for (const Result* r : rs) {
    if (std::isfinite(r->medianMs)) xmax = std::max(xmax, r->medianMs);
    if (std::isfinite(err(r))) ymax = std::max(ymax, err(r));
  }
  xmax = xmax > 0 ? xmax * 1.1 : 1;
  ymax = ymax > 0 ? ymax * 1.15 : 0.01;
  auto X = [&](double v) { return L + v / xmax * PW; };
  auto Y = [&](double v) { return T + PH - v / ymax * PH; };
  std::vector<double> px, py, widths;
  double colW = 0;
  for (const Result* r : rs) {
    px.push_back(X(r->medianMs));
    py.push_back(Y(err(r)));
    widths.push_back(plot::labelWidth(r->preset));
    colW = std::max(colW, widths.back());
  }
  const double columnX = L + PW + 14;
  const std::vector<plot::Placed> labels =
      plot::placeLabels(px, py, widths, {L, T, PW, PH}, 4.0, columnX, T);
  double bottom = T + PH + B + 14.0 * double(backends.size() + 1) + 6;
  for (const plot::Placed& p : labels) bottom = std::max(bottom, p.box.y + p.box.h + 6);
  const double W = columnX + colW + 10, H = bottom;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n"
    << "<line x1='" << L << "' y1='" << T + PH << "' x2='" << L + PW << "' y2='" << T + PH
    << "' stroke='black'/>\n"
    << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << T + PH
    << "' stroke='black'/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double xv = xmax * i / 4, yv = ymax * i / 4;
    o << "<text x='" << X(xv) << "' y='" << T + PH + 15 << "' text-anchor='middle'>"
      << num(xv, "%.3g") << "</text>\n"
      << "<text x='" << L - 5 << "' y='" << Y(yv) + 4 << "' text-anchor='end'>" << num(yv, "%.3g")
      << "</text>\n";
  }
  o << "<text x='" << L + PW / 2 << "' y='" << T + PH + 34
    << "' text-anchor='middle'>median frame time (ms)</text>\n"
    << "<text x='15' y='" << T + PH / 2 << "' transform='rotate(-90 15 " << T + PH / 2
    << ")' text-anchor='middle'>mean " << errName << " vs the reference backend</text>\n";
  for (size_t b = 0; b < backends.size(); ++b) {
    const char* col = plot::seriesColor(b);
    std::vector<size_t> mine;
    for (size_t i = 0; i < rs.size(); ++i)
      if (rs[i]->backend == backends[b]) mine.push_back(i);
    std::vector<std::pair<double, double>> pts;
    for (size_t i : mine) pts.emplace_back(rs[i]->medianMs, err(rs[i]));
    const std::vector<size_t> front = paretoFront(pts);
    o << "<polyline fill='none' stroke='" << col << "' stroke-dasharray='4 3' points='";
    for (size_t i : front) o << X(pts[i].first) << ',' << Y(pts[i].second) << ' ';
    o << "'/>\n";
    for (size_t i : mine) {
      const Result* r = rs[i];
      const plot::Box& lb = labels[i].box;
      o << "<circle cx='" << px[i] << "' cy='" << py[i] << "' r='4' fill='"
        << (r->lossy ? "white" : col) << "' stroke='" << col << "'><title>"
        << htmlEscape(r->backend + "/" + r->preset) << ": " << num(r->medianMs, "%.2f") << " ms, "
        << errName << " " << num(err(r), "%.4f") << "</title></circle>\n";
      if (labels[i].inColumn)
        o << "<line x1='" << px[i] << "' y1='" << py[i] << "' x2='" << lb.x - 2 << "' y2='"
          << lb.y + lb.h / 2 << "' stroke='" << col
          << "' stroke-width='0.5' stroke-opacity='0.6'/>\n";
      o << "<text class='lbl' x='" << lb.x << "' y='" << lb.y + plot::kBaseline << "' textLength='"
        << lb.w << "' lengthAdjust='spacingAndGlyphs' fill='" << col << "'>"
        << htmlEscape(r->preset) << "</text>\n";
    }
    o << "<text x='" << L << "' y='" << T + PH + B + 14 * b << "' fill='" << col << "'>&#9679; "
      << htmlEscape(backends[b]) << " (dashed: Pareto front)</text>\n";
  }
  o << "<text x='" << L << "' y='" << T + PH + B + 14 * backends.size()
    << "'>filled: lossless, hollow: lossy</text>\n</svg>\n";
  return o.str();
}

void writeReport(const BenchPlan& plan, std::vector<Result>& results, const std::string& dir) {
  fs::create_directories(dir);
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset='utf-8'><title>twintrace bench</title>\n"
       "<style>body{font-family:sans-serif;margin:20px} "
       "table{border-collapse:collapse;font-size:12px}"
       "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right} "
       ".imgs{display:flex;flex-wrap:wrap}"
       ".imgs figure{margin:4px} figcaption{font-size:11px}</style></head><body>\n"
       "<h1>twintrace bench</h1>\n<p>"
    << plan.runs << " timed runs after " << plan.warmup
    << " warm-up, interleaved; the plot's error is against the reference backend (double "
       "precision), "
       "the table's PSNR, &gt;1/255 and FLIP against the thesis backend's <code>none</code> image. "
       "Speed-up is 1 &minus; t/t<sub>base</sub>, the median of per-round ratios.</p>\n";
  for (const BenchScene& bs : plan.scenes) {
    std::vector<const Result*> rs;
    for (Result& r : results)
      if (r.scene == bs.path) {
        r.imageFile = r.sceneLabel + "_" + r.backend + "_" + r.preset + ".png";
        writeImage(r.image, (fs::path(dir) / r.imageFile).string());
        rs.push_back(&r);
      }
    h << "<h2>" << htmlEscape(bs.path) << "</h2>\n<div style='display:flex;gap:20px;align-items:flex-start'>\n<div>"
      << svgPlot(rs, plan.backends, plan.flip) << "</div>\n<table><tr><th>backend</th><th>preset</th><th>kind</th><th>median ms</th>"
         "<th>vs none</th><th>vs thesis</th><th>PSNR</th><th>&gt;1/255</th><th>FLIP</th></tr>\n";
    for (const Result* r : rs)
      h << "<tr><td>" << htmlEscape(r->backend) << "</td><td>" << htmlEscape(r->preset) << "</td><td>"
        << (r->lossy ? "lossy" : "lossless") << "</td><td>" << num(r->medianMs, "%.2f") << "</td><td>"
        << pct(r->speedupVsNone) << "</td><td>" << pct(r->speedupVsThesis) << "</td><td>"
        << num(r->error.psnr, "%.1f") << "</td><td>" << r->error.pixelsOver << "</td><td>"
        << num(r->error.flip, "%.5f") << "</td></tr>\n";
    h << "</table></div>\n<div class='imgs'>\n";
    for (const Result* r : rs) {
      h << "<figure><img src='" << htmlEscape(r->imageFile) << "' width='" << std::min(320, r->image.width())
        << "'><figcaption>" << htmlEscape(r->backend + "/" + r->preset) << "</figcaption></figure>\n";
      if (r->flipMap.width() == 0) continue;  // lossless, or --no-flip
      const std::string map = r->sceneLabel + "_" + r->backend + "_" + r->preset + "_flip.png";
      writeImage(r->flipMap, (fs::path(dir) / map).string());
      h << "<figure><img src='" << htmlEscape(map) << "' width='"
        << std::min(320, r->flipMap.width()) << "'><figcaption>"
        << htmlEscape(r->backend + "/" + r->preset) << ": FLIP map vs the reference, mean "
        << num(r->truth.flip, "%.5f") << "</figcaption></figure>\n";
    }
    h << "</div>\n";
  }
  h << "</body></html>\n";
  util::writeTextAtomically((fs::path(dir) / "index.html").string(), h.str());
}

void writeScaleReport(const std::vector<ScalePoint>& points, const std::string& about,
                      const std::string& dir) {
  fs::create_directories(dir);
  std::vector<std::string> backends;
  for (const ScalePoint& p : points)
    if (std::find(backends.begin(), backends.end(), p.backend) == backends.end())
      backends.push_back(p.backend);
  struct Quantity {
    const char* file;
    const char* title;
    const char* axis;
    double (*value)(const ScalePoint&);
  };
  const Quantity qs[] = {
      {"scale_frame", "frame time against N", "median frame time (ms)",
       [](const ScalePoint& p) { return p.medianMs; }},
      {"scale_build", "build time against N", "structure build (ms)",
       [](const ScalePoint& p) { return p.buildMs; }},
      {"scale_memory", "peak memory against N", "peak RSS above the start (MB)",
       [](const ScalePoint& p) { return p.peakRssMb - p.startRssMb; }},
  };
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset='utf-8'><title>twintrace bench --scale</title>\n"
       "<style>body{font-family:sans-serif;margin:20px} "
       "table{border-collapse:collapse;font-size:12px}"
       "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right} "
       ".plots{display:flex;flex-wrap:wrap;"
       "gap:16px}</style></head><body>\n<h1>twintrace bench --scale</h1>\n<p>"
    << htmlEscape(about)
    << "</p>\n<p>Log-log axes; dashed: the least-squares line of log y on log N, its slope the "
       "exponent k (y ~ N<sup>k</sup>) and R<sup>2</sup> its fit on the logs.</p>\n<div "
       "class='plots'>\n";
  for (const Quantity& q : qs) {
    std::vector<plot::Series> series;
    for (const std::string& b : backends) {
      plot::Series s{b, {}, {}};
      for (const ScalePoint& p : points)
        if (p.backend == b && p.skipped.empty()) s.x.push_back(p.n), s.y.push_back(q.value(p));
      series.push_back(std::move(s));
    }
    const std::string svg = plot::svgLogLog(q.title, "spheres N", q.axis, series);
    util::writeTextAtomically((fs::path(dir) / (std::string(q.file) + ".svg")).string(), svg);
    h << "<div>" << svg << "</div>\n";
  }
  h << "</div>\n<table><tr><th>backend</th><th>spheres</th><th>median "
       "ms</th><th>min</th><th>max</th>"
       "<th>build ms</th><th>peak RSS MB</th><th>above start MB</th></tr>\n";
  for (const ScalePoint& p : points) {
    h << "<tr><td>" << htmlEscape(p.backend) << "</td><td>" << p.n << "</td>";
    if (!p.skipped.empty()) {
      h << "<td colspan='6' style='text-align:left'>" << htmlEscape(p.skipped) << "</td></tr>\n";
      continue;
    }
    h << "<td>" << num(p.medianMs, "%.2f") << "</td><td>" << num(p.minMs, "%.2f") << "</td><td>"
      << num(p.maxMs, "%.2f") << "</td><td>" << num(p.buildMs, "%.1f") << "</td><td>"
      << num(p.peakRssMb, "%.1f") << "</td><td>" << num(p.peakRssMb - p.startRssMb, "%.1f")
      << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  util::writeTextAtomically((fs::path(dir) / "index.html").string(), h.str());
}

}  // namespace tt::bench
