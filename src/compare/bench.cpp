#include "compare/bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "build_info.h"
#include "compare/bench_json.h"
#include "compare/plot.h"
#include "core/error.h"
#include "render/camera.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt::bench {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- presets ---------------------------------------------------------------------------------

using util::trim;

std::vector<Preset> parsePresets(const std::string& text, const std::string& file) {
  std::vector<Preset> out;
  for (const util::Line& line : util::contentLines(text)) {
    const std::string where = file + ":" + std::to_string(line.number);
    const std::string& t = line.text;
    const size_t colon = t.find(':');
    const size_t hash = t.find('#');
    if (colon == std::string::npos || (hash != std::string::npos && hash < colon))
      throw InputError(where + ": expected 'name: key=value ... # lossless|lossy'");
    Preset p;
    p.name = trim(t.substr(0, colon));
    p.where = where;
    if (p.name.empty() || p.name.find_first_of(" \t,=") != std::string::npos)
      throw InputError(where + ": bad preset name '" + p.name + "'");
    if (findPreset(out, p.name))
      throw InputError(where + ": preset '" + p.name + "' defined twice (first at " +
                       findPreset(out, p.name)->where + ")");
    const std::string body = t.substr(colon + 1, hash == std::string::npos ? std::string::npos : hash - colon - 1);
    std::string tag = hash == std::string::npos ? "" : trim(t.substr(hash + 1));
    const std::string kind = tag.substr(0, tag.find_first_of(" \t"));
    if (kind == "lossless") p.lossy = false;
    else if (kind == "lossy") p.lossy = true;
    else throw InputError(where + ": preset '" + p.name + "' needs '# lossless' or '# lossy'");
    p.comment = trim(tag.substr(kind.size()));
    Config probe;
    for (const std::string& w : util::words(body)) {
      const auto kv = util::splitKeyValue(w);
      if (!kv) throw InputError(where + ": expected key=value, got '" + w + "'");
      p.sets.emplace_back(kv->key, kv->value);
      try {
        probe.set(p.sets.back().first, p.sets.back().second, where);
      } catch (const InputError& e) {
        if (p.error.empty()) p.error = std::string(e.what()) + " in preset '" + p.name + "'";
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Preset> loadPresets(const std::string& path) {
  const auto text = util::readText(path);
  if (!text) throw InputError(path + ": cannot read the presets file");
  return parsePresets(*text, path);
}

const Preset* findPreset(const std::vector<Preset>& presets, const std::string& name) {
  for (const Preset& p : presets)
    if (p.name == name) return &p;
  return nullptr;
}

void applyPreset(Config& config, const Preset& preset) {
  if (!preset.error.empty()) throw InputError(preset.error);
  for (const auto& [k, v] : preset.sets) config.set(k, v, preset.where);
}

// ---- the interleaved runner ------------------------------------------------------------------

void runInterleaved(std::vector<Cell>& cells, int runs, int warmup, const Progress* progress,
                    bool orbit) {
  std::vector<std::unique_ptr<Pipeline>> live(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    Cell& c = cells[i];
    try {
      live[i] = std::make_unique<Pipeline>(*c.scene, c.config);
      c.buildMs = live[i]->buildMs();
    } catch (const InputError& e) {
      c.setupError = e.what();
    }
  }
  int active = 0;
  for (const auto& l : live) active += l ? 1 : 0;
  const int total = active * (runs + warmup);
  int done = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < warmup + runs; ++round) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (!live[i]) continue;
      Cell& c = cells[i];
      RenderStats st;
      const float angle = orbit ? 6.28318531f * float(std::max(0, round - warmup)) / float(runs) : 0.0f;
      Image img = live[i]->render(orbitCamera(c.scene->camera, angle), &st);
      if (round == 0) c.image = std::move(img);
      if (round >= warmup) {
        c.ms.push_back(st.seconds * 1e3);
        c.stats = st;
      }
      ++done;
      if (progress && progress->report)
        progress->report(c.label + (round < warmup ? " (warm-up)" : ""), done, total,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }
}

Progress stderrProgress(const std::string& prefix, const std::string& unit) {
  const bool tty = ::isatty(2);
  auto last = std::make_shared<double>(-1e9);
  Progress p;
  p.report = [tty, last, prefix, unit](const std::string& what, int done, int total, double elapsed) {
    const bool end = done == total;
    if (!end && elapsed - *last < (tty ? 0.1 : 5.0)) return;
    *last = elapsed;
    const double left = done > 0 ? elapsed / done * (total - done) : 0.0;
    std::fprintf(stderr, "%s[%s] %-40.40s %s %d/%d, %.0f s elapsed, ~%.0f s left%s",
                 tty ? "\r" : "", prefix.c_str(), what.c_str(), unit.c_str(), done, total, elapsed, left,
                 tty ? (end ? "\n" : "\033[K") : "\n");
    std::fflush(stderr);
  };
  return p;
}

// ---- statistics ------------------------------------------------------------------------------

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double pairedSpeedup(const std::vector<double>& opt, const std::vector<double>& base) {
  std::vector<double> r;
  for (size_t i = 0; i < std::min(opt.size(), base.size()); ++i)
    if (base[i] > 0) r.push_back(opt[i] / base[i]);
  return r.empty() ? kNaN : 1.0 - median(r);
}

double growthExponent(const std::vector<double>& x, const std::vector<double>& y) {
  return plot::fitPowerLaw(x, y).exponent;
}

std::vector<size_t> paretoFront(const std::vector<std::pair<double, double>>& pts) {
  std::vector<size_t> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return pts[a].first != pts[b].first ? pts[a].first < pts[b].first : pts[a].second < pts[b].second;
  });
  std::vector<size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i : idx)
    if (pts[i].second < best) {
      front.push_back(i);
      best = pts[i].second;
    }
  return front;
}

