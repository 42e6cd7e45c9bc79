#include "bench/budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "metrics/statistics.h"
#include "scene/settings.h"
#include "util/files.h"
#include "util/progress.h"
#include "util/strings.h"

namespace tt::bench {

// ---- the search ------------------------------------------------------------------------------

Timing timingOf(std::vector<double> ms, double buildMs) {
  Timing t;
  t.buildMs = buildMs;
  if (!ms.empty()) {
    t.medianMs = median(ms);
    t.minMs = *std::min_element(ms.begin(), ms.end());
    t.maxMs = *std::max_element(ms.begin(), ms.end());
  }
  t.ms = std::move(ms);
  return t;
}

const char* fitName(Fit fit) {
  switch (fit) {
    case Fit::Lossless:
      return "lossless";
    case Fit::Lossy:
      return "lossy";
    case Fit::NoFit:
      return "does not fit";
    case Fit::Skipped:
      return "skipped";
    case Fit::NotMeasured:
      return "not measured";
  }
  return "?";
}

static bool fits(const Timing& t, double budgetMs) {
  return t.skipped.empty() && std::isfinite(t.medianMs) && t.medianMs <= budgetMs;
}

static bool straddles(const Timing& t, double budgetMs) {
  return std::isfinite(t.minMs) && t.ms.size() > 1 && t.minMs <= budgetMs && t.maxMs > budgetMs;
}

static Answer answer(double budgetMs, Fit fit, const Rung& rung, const Timing& timing,
                     std::string note) {
  Answer a;
  a.budgetMs = budgetMs;
  a.fit = fit;
  a.rung = rung;
  a.timing = timing;
  a.straddles = straddles(timing, budgetMs);
  a.note = std::move(note);
  if (a.straddles)
    a.note += std::string(a.note.empty() ? "" : "; ") + "min..max spread straddles the budget";
  return a;
}

std::string msText(double ms) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", ms);
  return b;
}

// The lossless candidate with the lowest median (pruned ones count with their probe frame).
static int fastest(const std::vector<Timing>& t) {
  int best = -1;
  for (size_t i = 0; i < t.size(); ++i)
    if (std::isfinite(t[i].medianMs) && (best < 0 || t[i].medianMs < t[size_t(best)].medianMs))
      best = int(i);
  return best;
}

Answer searchCell(const std::vector<Rung>& lossless, const LadderFn& ladder, double budgetMs,
                  const MeasureFn& measure) {
  if (lossless.empty())
    return answer(budgetMs, Fit::NotMeasured, Rung{}, Timing{}, "no lossless candidate");
  const std::vector<Timing> t = measure(lossless);
  const int best = fastest(t);
  if (best < 0) {
    std::string why = t.front().skipped.empty() ? "no candidate could be timed" : t.front().skipped;
    return answer(budgetMs, Fit::Skipped, lossless.front(), t.front(), why);
  }
  const Rung& base = lossless[size_t(best)];
  if (fits(t[size_t(best)], budgetMs))
    return answer(budgetMs, Fit::Lossless, base, t[size_t(best)], "");
  const std::vector<Rung> rungs = ladder(base);
  if (rungs.empty()) return answer(budgetMs, Fit::NoFit, base, t[size_t(best)], "no lossy rung");
  // The cheapest rung first: when even it does not fit, nothing on the ladder is worth timing.
  const auto flagged =
      std::find_if(rungs.begin(), rungs.end(), [](const Rung& r) { return r.probeFirst; });
  const Rung& cheapest = flagged != rungs.end() ? *flagged : rungs.back();
  const Timing lossiest = measure({cheapest}).front();
  if (!fits(lossiest, budgetMs))
    return answer(budgetMs, Fit::NoFit, cheapest, lossiest,
                  "does not fit even at the lossiest setting" +
                      (lossiest.skipped.empty() ? "" : " (" + lossiest.skipped + ")"));
  for (const Rung& r : rungs) {
    const Timing rt = measure({r}).front();
    if (fits(rt, budgetMs)) return answer(budgetMs, Fit::Lossy, r, rt, "");
  }
  return answer(budgetMs, Fit::Lossy, cheapest, lossiest,
                "");  // not reached: the cheapest one fits
}

