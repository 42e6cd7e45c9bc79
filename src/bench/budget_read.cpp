// bench --budget's JSON read back (the inverse of budget_report.cpp's runJson), so twintrace merge
// can join the shards of a run and print, write and draw the whole run as one.
#include <cmath>
#include <nlohmann/json.hpp>

#include "bench/budget.h"
#include "core/error.h"
#include "util/strings.h"

namespace tt::bench {

namespace {

using json = nlohmann::ordered_json;  // keeps the order of a rung's switches

double number(const json& j) {
  return j.is_null() ? kUnmeasured : j.get<double>();
}

Fit fitFrom(const std::string& name) {
  for (Fit f : {Fit::Lossless, Fit::Lossy, Fit::NoFit, Fit::Skipped, Fit::NotMeasured})
    if (name == fitName(f)) return f;
  throw std::invalid_argument("unknown fit '" + name + "'");
}

Timing timingFrom(const json& j) {
  Timing t;
  for (const json& v : j.at("runs_ms")) t.ms.push_back(number(v));
  t.medianMs = number(j.at("median_ms"));
  t.minMs = number(j.at("min_ms"));
  t.maxMs = number(j.at("max_ms"));
  t.buildMs = number(j.at("build_ms"));
  t.predictedMs = number(j.at("predicted_ms"));
  t.skipped = j.at("skipped").get<std::string>();
  return t;
}

Rung rungFrom(const json& j) {
  Rung r;
  r.name = j.at("name").get<std::string>();
  r.lossy = j.at("lossy").get<bool>();
  r.tier = j.at("tier").get<int>();
  r.flip = number(j.at("flip"));
  r.pixelsOver = j.at("pixels_over_1_255").get<uint64_t>();
  for (const auto& [k, v] : j.at("sets").items()) r.sets.emplace_back(k, v.get<std::string>());
  return r;
}

Resolution resolutionFrom(const std::string& label) {
  const size_t x = label.find('x');
  if (x == std::string::npos) throw std::invalid_argument("resolution '" + label + "'");
  return {std::stoi(label.substr(0, x)), std::stoi(label.substr(x + 1))};
}

CellResult cellFrom(const json& j) {
  CellResult c;
  c.scene = j.at("scene").get<std::string>();
  c.spheres = j.at("spheres").get<int>();
  c.resolution = resolutionFrom(j.at("resolution").get<std::string>());
  c.backend = j.at("backend").get<std::string>();
  for (const json& m : j.at("measured"))
    c.measured.push_back({rungFrom(m.at("config")), timingFrom(m.at("timing"))});
  for (const json& a : j.at("answers")) {
    Answer ans;
    ans.budgetMs = a.at("budget_ms").get<double>();
    ans.fit = fitFrom(a.at("fit").get<std::string>());
    ans.rung = rungFrom(a.at("config"));
    ans.timing = timingFrom(a.at("timing"));
    ans.straddles = a.at("straddles").get<bool>();
    ans.note = a.at("note").get<std::string>();
    c.answers.push_back(ans);
  }
  c.losslessPixelsOver = j.at("lossless_image_pixels_over_reference").get<int64_t>();
  c.seconds = j.value("seconds", 0.0);  // since issue 22's ETA
  return c;
}

Machine machineFrom(const json& j) {
  // date, commit and march came in with issue 22: a JSON from before lacks them
  return {j.at("cpu").get<std::string>(),
          j.at("cores").get<int>(),
          j.at("threads").get<int>(),
          j.at("loadavg_before").get<std::string>(),
          j.at("loadavg_after").get<std::string>(),
          j.value("date", std::string()),
          j.value("commit", std::string()),
          j.value("march", std::string())};
}

void readOptions(const json& j, BudgetOptions& o) {
  o.command = j.at("command").get<std::string>();
  o.budgetsMs = j.at("budgets_ms").get<std::vector<double>>();
  o.resolutions.clear();
  for (const json& r : j.at("resolutions"))
    o.resolutions.push_back(resolutionFrom(r.get<std::string>()));
  o.spheres = j.at("spheres").get<std::vector<int>>();
  o.backends = j.at("backends").get<std::vector<std::string>>();
  o.runs = j.at("runs").get<int>();
  o.warmup = j.at("warmup").get<int>();
  o.farFactor = j.at("far_factor").get<double>();
  o.shard = util::parseShard(j.at("shard").get<std::string>());
}

void readErrors(const json& j, BudgetRun& run) {
  for (const json& e : j) {
    ErrorSet set{e.at("scene").get<std::string>(),
                 e.at("resolution").get<std::string>(),
                 e.value("truth", std::string()),
                 {}};
    for (const auto& [name, m] : e.at("rungs").items()) {
      ErrorMetrics em;
      em.flip = number(m.at("flip"));
      em.pixelsOver = m.at("pixels_over_1_255").get<uint64_t>();
      em.meanAbs = number(m.at("mae"));
      em.psnr = number(m.at("psnr"));
      set.errors.emplace_back(name, em);
    }
    run.errors.push_back(set);
  }
}

void readThesis(const json& j, BudgetRun& run) {
  for (const json& t : j) {
    ThesisRow row{t.at("scene").get<std::string>(), t.at("backend").get<std::string>(), {}, {}};
    for (const json& v : t.at("published_s")) row.published.push_back(number(v));
    for (const json& v : t.at("today_ms")) row.todayMs.push_back(number(v));
    run.thesis.push_back(row);
  }
}

}  // namespace

BudgetRun budgetFromJson(const std::string& text, const std::string& where) {
  try {
    const json j = json::parse(text);
    if (!j.is_object() || j.value("tool", "") != "twintrace bench --budget")
      throw InputError(where + ": not a twintrace bench --budget --json document");
    BudgetRun run;
    readOptions(j, run.options);
    run.allScenes = j.at("all_scenes").get<std::vector<std::string>>();
    run.machine = machineFrom(j.at("machine"));
    for (const json& s : j.at("shards"))
      run.shards.push_back({s.at("shard").get<std::string>(), machineFrom(s.at("machine")),
                            s.at("scenes").get<std::vector<std::string>>(),
                            s.at("seconds").get<double>()});
    run.reference = j.at("error_reference").get<std::string>();
    for (const json& r : j.at("ladder")) run.ladder.push_back(rungFrom(r));
    readErrors(j.at("errors"), run);
    for (const json& c : j.at("cells")) run.cells.push_back(cellFrom(c));
    readThesis(j.at("thesis_c1"), run);
    run.complete = j.at("complete").get<bool>();
    run.stopReason = j.at("stop_reason").get<std::string>();
    run.seconds = j.at("seconds").get<double>();
    return run;
  } catch (const json::exception& e) {
    throw InputError(where + ": malformed bench --budget JSON: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(where + ": malformed bench --budget JSON: " + e.what());
  }
}

}  // namespace tt::bench