// ---- the bench run ---------------------------------------------------------------------------

static bool sameWork(const RenderStats& a, const RenderStats& b) {
  return a.primaryRays == b.primaryRays && a.shadowRays == b.shadowRays &&
         a.reflectionRays == b.reflectionRays && a.objectTests == b.objectTests &&
         a.boundTests == b.boundTests;
}

static bool sameImage(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() && a.pixels() == b.pixels();
}

std::vector<std::string> notApplicableKeys(const Preset& preset, const Config& config) {
  const BackendEntry& backend = findBackend(config.options().backend);
  std::vector<std::string> keys;
  for (const auto& [key, value] : preset.sets) {
    const Setting* s = findSetting(key);
    const bool isDefault = s && s->defaultValue == value;
    if (s && !isDefault && !settingApplies(*s, backend, config.options().structure.type))
      keys.push_back(key);
  }
  return keys;
}

std::vector<Result> runBench(const BenchPlan& plan, const Progress* progress) {
  std::vector<Result> results;
  for (const BenchScene& bs : plan.scenes) {
    std::vector<Cell> cells;
    std::vector<std::pair<std::string, const Preset*>> keys;
    for (const std::string& b : plan.backends)
      for (const Preset* p : plan.presets) {
        Cell c;
        c.label = bs.label + " " + b + "/" + p->name;
        c.scene = &bs.scene;
        c.config = bs.config;
        applyPreset(c.config, *p);
        c.config.setBackend(b, "--backends");
        cells.push_back(std::move(c));
        keys.emplace_back(b, p);
      }
    runInterleaved(cells, plan.runs, plan.warmup, progress, plan.orbit);
    for (size_t i = 0; i < cells.size(); ++i)
      if (!cells[i].setupError.empty())
        throw InputError(cells[i].setupError + " (preset '" + keys[i].second->name + "', backend " +
                         keys[i].first + ")");
    // The lossless reference: preset none on the default (hand-written) backend.
    const std::string baseline = defaultBackend().name;
    auto find = [&](const std::string& b, const std::string& p) -> const Cell* {
      for (size_t i = 0; i < cells.size(); ++i)
        if (keys[i].first == b && keys[i].second->name == p) return &cells[i];
      return nullptr;
    };
    Image reference;
    if (const Cell* r = find(baseline, "none")) {
      reference = r->image;
    } else {
      Config rc = bs.config;
      rc.setBackend(baseline, "bench reference");
      for (const Preset* p : plan.presets)
        if (p->name == "none") applyPreset(rc, *p);
      reference = Pipeline(bs.scene, rc).render();
    }
    Config tc = bs.config;  // the truth: the reference backend ignores the presets' switches
    tc.setBackend(referenceBackend().name, "bench truth");
    const Image truth = Pipeline(bs.scene, tc).render();
    for (size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      Result r;
      r.scene = bs.path;
      r.sceneLabel = bs.label;
      r.backend = keys[i].first;
      r.preset = keys[i].second->name;
      r.lossy = keys[i].second->lossy;
      r.presetComment = keys[i].second->comment;
      r.ms = c.ms;
      r.medianMs = median(c.ms);
      r.minMs = *std::min_element(c.ms.begin(), c.ms.end());
      r.maxMs = *std::max_element(c.ms.begin(), c.ms.end());
      r.stats = c.stats;
      const Cell* none = find(r.backend, "none");
      const Cell* thesis = find(baseline, r.preset);
      r.speedupVsNone = none && none != &c ? pairedSpeedup(c.ms, none->ms) : kNaN;
      r.speedupVsThesis = thesis && thesis != &c ? pairedSpeedup(c.ms, thesis->ms) : kNaN;
      r.noEffect = none && none != &c && sameWork(c.stats, none->stats) && sameImage(c.image, none->image);
      r.error = errorMetrics(reference, c.image, plan.flip);
      r.truth = errorMetrics(truth, c.image, plan.flip);
      if (r.lossy && plan.flip) r.flipMap = flipMapImage(truth, c.image);
      r.notApplicable = notApplicableKeys(*keys[i].second, c.config);
      r.image = c.image;
      results.push_back(std::move(r));
    }
  }
  return results;
}