double predictMs(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  const size_t n = std::min(xs.size(), ys.size());
  if (n == 0 || !(xs[n - 1] > 0) || !(ys[n - 1] > 0)) return kUnmeasured;
  double k = 1.0;
  if (n >= 2 && xs[n - 2] > 0 && ys[n - 2] > 0 && xs[n - 1] != xs[n - 2])
    k = std::clamp(std::log(ys[n - 1] / ys[n - 2]) / std::log(xs[n - 1] / xs[n - 2]), 0.0, 2.0);
  return ys[n - 1] * std::pow(x / xs[n - 1], k);
}

// ---- parsing ---------------------------------------------------------------------------------

static double number(const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end || !std::isfinite(v) || v <= 0)
    throw InputError(std::string(what) + " needs positive numbers, got '" + s + "'");
  return v;
}

std::vector<double> parseBudgets(const std::string& text) {
  std::vector<double> out;
  for (const std::string& s : util::splitList(text)) out.push_back(number(s, "--budget"));
  if (out.empty()) throw InputError("--budget needs milliseconds, e.g. 16.7 or 16.7,33.3");
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Resolution> parseResolutions(const std::string& text) {
  std::vector<Resolution> out;
  for (const std::string& s : util::splitList(text)) {
    const size_t x = s.find('x');
    Resolution r;
    if (x != std::string::npos) {
      r.width = int(number(s.substr(0, x), "--resolutions"));
      r.height = int(number(s.substr(x + 1), "--resolutions"));
    }
    if (x == std::string::npos || r.width > 16384 || r.height > 16384 || r.label() != s)
      throw InputError("--resolutions needs WxH items like 640x480, got '" + s + "'");
    out.push_back(r);
  }
  if (out.empty()) throw InputError("--resolutions needs at least one WxH");
  return out;
}

std::vector<int> parseSpheres(const std::string& text) {
  std::vector<int> out;
  for (const std::string& s : util::splitList(text)) {
    const auto n = util::parseUnsigned(s);
    if (!n || *n > 100000000u) throw InputError("--spheres needs sphere counts, got '" + s + "'");
    out.push_back(int(*n));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// ---- the verb --------------------------------------------------------------------------------

const char* budgetHelp() {
  return "  --budget MS[,MS]   frame budget(s) in ms (16.7 = 60 fps, 33.3 = 30 fps): per scene, "
         "resolution\n"
         "                     and backend the fastest lossless preset that fits, else the first "
         "lossy\n"
         "                     setting (ordered by FLIP against the thesis/none image) that fits\n"
         "  --resolutions L    with --budget: WxH list (default "
         "320x240,640x480,1280x720,1920x1080)\n"
         "  --spheres L        with --budget: generated scenes (default 10,...,1000000); the "
         "thesis\n"
         "                     scenes 1-3 (or the SCENES given) are measured too\n"
         "  --max-minutes M    with --budget: stop after M minutes and write what was measured\n";
}

int runBudgetCommand(const BudgetRequest& q) {
  BudgetOptions o;
  o.budgetsMs = parseBudgets(q.budgets);
  if (!q.resolutions.empty()) o.resolutions = parseResolutions(q.resolutions);
  if (!q.spheres.empty()) o.spheres = parseSpheres(q.spheres);
  if (!q.maxMinutes.empty()) o.maxMinutes = number(q.maxMinutes, "--max-minutes");
  if (!q.backends.empty()) o.backends = q.backends;
  o.sets = q.sets;
  if (q.runs > 0) o.runs = q.runs;
  if (q.warmup >= 0) o.warmup = q.warmup;
  o.flip = q.flip;
  o.command = q.command;
  o.shard = q.shard;
  o.thesisScenes = q.scenes;
  if (o.thesisScenes.empty()) o.thesisScenes = thesisScenePaths();
  const std::vector<Preset> presets = loadPresets(util::findDataFile(q.presetsFile));
  const util::Progress progress = util::stderrProgress("budget", "cell");
  const BudgetRun run = runBudget(o, presets, &progress);
  printBudgetTables(run, stdout);
  if (!q.json.empty()) writeBudgetJson(run, q.json);
  if (!q.report.empty()) {
    writeBudgetReport(run, q.report);
    std::printf("\nreport: %s/index.html\n", q.report.c_str());
  }
  return 0;
}

CellSpent spentOf(const CellResult& cell) {
  CellSpent s;
  s.seconds = cell.seconds;
  for (const Measured& m : cell.measured)
    if (m.timing.buildMs > 0) ++s.builds, s.buildSeconds += m.timing.buildMs / 1000.0;
  return s;
}

}  // namespace tt::bench
