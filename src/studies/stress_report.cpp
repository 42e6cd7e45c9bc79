// The stress study's totals, winners, tables and JSON, and the `twintrace stress` run.
#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "scene/config.h"
#include "studies/stress.h"
#include "util/files.h"

namespace tt {

FormulaResult formulaTotal(const StressReport& report, const std::string& formula) {
  FormulaResult t;
  t.formula = formula;
  for (const RegimeResult& r : report.regimes)
    for (const FormulaResult& f : r.formulas) {
      if (f.formula != formula) continue;
      t.rays += f.rays;
      t.falseHits += f.falseHits;
      t.falseMisses += f.falseMisses;
      t.wrongObject += f.wrongObject;
      t.ambiguous += f.ambiguous;
      t.hits += f.hits;
      t.logP99 += std::log(std::max(f.tErrP99, 1e-12));
      ++t.regimes;
      t.tErrMedian = std::max(t.tErrMedian, f.tErrMedian);  // worst regime
      t.tErrP99 = std::max(t.tErrP99, f.tErrP99);
      t.tErrMax = std::max(t.tErrMax, f.tErrMax);
    }
  return t;
}

OffsetResult offsetTotal(const StressReport& report, const std::string& method) {
  OffsetResult t;
  t.method = method;
  for (const RegimeResult& r : report.regimes)
    for (const OffsetResult& o : r.offsets) {
      if (o.method != method) continue;
      t.rays += o.rays;
      t.selfHits += o.selfHits;
      t.lost += o.lost;
      t.medianOffset = std::max(t.medianOffset, o.medianOffset);  // worst regime
    }
  return t;
}

std::string winningFormula(const StressReport& report) {
  std::string best;
  FormulaResult bestT;
  // Among the formulas intersect.method can select; Embree's is shown for comparison only.
  for (const char* f : {"naive", "robust"}) {
    const FormulaResult t = formulaTotal(report, f);
    if (t.rays == 0) continue;
    if (best.empty() || t.misclassified() < bestT.misclassified() ||
        (t.misclassified() == bestT.misclassified() && t.tErrP99 < bestT.tErrP99)) {
      best = f;
      bestT = t;
    }
  }
  return best;
}

std::string winningOffset(const StressReport& report) {
  std::string best;
  OffsetResult bestT;
  for (const char* m : kStressOffsets) {
    const OffsetResult t = offsetTotal(report, m);
    const uint64_t bad = t.selfHits + t.lost, bestBad = bestT.selfHits + bestT.lost;
    if (best.empty() || bad < bestBad || (bad == bestBad && t.medianOffset < bestT.medianOffset)) {
      best = m;
      bestT = t;
    }
  }
  return best;
}

namespace {

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

std::string percent(uint64_t n, uint64_t of) {
  if (of == 0) return "-";
  if (n == 0) return "0";
  return fmt("%.3g%%", 100.0 * double(n) / double(of));
}

}  // namespace

std::string formatStressReport(const StressReport& report) {
  std::string out;
  out += fmt("Ray/sphere in float vs a long-double reference (%llu primary rays, %llu secondary, %.1f s)\n\n",
             (unsigned long long)report.primaryRays, (unsigned long long)report.secondaryRays,
             report.seconds);
  for (const RegimeResult& r : report.regimes) out += fmt("  %-12s %s\n", r.name.c_str(), r.description.c_str());
  if (!report.embreeNote.empty()) out += "  (no embree column: " + report.embreeNote + ")\n";
  out += "\nIntersection: miscl. = false hits + false misses + wrong sphere, beyond the rounding of the\n"
          "float inputs (ambig.: within it, either answer is right); t error = |t-tRef|/tRef\n";
  out += fmt("%-12s %-7s %9s %9s %9s %9s %9s %10s %10s %10s\n", "regime", "formula", "rays", "miscl.",
             "falseHit", "falseMiss", "ambig.", "t err med", "t err p99", "t err max");
  auto formulaRow = [&](const std::string& regime, const FormulaResult& f) {
    out += fmt("%-12s %-7s %9llu %9s %9llu %9llu %9llu %10.2e %10.2e %10.2e\n", regime.c_str(), f.formula.c_str(),
               (unsigned long long)f.rays, percent(f.misclassified(), f.rays).c_str(),
               (unsigned long long)f.falseHits, (unsigned long long)f.falseMisses,
               (unsigned long long)f.ambiguous, f.tErrMedian,
               f.tErrP99, f.tErrMax);
  };
  for (const RegimeResult& r : report.regimes)
    for (const FormulaResult& f : r.formulas) formulaRow(r.name, f);
  for (const char* f : kStressFormulas) {
    const FormulaResult t = formulaTotal(report, f);
    if (t.rays) formulaRow("ALL (worst)", t);
  }
  out += "\nShadow acne: % of shadow + reflection rays from robust hits that hit their own sphere\n";
  out += "(inside: [lost %] = pushed through the wall, missed the far side); epsilon = 1e-3;\n"
         "pbrt = reprojected sphere point + its error bound, as the renderer does\n";
  out += fmt("%-12s %9s", "regime", "rays");
  for (const char* m : kStressOffsets) out += fmt(" %14s", m);
  out += "\n";
  auto offsetRow = [&](const std::string& regime, const std::vector<OffsetResult>& offs) {
    out += fmt("%-12s %9llu", regime.c_str(), (unsigned long long)(offs.empty() ? 0 : offs[0].rays));
    for (const OffsetResult& o : offs) {
      std::string cell = percent(o.selfHits, o.rays);
      if (o.lost) cell += " [" + percent(o.lost, o.rays) + "]";
      out += fmt(" %14s", cell.c_str());
    }
    out += "\n";
  };
  for (const RegimeResult& r : report.regimes) offsetRow(r.name, r.offsets);
  std::vector<OffsetResult> totals;
  for (const char* m : kStressOffsets) totals.push_back(offsetTotal(report, m));
  offsetRow("ALL", totals);
  out += fmt("%-12s %9s", "offset/|p|", "(worst)");
  for (const OffsetResult& o : totals) out += fmt(" %14.2e", o.medianOffset);
  out += "\n\n";
  const std::string wf = winningFormula(report), wo = winningOffset(report);
  out += "winner: intersect.method=" + wf + " (of robust | naive; embree's own formula is compared,\n"
         "not selectable), offset.method=" + wo + "\n";
  return out;
}

std::string formatSceneErrors(const std::vector<SceneError>& rows) {
  std::string out = "\nPixels wrong in the stress scenes (defaults; a channel over 2/255):\n";
  out += fmt("%-16s %-14s %12s %12s\n", "scene", "backend", "vs reference", "vs thesis");
  for (const SceneError& r : rows)
    out += fmt("%-16s %-14s %12s %12s\n", r.scene.c_str(), r.backend.c_str(),
               percent(r.vsReference, r.pixels).c_str(), percent(r.vsThesis, r.pixels).c_str());
  return out;
}

namespace {

nlohmann::json formulaJson(const FormulaResult& f) {
  return {{"formula", f.formula},          {"rays", f.rays},
          {"false_hits", f.falseHits},     {"false_misses", f.falseMisses},
          {"wrong_object", f.wrongObject}, {"ambiguous", f.ambiguous},
          {"hits", f.hits},                {"t_rel_error_median", f.tErrMedian},
          {"t_rel_error_p99", f.tErrP99},  {"t_rel_error_max", f.tErrMax}};
}

nlohmann::json offsetJson(const OffsetResult& o) {
  return {{"method", o.method}, {"rays", o.rays}, {"self_hits", o.selfHits}, {"lost", o.lost},
          {"median_offset", o.medianOffset}};
}

nlohmann::json stressJson(const StressReport& report) {
  nlohmann::json regimes = nlohmann::json::array();
  for (const RegimeResult& r : report.regimes) {
    nlohmann::json j = {{"name", r.name}, {"description", r.description}};
    j["formulas"] = nlohmann::json::array();
    for (const FormulaResult& f : r.formulas) j["formulas"].push_back(formulaJson(f));
    j["offsets"] = nlohmann::json::array();
    for (const OffsetResult& o : r.offsets) j["offsets"].push_back(offsetJson(o));
    regimes.push_back(j);
  }
  return {{"regimes", regimes},
          {"primary_rays", report.primaryRays},
          {"secondary_rays", report.secondaryRays},
          {"seconds", report.seconds},
          {"embree_note", report.embreeNote},
          {"partial", report.stoppedBy.empty() ? nlohmann::json() : nlohmann::json(report.stoppedBy + " stopped the study")}};
}

}  // namespace

bool runStressCommand(const StressOptions& options, bool scenes, const std::string& json,
                      std::FILE* out) {
  const StressReport report = runStressStudy(options);
  std::fputs(formatStressReport(report).c_str(), out);
  if (!report.stoppedBy.empty()) std::fprintf(out, "PARTIAL: %s stopped the study\n", report.stoppedBy.c_str());
  if (scenes && report.stoppedBy.empty()) {  // issue 12: the stress scenes against the reference and the thesis image
    std::vector<std::string> paths;
    for (const char* s : {"stress_far", "stress_floor", "stress_inside", "stress_grazing", "stress_touching"})
      paths.push_back(util::findDataFile(std::string("scenes/") + s + ".xml"));
    std::fputs(formatSceneErrors(stressSceneErrors(paths, 160, 120)).c_str(), out);
  }
  const Config defaults;
  const std::string wf = winningFormula(report), wo = winningOffset(report);
  const std::string df = sphereMethodName(defaults.options().render.sphereMethod),
                    dofs = offsetMethodName(defaults.options().render.offset);
  const bool same = wf == df && (wo == dofs || (wo == "pbrt" && dofs == "pbrt"));
  std::fprintf(out, "defaults: intersect.method=%s, offset.method=%s -> %s\n", df.c_str(),
               dofs.c_str(), same ? "the defaults win" : "the defaults do NOT win");
  if (!json.empty()) {
    nlohmann::json j = stressJson(report);
    j["winners"] = {{"formula", wf}, {"offset", wo}};
    j["defaults"] = {{"intersect.method", df}, {"offset.method", dofs}, {"win", same}};
    util::writeTextAtomically(json, j.dump(2) + "\n");
  }
  return same;
}

}  // namespace tt
