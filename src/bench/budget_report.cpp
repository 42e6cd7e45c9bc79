// The writers of `bench --budget`: text tables, JSON (every measurement) and the HTML page
// (heatmaps per backend and budget, time-vs-error Pareto fronts per scene with the budget lines).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/budget.h"
#include "metrics/statistics.h"
#include "util/files.h"
#include "util/strings.h"

namespace tt::bench {

namespace {

using Json = nlohmann::ordered_json;

std::string fmt(const char* f, double v) {
  return std::isfinite(v) ? util::formatted(f, v) : "-";
}

// The scenes and the backends in the order measured.
std::vector<std::string> rowsOf(const BudgetRun& run) {
  std::vector<std::string> rows;
  for (const CellResult& c : run.cells)
    if (std::find(rows.begin(), rows.end(), c.scene) == rows.end()) rows.push_back(c.scene);
  return rows;
}

const CellResult* findCell(const BudgetRun& run, const std::string& scene, const Resolution& r,
                           const std::string& b) {
  for (const CellResult& c : run.cells)
    if (c.scene == scene && c.resolution.label() == r.label() && c.backend == b) return &c;
  return nullptr;
}

std::string rowLabel(const BudgetRun& run, const std::string& scene) {
  for (const CellResult& c : run.cells)
    if (c.scene == scene)
      return c.scene.rfind("N=", 0) == 0 ? c.scene
                                         : c.scene + " (" + std::to_string(c.spheres) + ")";
  return scene;
}

std::string errorText(const Rung& r) {
  char b[64];
  std::snprintf(b, sizeof b, "F%.3f %llupx", r.flip, (unsigned long long)r.pixelsOver);
  return b;
}

// One table cell: what fits, its median and its error.
std::string cellText(const Answer& a) {
  const std::string spread = a.straddles ? "~" : "";
  switch (a.fit) {
    case Fit::Lossless:
      return a.rung.name + " " + fmt("%.1f", a.timing.medianMs) + spread;
    case Fit::Lossy:
      return a.rung.name + " " + fmt("%.1f", a.timing.medianMs) + spread + " " + errorText(a.rung);
    case Fit::NoFit:
      if (!std::isfinite(a.timing.medianMs))
        return "NO FIT: ~" + fmt("%.0f", a.timing.predictedMs) + " ms predicted";
      return "NO FIT: " + fmt("%.1f", a.timing.medianMs) + " ms needed" + spread;
    case Fit::Skipped:
      return "skipped (predicted far over)";
    case Fit::NotMeasured:
      return "not measured";
  }
  return "?";
}

const Answer* answerFor(const CellResult* c, size_t budget) {
  return c && budget < c->answers.size() ? &c->answers[budget] : nullptr;
}

void printFitTable(const BudgetRun& run, size_t k, const std::string& backend, std::FILE* out) {
  const double budget = run.options.budgetsMs[k];
  std::fprintf(
      out,
      "\nbudget %.1f ms (%.0f fps), backend %s: what fits (median ms; ~ = min..max straddles the "
      "budget)\n",
      budget, 1000.0 / budget, backend.c_str());
  std::fprintf(out, "%-14s", "scene");
  for (const Resolution& r : run.options.resolutions)
    std::fprintf(out, " %-46s", r.label().c_str());
  std::fprintf(out, "\n");
  for (const std::string& s : rowsOf(run)) {
    std::fprintf(out, "%-14s", rowLabel(run, s).c_str());
    for (const Resolution& r : run.options.resolutions) {
      const Answer* a = answerFor(findCell(run, s, r, backend), k);
      std::fprintf(out, " %-46s", a ? cellText(*a).c_str() : "-");
    }
    std::fprintf(out, "\n");
  }
}

// The fastest lossless median of a cell (NaN when none was timed).
double bestLossless(const CellResult* c) {
  double best = kUnmeasured;
  if (!c) return best;
  for (const Measured& m : c->measured)
    if (!m.rung.lossy && std::isfinite(m.timing.medianMs) && !(m.timing.medianMs >= best))
      best = m.timing.medianMs;
  return best;
}

void printComparison(const BudgetRun& run, std::FILE* out) {
  const auto& bs = run.options.backends;
  if (bs.size() < 2) return;
  std::fprintf(out, "\nhand-written vs Embree: fastest lossless median, %s / %s (ms, ratio)\n",
               bs[0].c_str(), bs[1].c_str());
  std::fprintf(out, "%-14s", "scene");
  for (const Resolution& r : run.options.resolutions)
    std::fprintf(out, " %-26s", r.label().c_str());
  std::fprintf(out, "\n");
  for (const std::string& s : rowsOf(run)) {
    std::fprintf(out, "%-14s", rowLabel(run, s).c_str());
    for (const Resolution& r : run.options.resolutions) {
      const double a = bestLossless(findCell(run, s, r, bs[0])),
                   b = bestLossless(findCell(run, s, r, bs[1]));
      const std::string t =
          fmt("%.1f", a) + " / " + fmt("%.1f", b) + " (" + fmt("%.2fx", a / b) + ")";
      std::fprintf(out, " %-26s", t.c_str());
    }
    std::fprintf(out, "\n");
  }
}

// The best answer of any backend for one scene, resolution and budget: lossless first, then the
// lossy one of least FLIP; nullptr when none fits.
const Answer* bestFit(const BudgetRun& run, const std::string& scene, const Resolution& r,
                      size_t k) {
  const Answer* best = nullptr;
  auto rank = [](const Answer* a) { return a->fit == Fit::Lossless ? -1.0 : a->rung.flip; };
  for (const std::string& b : run.options.backends) {
    const Answer* a = answerFor(findCell(run, scene, r, b), k);
    if (a && (a->fit == Fit::Lossless || a->fit == Fit::Lossy) && (!best || rank(a) < rank(best)))
      best = a;
  }
  return best;
}

int spheresOf(const BudgetRun& run, const std::string& scene) {
  for (const CellResult& c : run.cells)
    if (c.scene == scene) return c.spheres;
  return 0;
}

// What fits one resolution at budget k: "scene1, scene3 and N=1000 lossless, N=100000 lossy
// (F0.117)".
std::string fitsAt(const BudgetRun& run, const Resolution& r, size_t k) {
  std::vector<std::string> named;
  int losslessN = 0, lossyN = 0;
  double lossyFlip = 0.0;
  for (const std::string& s : rowsOf(run)) {
    const Answer* a = bestFit(run, s, r, k);
    if (!a) continue;
    const bool lossless = a->fit == Fit::Lossless;
    const int n = spheresOf(run, s);
    if (s.rfind("N=", 0) != 0) {
      named.push_back(lossless ? s : s + " (lossy)");
    } else if (lossless) {
      losslessN = std::max(losslessN, n);
    } else if (n > lossyN) {
      lossyN = n, lossyFlip = a->rung.flip;
    }
  }
  std::vector<std::string> parts = named;
  if (losslessN > 0) parts.push_back("N=" + std::to_string(losslessN) + " lossless");
  if (lossyN > losslessN)
    parts.push_back("N=" + std::to_string(lossyN) + " lossy (" + fmt("F%.3f", lossyFlip) + ")");
  return r.label() + ": " + (parts.empty() ? std::string("nothing") : util::join(parts, ", "));
}

// The answer in one sentence per budget, best backend per cell, largest generated scene that fits.
void printAnswer(const BudgetRun& run, std::FILE* out) {
  std::fprintf(out, "\nthe answer (any backend; N=: the most spheres that fit%s):\n",
               run.complete ? "" : "; a partial run: unmeasured cells count as no fit");
  for (size_t k = 0; k < run.options.budgetsMs.size(); ++k) {
    const double ms = run.options.budgetsMs[k];
    std::vector<std::string> parts;
    for (const Resolution& r : run.options.resolutions) parts.push_back(fitsAt(run, r, k));
    std::fprintf(out, "At %s ms (%s fps) fits %s.\n", fmt("%.1f", ms).c_str(),
                 fmt("%.0f", 1000.0 / ms).c_str(), util::join(parts, "; ").c_str());
  }
}

void printThesis(const BudgetRun& run, std::FILE* out) {
  if (run.thesis.empty()) return;
  std::fprintf(
      out,
      "\nthe thesis's answer (Tab C.1, 320x240, Pentium III 863 MHz, s/frame) beside today "
      "(ms/frame, %d threads)\n%-8s %-8s %-22s %-22s %-22s %-22s\n",
      run.machine.threads, "scene", "backend", "none", "no quality loss", "quality loss", "both");
  for (const ThesisRow& t : run.thesis) {
    std::fprintf(out, "%-8s %-8s", t.scene.c_str(), t.backend.c_str());
    for (size_t i = 0; i < t.todayMs.size(); ++i) {
      const double p = i < t.published.size() ? t.published[i] : kUnmeasured;
      const std::string s = fmt("%.2f s", p) + " -> " + fmt("%.2f ms", t.todayMs[i]);
      std::fprintf(out, " %-22s", s.c_str());
    }
    std::fprintf(out, "\n");
  }
  std::fprintf(
      out,
      "2004: the fastest (everything on, scene 2) was 0.19 s = 5 fps: no scene reached 30 or 60 "
      "fps even with quality given up.\n");
}

Json timingJson(const Timing& t) {
  return Json{{"runs_ms", t.ms},     {"median_ms", t.medianMs}, {"min_ms", t.minMs},
              {"max_ms", t.maxMs},   {"build_ms", t.buildMs},   {"predicted_ms", t.predictedMs},
              {"skipped", t.skipped}};
}

Json rungJson(const Rung& r) {
  Json sets = Json::object();
  for (const auto& [k, v] : r.sets) sets[k] = v;
  return Json{{"name", r.name},
              {"lossy", r.lossy},
              {"tier", r.tier},
              {"flip", r.flip},
              {"pixels_over_1_255", r.pixelsOver},
              {"sets", sets}};
}

Json cellJson(const CellResult& c) {
  Json measured = Json::array(), answers = Json::array();
  for (const Measured& m : c.measured)
    measured.push_back(Json{{"config", rungJson(m.rung)}, {"timing", timingJson(m.timing)}});
  for (const Answer& a : c.answers)
    answers.push_back(Json{{"budget_ms", a.budgetMs},
                           {"fit", fitName(a.fit)},
                           {"config", rungJson(a.rung)},
                           {"timing", timingJson(a.timing)},
                           {"straddles", a.straddles},
                           {"note", a.note}});
  return Json{{"scene", c.scene},
              {"spheres", c.spheres},
              {"resolution", c.resolution.label()},
              {"backend", c.backend},
              {"answers", answers},
              {"measured", measured},
              {"lossless_image_pixels_over_reference", c.losslessPixelsOver},
              {"seconds", c.seconds}};
}

Json errorsJson(const BudgetRun& run) {
  Json out = Json::array();
  for (const ErrorSet& e : run.errors) {
    Json rungs = Json::object();
    for (const auto& [name, m] : e.errors)
      rungs[name] = Json{{"flip", m.flip},
                         {"pixels_over_1_255", m.pixelsOver},
                         {"mae", m.meanAbs},
                         {"psnr", m.psnr}};
    out.push_back(Json{
        {"scene", e.scene}, {"resolution", e.resolution}, {"truth", e.truth}, {"rungs", rungs}});
  }
  return out;
}

Json machineJson(const Machine& m) {
  return Json{{"cpu", m.cpu},
              {"cores", m.cores},
              {"threads", m.threads},
              {"loadavg_before", m.loadBefore},
              {"loadavg_after", m.loadAfter},
              {"loaded", loadedMachine(m)},
              {"date", m.date},
              {"commit", m.commit},
              {"march", m.march}};
}

Json shardsJson(const BudgetRun& run) {
  Json out = Json::array();
  for (const BudgetShard& s : run.shards)
    out.push_back(Json{{"shard", s.shard},
                       {"machine", machineJson(s.machine)},
                       {"scenes", s.scenes},
                       {"seconds", s.seconds}});
  return out;
}

Json runJson(const BudgetRun& run) {
  const BudgetOptions& o = run.options;
  Json res = Json::array(), ladder = Json::array(), cells = Json::array(), thesis = Json::array();
  for (const Resolution& r : o.resolutions) res.push_back(r.label());
  for (const Rung& r : run.ladder) ladder.push_back(rungJson(r));
  for (const CellResult& c : run.cells) cells.push_back(cellJson(c));
  for (const ThesisRow& t : run.thesis)
    thesis.push_back(Json{{"scene", t.scene},
                          {"backend", t.backend},
                          {"rows", {"none", "lossless", "lossy", "both"}},
                          {"published_s", t.published},
                          {"today_ms", t.todayMs}});
  return Json{{"tool", "twintrace bench --budget"},
              {"command", o.command},
              {"complete", run.complete},
              {"stop_reason", run.stopReason},
              {"seconds", run.seconds},
              {"shard", o.shard.text()},
              {"all_scenes", run.allScenes},
              {"shards", shardsJson(run)},
              {"machine", machineJson(run.machine)},
              {"budgets_ms", o.budgetsMs},
              {"resolutions", res},
              {"spheres", o.spheres},
              {"backends", o.backends},
              {"runs", o.runs},
              {"warmup", o.warmup},
              {"far_factor", o.farFactor},
              {"error_reference", run.reference},
              {"ladder", ladder},
              {"errors", errorsJson(run)},
              {"cells", cells},
              {"thesis_c1", thesis}};
}

}  // namespace

namespace {

void printMachine(const Machine& m, const BudgetRun& run, std::FILE* out) {
  std::fprintf(
      out,
      "bench --budget: %s%s, %d cores, %d render threads%s; %s; %d timed runs after %d warm-up, "
      "interleaved, medians; error vs %s\n",
      m.cpu.c_str(), m.march.empty() ? "" : (" (" + m.march + ")").c_str(), m.cores, m.threads,
      m.date.empty() ? "" : ("; measured " + m.date + ", commit " + m.commit).c_str(),
      loadText(m).c_str(), run.options.runs, run.options.warmup, run.reference.c_str());
}

}  // namespace

void printBudgetTables(const BudgetRun& run, std::FILE* out) {
  if (run.shards.size() <= 1)
    printMachine(run.shards.empty() ? run.machine : run.shards[0].machine, run, out);
  for (const BudgetShard& s : run.shards) {  // a merged run: each row's cells come from one shard
    if (run.shards.size() == 1) break;       // a whole run read back
    std::fprintf(out, "shard %s (%s): ", s.shard.c_str(), util::join(s.scenes, ", ").c_str());
    printMachine(s.machine, run, out);
  }
  if (!run.options.shard.whole())
    std::fprintf(out, "shard %s of %zu scenes: %s\n", run.options.shard.text().c_str(),
                 run.allScenes.size(),
                 rowsOf(run).empty() ? "none" : util::join(rowsOf(run), ", ").c_str());
  if (!run.complete)
    std::fprintf(out, "PARTIAL RUN: %s; unmeasured cells say so\n", run.stopReason.c_str());
  for (size_t k = 0; k < run.options.budgetsMs.size(); ++k)
    for (const std::string& b : run.options.backends) printFitTable(run, k, b, out);
  std::fprintf(out,
               "\nerror: F = mean FLIP, px = pixels over 1/255; NO FIT = does not fit even at the "
               "lossiest setting, with the time that setting needs\n");
  printComparison(run, out);
  printThesis(run, out);
  printAnswer(run, out);
}

namespace {
double firstLoad(const std::string& loadavg) {  // "0.42 0.50 0.61 1/234 567": the 1-minute average
  return std::strtod(loadavg.c_str(), nullptr);
}
}  // namespace

// The load after the run less the run's own render threads (they were the load of its last minute).
static double otherLoadAfter(const Machine& m) {
  return std::max(0.0, firstLoad(m.loadAfter) - m.threads);
}

bool loadedMachine(const Machine& m) {
  const double limit = kLoadedPerCore * std::max(1, m.cores);
  return firstLoad(m.loadBefore) > limit || otherLoadAfter(m) > limit;
}

std::string loadText(const Machine& m) {
  const std::string loads = "load " + fmt("%.2f", firstLoad(m.loadBefore)) + " before, " +
                            fmt("%.2f", firstLoad(m.loadAfter)) + " after with its " +
                            std::to_string(m.threads) + " threads, " + std::to_string(m.cores) +
                            " cores";
  if (!loadedMachine(m)) return "idle (" + loads + ")";
  return "LOADED (" + loads + ", over " + fmt("%.1f", kLoadedPerCore) +
         " a core): timings pessimistic";
}

std::string budgetJson(const BudgetRun& run) {
  return runJson(run).dump(1) + "\n";
}

void writeBudgetJson(const BudgetRun& run, const std::string& path) {
  util::writeTextAtomically(path, budgetJson(run));
}

// ---- the HTML page ---------------------------------------------------------------------------

namespace {

using util::htmlEscape;

std::string heatColour(const Answer& a) {
  switch (a.fit) {
    case Fit::Lossless:
      return "#4caf50";
    case Fit::NoFit:
      return "#37474f";
    case Fit::Skipped:
      return "#90a4ae";
    case Fit::NotMeasured:
      return "#ffffff";
    case Fit::Lossy:
      break;
  }
  const double t =
      std::sqrt(std::clamp(a.rung.flip / 0.15, 0.0, 1.0));  // yellow (tiny error) .. red
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", 255, int(235 - 190 * t), int(59 - 20 * t));
  return b;
}

std::string heatmap(const BudgetRun& run, size_t k, const std::string& backend) {
  std::ostringstream h;
  h << "<table class='heat'><caption>" << htmlEscape(backend) << ", "
    << fmt("%.1f", run.options.budgetsMs[k]) << " ms</caption><tr><th>scene</th>";
  for (const Resolution& r : run.options.resolutions) h << "<th>" << r.label() << "</th>";
  h << "</tr>\n";
  for (const std::string& s : rowsOf(run)) {
    h << "<tr><th>" << htmlEscape(rowLabel(run, s)) << "</th>";
    for (const Resolution& r : run.options.resolutions) {
      const Answer* a = answerFor(findCell(run, s, r, backend), k);
      if (!a) {
        h << "<td></td>";
        continue;
      }
      const bool dark = a->fit == Fit::NoFit;
      h << "<td style='background:" << heatColour(*a) << (dark ? ";color:white" : "") << "' title='"
        << htmlEscape(a->note) << "'>" << htmlEscape(cellText(*a)) << "</td>";
    }
    h << "</tr>\n";
  }
  return h.str() + "</table>\n";
}

struct Point {
  double ms, err;
  std::string label;
  bool lossy;
};

std::vector<Point> pointsOf(const CellResult* c) {
  std::vector<Point> pts;
  if (!c) return pts;
  for (const Measured& m : c->measured)
    if (std::isfinite(m.timing.medianMs) && m.timing.medianMs > 0)
      pts.push_back(
          {m.timing.medianMs, m.rung.lossy ? m.rung.flip : 0.0, m.rung.name, m.rung.lossy});
  return pts;
}

// Time (log x) against error (y) for one scene and resolution: every measured configuration of
// each backend, its Pareto front, and the budget lines.
std::string paretoSvg(const BudgetRun& run, const std::string& scene, const Resolution& r) {
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  const double W = 340, H = 240, L = 50, R = 10, T = 22, B = 36;
  std::vector<std::vector<Point>> series;
  double lo = 1e9, hi = 0, ymax = 0.01;
  for (const std::string& b : run.options.backends)
    series.push_back(pointsOf(findCell(run, scene, r, b)));
  for (const auto& s : series)
    for (const Point& p : s) {
      lo = std::min(lo, p.ms);
      hi = std::max(hi, p.ms);
      ymax = std::max(ymax, p.err * 1.15);
    }
  for (double b : run.options.budgetsMs) lo = std::min(lo, b), hi = std::max(hi, b);
  lo /= 1.5, hi *= 1.5;
  auto X = [&](double v) { return L + std::log(v / lo) / std::log(hi / lo) * (W - L - R); };
  auto Y = [&](double v) { return H - B - v / ymax * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='10'>"
    << "<rect width='100%' height='100%' fill='white' stroke='#ccc'/><text x='" << L
    << "' y='14' font-weight='bold'>" << htmlEscape(rowLabel(run, scene) + ", " + r.label())
    << "</text>"
    << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B
    << "' stroke='black'/>"
    << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B
    << "' stroke='black'/>";
  for (double v = std::pow(10.0, std::floor(std::log10(lo))); v <= hi; v *= 10)
    if (v >= lo)
      o << "<text x='" << X(v) << "' y='" << H - B + 12 << "' text-anchor='middle'>" << fmt("%g", v)
        << "</text>";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 6
    << "' text-anchor='middle'>median ms (log)</text>"
    << "<text x='4' y='" << T + 8 << "'>FLIP</text><text x='" << L - 4 << "' y='"
    << Y(ymax / 1.15) + 3 << "' text-anchor='end'>" << fmt("%.3f", ymax / 1.15) << "</text>";
  for (double b : run.options.budgetsMs)
    o << "<line x1='" << X(b) << "' y1='" << T << "' x2='" << X(b) << "' y2='" << H - B
      << "' stroke='#ff9800' stroke-dasharray='5 3'/><text x='" << X(b) + 2 << "' y='" << H - B - 4
      << "' fill='#e65100'>" << fmt("%.1f", b) << " ms</text>";
  for (size_t s = 0; s < series.size(); ++s) {
    const char* col = colours[s % 4];
    std::vector<std::pair<double, double>> xy;
    for (const Point& p : series[s]) xy.emplace_back(p.ms, p.err);
    o << "<polyline fill='none' stroke='" << col << "' points='";
    for (size_t i : paretoFront(xy)) o << X(xy[i].first) << ',' << Y(xy[i].second) << ' ';
    o << "'/>";
    for (const Point& p : series[s])
      o << "<circle cx='" << X(p.ms) << "' cy='" << Y(p.err) << "' r='3' fill='"
        << (p.lossy ? "white" : col) << "' stroke='" << col << "'><title>"
        << htmlEscape(run.options.backends[s] + " " + p.label) << ": " << fmt("%.2f", p.ms)
        << " ms, FLIP " << fmt("%.4f", p.err) << "</title></circle>";
    o << "<text x='" << L + 6 + 60 * s << "' y='" << T + 10 << "' fill='" << col << "'>&#9679; "
      << htmlEscape(run.options.backends[s]) << "</text>";
  }
  return o.str() + "</svg>\n";
}

std::string thesisHtml(const BudgetRun& run) {
  if (run.thesis.empty()) return "";
  std::ostringstream h;
  h << "<h2>The thesis's answer beside today's</h2><p>Tab C.1 (Appendix C): 320x240 on a Pentium "
       "III 863 MHz, "
       "seconds per frame; today: median ms per frame on "
    << run.machine.threads
    << " threads. In 2004 the fastest setting (scene 2, everything on) ran at 0.19 s, "
       "5 fps: no scene fitted 30 or 60 fps at any "
       "quality.</p><table><tr><th>scene</th><th>backend</th>"
       "<th>none</th><th>no quality loss</th><th>quality loss</th><th>both</th></tr>\n";
  for (const ThesisRow& t : run.thesis) {
    h << "<tr><td>" << htmlEscape(t.scene) << "</td><td>" << htmlEscape(t.backend) << "</td>";
    for (size_t i = 0; i < t.todayMs.size(); ++i)
      h << "<td>" << fmt("%.2f s", i < t.published.size() ? t.published[i] : kUnmeasured)
        << " &rarr; " << fmt("%.2f ms", t.todayMs[i]) << "</td>";
    h << "</tr>\n";
  }
  return h.str() + "</table>\n";
}

std::string headerHtml(const BudgetRun& run) {
  const Machine& m = run.machine;
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset='utf-8'><title>twintrace bench "
       "--budget</title><style>"
       "body{font-family:sans-serif;margin:20px;max-width:1500px} "
       "table{border-collapse:collapse;font-size:11px;margin:6px} td,th{border:1px solid "
       "#bbb;padding:3px 5px}"
       " caption{font-weight:bold;text-align:left}"
       " .row{display:flex;flex-wrap:wrap;gap:8px;align-items:flex-start}</style></head><body>\n"
       "<h1>What has to be given up to ray trace in real time on this computer</h1>\n<p>"
    << htmlEscape(m.cpu) << " " << htmlEscape(m.march) << ", " << m.cores << " cores, " << m.threads
    << " render threads; measured " << htmlEscape(m.date) << ", commit " << htmlEscape(m.commit)
    << "; " << (loadedMachine(m) ? "<b style='color:#b71c1c'>" : "<b>") << htmlEscape(loadText(m))
    << "</b>. " << run.options.runs << " timed frames after " << run.options.warmup
    << " warm-up per configuration, interleaved; budgets compared with medians. Error: mean FLIP "
       "and "
       "pixels over 1/255 against "
    << htmlEscape(run.reference) << ".</p>\n<p><code>" << htmlEscape(run.options.command)
    << "</code></p>\n";
  if (!run.complete)
    h << "<p style='color:#b71c1c'><b>Partial run</b>: " << htmlEscape(run.stopReason) << ".</p>\n";
  return h.str();
}

}  // namespace

void writeBudgetReport(const BudgetRun& run, const std::string& dir) {
  std::ostringstream h;
  h << headerHtml(run)
    << "<h2>Heatmaps: the error paid to fit</h2><p>green: lossless fits; yellow to red: the lossy "
       "setting "
       "that fits (mean FLIP, redder = more); dark: does not fit even at the lossiest setting; "
       "grey: skipped "
       "(predicted far over budget). ~ marks a spread that straddles the budget.</p>\n";
  for (size_t k = 0; k < run.options.budgetsMs.size(); ++k) {
    h << "<div class='row'>";
    for (const std::string& b : run.options.backends) h << heatmap(run, k, b);
    h << "</div>\n";
  }
  h << thesisHtml(run)
    << "<h2>Time against error per scene (Pareto fronts, budget lines dashed)</h2>"
    << "<p>filled: lossless, hollow: lossy; only what the search measured is shown (it stops at "
       "the "
       "first fit).</p>\n";
  for (const std::string& s : rowsOf(run)) {
    h << "<div class='row'>";
    for (const Resolution& r : run.options.resolutions) h << paretoSvg(run, s, r);
    h << "</div>\n";
  }
  h << "</body></html>\n";
  util::writeTextAtomically((std::filesystem::path(dir) / "index.html").string(), h.str());
}

}  // namespace tt::bench