// ---- writers ---------------------------------------------------------------------------------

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

// ---- scaling ---------------------------------------------------------------------------------

namespace {
struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * double(next() >> 11) * 0x1.0p-53; }
};
}  // namespace

Scene makeRandomScene(int spheres, int lights, uint64_t seed) {
  // Keep in step with tools/make_random_scene.py.
  SplitMix64 rng{seed};
  Scene s;
  const double side = 12.0 * std::sqrt(double(std::max(spheres, 1)));  // half-width of the field
  s.camera.eye = vec3(0.0f, float(1.1 * side + 60.0), float(-1.6 * side - 60.0));
  s.camera.target = vec3(0.0f);
  s.camera.up = vec3(0.0f, 1.0f, 0.0f);
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 1.0e7f;
  s.camera.fovDegrees = 60.0f;
  s.background = Color(0.05f, 0.05f, 0.1f);
  auto mat = [](const char* name, Color d, float refl) {
    Material m;
    m.name = name;
    m.ambient = d * 0.1f;
    m.diffuse = d;
    m.specular = Color(0.5f);
    m.shininess = 32.0f;
    m.reflection = refl;
    return m;
  };
  s.materials = {mat("red", Color(0.7f, 0.15f, 0.1f), 0.0f), mat("green", Color(0.2f, 0.6f, 0.2f), 0.2f),
                 mat("blue", Color(0.2f, 0.3f, 0.7f), 0.4f), mat("floor", Color(0.5f, 0.5f, 0.45f), 0.2f)};
  for (int i = 0; i < lights; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / std::max(lights, 1);
    Light l;
    l.position = vec3(float(0.6 * side * std::cos(a)), float(0.8 * side + 50.0), float(0.6 * side * std::sin(a)));
    l.ambient = Color(0.05f);
    l.diffuse = Color(float(0.9 / std::max(lights, 1)));
    l.specular = Color(0.5f);
    s.lights.push_back(l);
  }
  for (int i = 0; i < spheres; ++i) {
    Sphere sp;
    const double x = rng.uniform(-side, side), z = rng.uniform(-side, side);
    const double r = rng.uniform(2.0, 5.0), y = r + rng.uniform(0.0, 10.0);
    sp.center = vec3(float(x), float(y), float(z));
    sp.radius = float(r);
    sp.material = uint32_t(rng.next() % 3);
    s.spheres.push_back(sp);
  }
  Plane p;
  p.point = vec3(0.0f);
  p.normal = vec3(0.0f, 1.0f, 0.0f);
  p.material = 3;
  s.planes.push_back(p);
  return s;
}

double vmKb(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::strtod(line.c_str() + key.size(), nullptr);
  return 0.0;
}

ScalePoint measureScalePoint(int n, int lights, uint64_t seed, const std::string& backend,
                             const Config& config, int runs, int warmup) {
  ScalePoint p;
  p.n = n;
  p.backend = backend;
  p.startRssMb = vmKb("VmRSS") / 1024.0;
  const Scene scene = makeRandomScene(n, lights, seed);
  std::vector<Cell> cells(1);
  cells[0].label = std::to_string(n) + " spheres " + backend;
  cells[0].scene = &scene;
  cells[0].config = config;
  cells[0].config.setBackend(backend, "--backends");
  runInterleaved(cells, runs, warmup, nullptr);
  if (!cells[0].setupError.empty()) throw InputError(cells[0].setupError);
  p.medianMs = median(cells[0].ms);
  p.minMs = *std::min_element(cells[0].ms.begin(), cells[0].ms.end());
  p.maxMs = *std::max_element(cells[0].ms.begin(), cells[0].ms.end());
  p.buildMs = cells[0].buildMs;
  p.peakRssMb = vmKb("VmHWM") / 1024.0;
  return p;
}

// ---- files -----------------------------------------------------------------------------------

std::string findDataFile(const std::string& relative) {
  if (fs::exists(relative) || fs::path(relative).is_absolute()) return relative;
  std::error_code ec;
  if (const char* root = std::getenv("TWINTRACE_DATA"); root && fs::exists(fs::path(root) / relative, ec))
    return (fs::path(root) / relative).string();
  // From the executable up: a source tree (build/<preset>/src/twintrace) or an install prefix
  // (bin/twintrace beside share/twintrace).
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (int i = 0; i < 6 && !ec && !dir.empty(); ++i) {
    if (fs::exists(dir / relative, ec)) return (dir / relative).string();
    if (fs::exists(dir / TT_DATA_SUBDIR / relative, ec)) return (dir / TT_DATA_SUBDIR / relative).string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return relative;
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
