// bench --budget (issue 15): the search over injected timings (fits lossless, needs lossy rung k,
// does not fit, pruning, straddling), the ladder's order, prediction, the table/JSON/HTML shape,
// and a --max-minutes run that still writes its partial output. No timing assertions anywhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bench/budget.h"
#include "bench/eta.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace tt;
using namespace tt::bench;

namespace {

Rung rung(const std::string& name, bool lossy = false, double flip = 0.0, int tier = 0) {
  Rung r;
  r.name = name;
  r.lossy = lossy;
  r.flip = flip;
  r.tier = tier;
  return r;
}

// A fake backend: each configuration's frames by name; every request is logged.
struct Fake {
  std::map<std::string, std::vector<double>> frames;
  std::vector<std::string> log;
  int ladderCalls = 0;

  MeasureFn measure() {
    return [this](const std::vector<Rung>& rs) {
      std::vector<Timing> out;
      for (const Rung& r : rs) {
        log.push_back(r.name);
        out.push_back(timingOf(frames.at(r.name), 1.0));
      }
      return out;
    };
  }
  // The lossy rungs a, b, c (ordered by error) on top of the base.
  LadderFn ladder() {
    return [this](const Rung& base) {
      ++ladderCalls;
      return std::vector<Rung>{onTop(base, rung("a", true, 0.01)),
                               onTop(base, rung("b", true, 0.02)),
                               onTop(base, rung("c", true, 0.05))};
    };
  }
};

const std::vector<Rung> kLossless = {rung("none"), rung("bvh")};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(BudgetSearch, FastLosslessFitsAndNothingLossyIsMeasured) {
  Fake f;
  f.frames = {{"none", {30, 31, 32}}, {"bvh", {8, 9, 10}}};
  const Answer a = searchCell(kLossless, f.ladder(), 16.7, f.measure());
  EXPECT_EQ(a.fit, Fit::Lossless);
  EXPECT_EQ(a.rung.name, "bvh");  // the lossless one with the lowest median
  EXPECT_EQ(a.timing.medianMs, 9);
  EXPECT_FALSE(a.straddles);
  EXPECT_EQ(f.ladderCalls, 0);
  EXPECT_EQ(f.log, (std::vector<std::string>{"none", "bvh"}));
}

TEST(BudgetSearch, NeedsLossyRungKOnTopOfTheFastestLossless) {
  Fake f;
  f.frames = {{"none", {60}}, {"bvh", {30}}, {"bvh+a", {25}}, {"bvh+b", {15}}, {"bvh+c", {5}}};
  const Answer a = searchCell(kLossless, f.ladder(), 16.7, f.measure());
  EXPECT_EQ(a.fit, Fit::Lossy);
  EXPECT_EQ(a.rung.name, "bvh+b");
  EXPECT_DOUBLE_EQ(a.rung.flip, 0.02);
  // The lossiest first (could anything fit?), then up the ladder until the first fit.
  EXPECT_EQ(f.log, (std::vector<std::string>{"none", "bvh", "bvh+c", "bvh+a", "bvh+b"}));
}

TEST(BudgetSearch, DoesNotFitEvenAtTheLossiestSettingWithoutClimbingTheLadder) {
  Fake f;
  f.frames = {{"none", {900}}, {"bvh", {300}}, {"bvh+a", {250}}, {"bvh+b", {150}}, {"bvh+c", {50}}};
  const Answer a = searchCell(kLossless, f.ladder(), 16.7, f.measure());
  EXPECT_EQ(a.fit, Fit::NoFit);
  EXPECT_EQ(a.rung.name, "bvh+c");
  EXPECT_EQ(a.timing.medianMs, 50);  // the time it needs
  EXPECT_NE(a.note.find("lossiest"), std::string::npos);
  EXPECT_EQ(f.log, (std::vector<std::string>{"none", "bvh", "bvh+c"}));
}

TEST(BudgetSearch, TheRungMarkedCheapestIsProbedFirstWhereverTheErrorPutsIt) {
  Fake f;
  f.frames = {{"none", {60}}, {"bvh", {30}}, {"bvh+a", {25}}, {"bvh+b", {5}}, {"bvh+c", {40}}};
  const LadderFn ladder = [](const Rung& base) {
    std::vector<Rung> r{onTop(base, rung("a", true, 0.01)), onTop(base, rung("b", true, 0.02)),
                        onTop(base, rung("c", true, 0.05))};
    r[1].probeFirst = true;
    return r;
  };
  const Answer a = searchCell(kLossless, ladder, 16.7, f.measure());
  EXPECT_EQ(a.fit, Fit::Lossy);
  EXPECT_EQ(a.rung.name, "bvh+b");
  // b first, then up the ladder (this fake does not cache, the real measurer does).
  EXPECT_EQ(f.log, (std::vector<std::string>{"none", "bvh", "bvh+b", "bvh+a", "bvh+b"}));
}

TEST(BudgetSearch, TinyBudgetFitsNothingHugeBudgetFitsTheBaseline) {
  Fake f;
  f.frames = {{"none", {3}}, {"bvh", {2}}, {"bvh+a", {1.5}}, {"bvh+b", {1.2}}, {"bvh+c", {1}}};
  EXPECT_EQ(searchCell(kLossless, f.ladder(), 0.001, f.measure()).fit, Fit::NoFit);
  const Answer big = searchCell({rung("none")}, f.ladder(), 1e6, f.measure());
  EXPECT_EQ(big.fit, Fit::Lossless);
  EXPECT_EQ(big.rung.name, "none");
}

TEST(BudgetSearch, SpreadThatStraddlesTheBudgetIsSaid) {
  Fake f;
  f.frames = {{"none", {14, 16, 19}}, {"bvh", {40}}};
  const Answer a = searchCell(kLossless, f.ladder(), 16.7, f.measure());
  EXPECT_EQ(a.fit, Fit::Lossless);  // the median decides
  EXPECT_TRUE(a.straddles);
  EXPECT_NE(a.note.find("straddles"), std::string::npos);
}

TEST(BudgetSearch, PrunedConfigurationsNeverFit) {
  Fake f;
  f.frames = {{"none", {900}}, {"bvh", {800}}, {"bvh+a", {1}}, {"bvh+b", {1}}, {"bvh+c", {1}}};
  MeasureFn inner = f.measure();
  MeasureFn measure = [&](const std::vector<Rung>& rs) {
    std::vector<Timing> t = inner(rs);
    for (size_t i = 0; i < rs.size(); ++i)
      if (rs[i].name == "bvh+a") t[i].skipped = "predicted far over budget";
    return t;
  };
  const Answer a = searchCell(kLossless, f.ladder(), 16.7, measure);
  EXPECT_EQ(a.fit, Fit::Lossy);
  EXPECT_EQ(a.rung.name, "bvh+b");  // a was skipped: it does not count as fitting
}

TEST(BudgetLadder, OrderedByTierThenFlipThenPixels) {
  std::vector<Rung> r = {rung("noshadow", true, 0.01, 1), rung("big", true, 0.09),
                         rung("small", true, 0.001), rung("tie-more", true, 0.02),
                         rung("tie-less", true, 0.02)};
  r[3].pixelsOver = 50;
  r[4].pixelsOver = 10;
  orderLadder(r);
  std::vector<std::string> names;
  for (const Rung& x : r) names.push_back(x.name);
  EXPECT_EQ(names, (std::vector<std::string>{"small", "tie-less", "tie-more", "big", "noshadow"}));
}

TEST(BudgetLadder, LossyPresetsWithoutTheirLosslessSwitchesThenTheLastResorts) {
  const auto presets = loadPresets(std::string(TT_SOURCE_DIR) + "/tools/presets.txt");
  const std::vector<Rung> rs = lossyRungs(presets);
  ASSERT_FALSE(rs.empty());
  std::map<std::string, int> seen;
  for (const Rung& r : rs) {
    EXPECT_TRUE(r.lossy);
    ++seen[r.name];
    for (const auto& kv : r.sets)
      EXPECT_NE(kv.first, "hierarchy.type") << r.name;  // lossless parts removed
  }
  EXPECT_TRUE(seen.count("skipnext") && seen.count("subsample") && seen.count("lossy"));
  EXPECT_FALSE(seen.count("all")) << "'all' is 'lossy' once its lossless switches are gone";
  EXPECT_EQ(rs.back().tier, 1);
  EXPECT_TRUE(rs.back().probeFirst);
  for (const Rung& r : losslessRungs(presets)) EXPECT_FALSE(r.lossy);
}

TEST(BudgetPredict, LinearFromOnePointPowerLawFromTwo) {
  EXPECT_TRUE(std::isnan(predictMs({}, {}, 10)));
  EXPECT_DOUBLE_EQ(predictMs({100}, {2}, 1000), 20);
  EXPECT_NEAR(predictMs({10, 100}, {1, 100}, 1000), 10000, 1e-6);  // exponent 2
  EXPECT_NEAR(predictMs({10, 100}, {5, 5}, 1000), 5, 1e-9);        // flat: exponent 0
  EXPECT_NEAR(predictMs({10, 100}, {1, 1e6}, 1000), 1e8, 1e-3);    // clamped to 2
}

TEST(BudgetParse, ListsAndTheirErrors) {
  EXPECT_EQ(parseBudgets("33.3,16.7"), (std::vector<double>{16.7, 33.3}));
  const auto r = parseResolutions("320x240,1920x1080");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].label(), "1920x1080");
  EXPECT_EQ(parseSpheres("100,10"), (std::vector<int>{10, 100}));
  EXPECT_THROW(parseBudgets("fast"), InputError);
  EXPECT_THROW(parseBudgets("-1"), InputError);
  EXPECT_THROW(parseResolutions("640*480"), InputError);
  EXPECT_THROW(parseSpheres("ten"), InputError);
}

namespace {

BudgetRun handMadeRun() {
  BudgetRun run;
  run.options.budgetsMs = {16.7};
  run.options.resolutions = {{320, 240}};
  run.options.backends = {"thesis", "embree"};
  run.machine.cpu = "test cpu";
  run.machine.threads = 2;
  CellResult fit;
  fit.scene = "N=10";
  fit.spheres = 10;
  fit.resolution = {320, 240};
  fit.backend = "thesis";
  fit.measured = {{rung("bvh"), timingOf({5, 6, 7}, 1)}};
  fit.answers = {searchCell({rung("bvh")}, nullptr, 16.7, [](const std::vector<Rung>&) {
    return std::vector<Timing>{timingOf({5, 6, 7}, 1)};
  })};
  CellResult nofit = fit;
  nofit.backend = "embree";
  nofit.answers[0].fit = Fit::NoFit;
  nofit.answers[0].timing = timingOf({90}, 1);
  run.cells = {fit, nofit};
  return run;
}

}  // namespace

namespace {

// What printBudgetTables prints.
std::string tablesOf(const BudgetRun& run) {
  char* buf = nullptr;
  size_t len = 0;
  std::FILE* mem = open_memstream(&buf, &len);
  printBudgetTables(run, mem);
  std::fclose(mem);
  const std::string text(buf, len);
  std::free(buf);
  return text;
}
}  // namespace

TEST(BudgetOutput, TableJsonAndReportShape) {
  const BudgetRun run = handMadeRun();
  const nlohmann::json j = nlohmann::json::parse(budgetJson(run));
  EXPECT_TRUE(j.at("complete").get<bool>());
  ASSERT_EQ(j.at("cells").size(), 2u);
  const auto& c0 = j.at("cells")[0];
  EXPECT_EQ(c0.at("resolution"), "320x240");
  EXPECT_EQ(c0.at("answers")[0].at("fit"), "lossless");
  EXPECT_EQ(c0.at("answers")[0].at("config").at("name"), "bvh");
  EXPECT_EQ(c0.at("measured")[0].at("timing").at("runs_ms").size(), 3u);
  EXPECT_EQ(j.at("cells")[1].at("answers")[0].at("fit"), "does not fit");
  EXPECT_EQ(j.at("machine").at("threads"), 2);

  const std::string text = tablesOf(run);
  EXPECT_NE(text.find("backend thesis"), std::string::npos);
  EXPECT_NE(text.find("backend embree"), std::string::npos);
  EXPECT_NE(text.find("bvh 6.0"), std::string::npos);
  EXPECT_NE(text.find("NO FIT: 90.0 ms needed"), std::string::npos);

  const fs::path dir =
      fs::temp_directory_path() / ("tt_budget_report_" + std::to_string(::getpid()));
  writeBudgetReport(run, dir.string());
  const std::string html = slurp((dir / "index.html").string());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("class='heat'"), std::string::npos);
  fs::remove_all(dir);
}

namespace {
// A sweep of the thesis backend alone, one timed frame a configuration, no FLIP: quick.
BudgetRun quickSweep(std::vector<double> budgetsMs, Resolution r, std::vector<int> spheres) {
  BudgetOptions o;
  o.budgetsMs = std::move(budgetsMs);
  o.resolutions = {r};
  o.spheres = std::move(spheres);
  o.backends = {"thesis"};
  o.runs = 1;
  o.warmup = 0;
  o.flip = false;
  return runBudget(o, loadPresets(std::string(TT_SOURCE_DIR) + "/tools/presets.txt"), nullptr);
}
}  // namespace

TEST(BudgetRun, TinyRealRunAnswersEveryCell) {
  const BudgetRun run = quickSweep({1e-6, 1e6}, {16, 12}, {5, 20});  // nothing / everything fits
  EXPECT_TRUE(run.complete);
  ASSERT_EQ(run.cells.size(), 2u);
  for (const CellResult& c : run.cells) {
    ASSERT_EQ(c.answers.size(), 2u);
    EXPECT_EQ(c.answers[0].fit, Fit::NoFit) << c.scene;
    EXPECT_EQ(c.answers[1].fit, Fit::Lossless) << c.scene;
    EXPECT_EQ(c.losslessPixelsOver, 0)
        << c.scene << ": a lossless image differs from the reference";
  }
  ASSERT_EQ(run.errors.size(), 2u);  // the ladder's error, once per (scene, resolution)
}

// A probe frame far over budget stops at the first tile past farFactor x the budget: a flat
// `none` frame of many spheres that no smaller N predicted does not run to its end.
TEST(BudgetRun, AProbeFrameStopsOnceFarOverBudget) {
  // 1 ms: far over past 3 ms. Flat: 76800 pixels x 4 rays x 4000 spheres; the truth via a BVH.
  const BudgetRun run = quickSweep({1.0}, {320, 240}, {4000});
  ASSERT_EQ(run.cells.size(), 1u);
  const CellResult& cell = run.cells[0];
  const Measured* none = nullptr;
  for (const Measured& m : cell.measured)
    if (m.rung.name == "none") none = &m;
  ASSERT_NE(none, nullptr) << "the first lossless candidate is probed";
  EXPECT_EQ(none->timing.skipped.rfind("one frame stopped at ", 0), 0u) << none->timing.skipped;
  EXPECT_GE(none->timing.medianMs, 3.0) << "it stopped past 3 ms, not before";
  EXPECT_EQ(cell.answers[0].fit, Fit::NoFit);
}

TEST(BudgetRun, MaxMinutesStopsAndStillWritesItsPartialOutput) {
  const fs::path dir =
      fs::temp_directory_path() / ("tt_budget_partial_" + std::to_string(::getpid()));
  const std::string json = (dir / "b.json").string();
  const std::string cmd =
      std::string(TT_BINARY) +
      " bench --budget 16.7 --resolutions 16x12 --spheres 10,20 --backends thesis" +
      " --runs 1 --warmup 0 --max-minutes 0.000001 --no-flip --json " + json + " --report " +
      (dir / "r").string() + " > " + (dir / "out.txt").string() + " 2>&1";
  fs::create_directories(dir);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp((dir / "out.txt").string());
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  EXPECT_FALSE(j.at("complete").get<bool>());
  ASSERT_EQ(j.at("cells").size(), 5u);  // thesis scenes 1-3 and N=10, 20: every cell listed
  for (const auto& c : j.at("cells")) EXPECT_EQ(c.at("answers")[0].at("fit"), "not measured");
  EXPECT_TRUE(fs::exists(dir / "r" / "index.html"));
  EXPECT_NE(slurp((dir / "out.txt").string()).find("PARTIAL RUN"), std::string::npos);
  fs::remove_all(dir);
}

// ---- the machine, the answer and the ETA (issue 22) ------------------------------------------

TEST(BudgetMachine, LoadedAboveHalfALoadPerCoreBeforeOrAfter) {
  Machine m;
  m.cores = 2;
  m.loadBefore = "0.99 0.50 0.40 1/200 300", m.loadAfter = "0.20 0.50 0.40 1/200 300";
  EXPECT_FALSE(loadedMachine(m));
  EXPECT_EQ(loadText(m).rfind("idle (load 0.99 before, 0.20 after with its 0 threads, 2 cores)", 0),
            0u)
      << loadText(m);
  m.loadBefore = "1.01 0.50 0.40 1/200 300";
  EXPECT_TRUE(loadedMachine(m));
  EXPECT_NE(loadText(m).find("LOADED"), std::string::npos);
  m.loadBefore = "0.10 3.00 3.00 1/200 300", m.loadAfter = "1.50 0.50 0.40 1/200 300";
  EXPECT_TRUE(loadedMachine(m)) << "the 1-minute average after the run counts too";
  m.threads = 2, m.loadAfter = "2.90 1 1 1/2 3";
  EXPECT_FALSE(loadedMachine(m)) << "the run's own 2 threads are not other load";
  m.loadAfter = "3.10 1 1 1/2 3";
  EXPECT_TRUE(loadedMachine(m));
  m.cores = 4, m.threads = 0, m.loadAfter = "1.50 0.50 0.40 1/200 300";
  EXPECT_FALSE(loadedMachine(m)) << "half a load per core: 2.0 on 4 cores";

  BudgetRun run = handMadeRun();
  run.machine = m;
  run.machine.loadAfter = "7.00 1 1 1/2 3";
  EXPECT_TRUE(nlohmann::json::parse(budgetJson(run)).at("machine").at("loaded").get<bool>());
  EXPECT_NE(tablesOf(run).find("LOADED (load 0.10 before, 7.00 after with its 0 threads, 4 cores"),
            std::string::npos)
      << tablesOf(run);
}

TEST(BudgetOutput, TheAnswerSaysPerResolutionWhatFitsOnTheBestBackend) {
  BudgetRun run = handMadeRun();  // N=10 at 320x240: lossless on thesis, no fit on embree
  run.options.resolutions.push_back({640, 480});
  CellResult lossy = run.cells[0];
  lossy.scene = "N=1000", lossy.spheres = 1000;
  lossy.answers[0].fit = Fit::Lossy, lossy.answers[0].rung = rung("fast+sub8", true, 0.0512);
  CellResult lossier = lossy;  // the same on embree at more error: the best backend is thesis
  lossier.backend = "embree", lossier.answers[0].rung.flip = 0.2;
  CellResult named = run.cells[0];
  named.scene = "scene3", named.spheres = 121;
  CellResult wide = run.cells[1];  // 640x480: nothing fits
  wide.resolution = {640, 480};
  run.cells.insert(run.cells.begin(), named);
  run.cells.push_back(lossy), run.cells.push_back(lossier), run.cells.push_back(wide);
  const std::string text = tablesOf(run);
  EXPECT_NE(
      text.find("At 16.7 ms (60 fps) fits 320x240: scene3, N=10 lossless, N=1000 lossy (F0.051); "
                "640x480: nothing."),
      std::string::npos)
      << text;
  run.cells.back().answers[0].fit = Fit::Lossless;
  EXPECT_NE(tablesOf(run).find("640x480: N=10 lossless."), std::string::npos) << tablesOf(run);
}

namespace {
CellSpent took(double seconds, int builds = 0, double buildSeconds = 0.0) {
  return {seconds, builds, buildSeconds};
}
}  // namespace

TEST(BudgetEta, EachCellCostsItsResolutionOnItsBackendAtTheNearestN) {
  CostModel m;
  const int64_t small = 320 * 240, big = 1280 * 720;
  EXPECT_DOUBLE_EQ(m.predict({"thesis", 10, small}), 1.0);  // nothing measured yet
  m.measured({"thesis", 37, small}, took(3.0));
  m.measured({"thesis", 10, small}, took(5.0));
  m.measured({"thesis", 10, small}, took(4.0));
  EXPECT_NEAR(m.predict({"thesis", 1000000, small}), 3.0, 1e-9) << "no builds: the nearest N's";
  EXPECT_NEAR(m.predict({"thesis", 10, small}), 4.5, 1e-9) << "the mean of the cells at that N";
  EXPECT_NEAR(m.predict({"embree", 100, small}), 3.0, 1e-9)
      << "its backend not run yet: any backend's";
  m.measured({"embree", 100, small}, took(1.0));
  EXPECT_NEAR(m.predict({"embree", 100, small}), 1.0, 1e-9);
  EXPECT_NEAR(m.predict({"thesis", 10, big}), 4.5 * 12, 1e-9)
      << "a new resolution scales by pixels";
  EXPECT_NEAR(m.predict({"embree", 10, big}), 1.0 * 12, 1e-9);
  EXPECT_DOUBLE_EQ(m.predict({"thesis", 10, big, true}), 0.0) << "a cell the driver will skip";
  m.measured({"thesis", 10, small, true}, took(0.001));  // a skipped cell teaches nothing
  EXPECT_NEAR(m.predict({"thesis", 10, small}), 4.5, 1e-9);
  EXPECT_NEAR(m.left({{"thesis", 5, small}, {"embree", 5, small}}, 3.0), 1.5 + 1.0, 1e-9);
  EXPECT_NEAR(m.left({{"thesis", 5, small}}, 9.0), 0.0, 1e-9)
      << "a cell over its prediction: 0 left";
}

TEST(BudgetEta, BuildsGrowWithSpheresFromTheLargestSceneBuilt) {
  CostModel m;
  const int64_t small = 320 * 240, big = 1280 * 720;
  m.measured({"thesis", 500, small}, took(4.0, 10, 0.005));  // 0.5 ms a build: overhead
  EXPECT_NEAR(m.predict({"thesis", 1000000, small}), 4.0 - 0.005, 1e-9)
      << "builds under 1 ms of a scene under 1000 spheres are not scaled up";
  m.measured({"thesis", 1000, big}, took(20.0, 2, 0.001));  // 0.5 ms too, but of 1000 spheres
  EXPECT_NEAR(m.predict({"thesis", 100000, big}), 19.999 + 2 * 0.05, 1e-9);
  m.measured({"thesis", 10000, small}, took(4.0, 10, 0.05));  // 5 ms a build
  m.measured({"thesis", 10000, big}, took(20.0, 2, 0.01));
  EXPECT_NEAR(m.predict({"thesis", 100000, small}), 3.95 + 10 * 0.05, 1e-9)
      << "as many builds as the last cell at its resolution, each 10x the 1e4 one";
  EXPECT_NEAR(m.predict({"thesis", 100000, big}), 19.99 + 2 * 0.05, 1e-9);
  EXPECT_NEAR(m.predict({"thesis", 5000, small}), 3.95 + 10 * 0.005, 1e-9) << "never scaled down";
  EXPECT_NEAR(m.predict({"embree", 100000, small}), 3.95, 1e-9)
      << "another backend's builds say nothing about this one's";
}

// The estimate replayed on a real sweep (README's, committed): at every cell boundary from a tenth
// of the run on, the time left predicted from the cells before is within 30% of the time the run
// really took from there, until its last tenth (where a few seconds' error is a large fraction).
// Before the first cell the run measured the thesis's Tab C.1 rows, which count as done. (The
// frames-counted estimate this replaced was off by 4x; counted in cells it is off by 78% here;
// the mean per resolution without the builds term by 45%, on the 1e6-sphere cells.)
TEST(BudgetEta, WithinThirtyPercentOfTheTruthOnTheCommittedSweep) {
  const std::string path = std::getenv("TT_BUDGET_JSON")
                               ? std::getenv("TT_BUDGET_JSON")
                               : std::string(TT_SOURCE_DIR) + "/reference/budget/budget.json";
  const BudgetRun run = budgetFromJson(slurp(path), path);
  ASSERT_GE(run.cells.size(), 20u) << path;
  std::vector<CellCost> order;
  double cells = 0.0;
  for (const CellResult& c : run.cells) {
    // the driver's skip decisions as they came out (its live ETA asks its predictions instead)
    order.push_back({c.backend, c.spheres, int64_t(c.resolution.width) * c.resolution.height,
                     !c.answers.empty() && c.answers[0].fit == Fit::Skipped});
    cells += c.seconds;
  }
  ASSERT_GT(cells, 0.0) << "the JSON has no cell times";
  double elapsed = run.seconds - cells, worst = 0.0;
  int checked = 0;
  CostModel model;
  for (size_t i = 0; i < run.cells.size(); ++i) {
    const double truth = run.seconds - elapsed;
    if (elapsed >= 0.1 * run.seconds && truth >= 0.1 * run.seconds) {
      const std::vector<CellCost> rest(order.begin() + long(i), order.end());
      const double error = model.left(rest, 0.0) / truth - 1.0;
      worst = std::max(worst, std::abs(error));
      ++checked;
      EXPECT_LE(std::abs(error), 0.3)
          << "at cell " << i << " (" << run.cells[i].scene << " " << run.cells[i].resolution.label()
          << " " << run.cells[i].backend << "), " << elapsed << " s of " << run.seconds
          << " s: predicted " << model.left(rest, 0.0) << " s left, truth " << truth << " s";
    }
    model.measured(order[i], spentOf(run.cells[i]));
    elapsed += run.cells[i].seconds;
  }
  EXPECT_GT(checked, 5);
  std::printf("ETA replay on %s: %d checkpoints, worst error %.0f%%\n", path.c_str(), checked,
              100 * worst);
}

// ---- shards (issue 23): bench --budget --shard K/N, joined by twintrace merge ------------------

TEST(BudgetOutput, JsonReadsBackAsTheSameRun) {
  const BudgetRun run = handMadeRun();
  const std::string text = budgetJson(run);
  EXPECT_EQ(budgetJson(budgetFromJson(text, "b.json")), text);
  try {
    budgetFromJson("{\"tool\": \"twintrace bench\"}", "b.json");
    ADD_FAILURE() << "a plain bench JSON read as a budget run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: not a twintrace bench --budget"),
              std::string::npos)
        << e.what();
  }
}

namespace {

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The tables' layout: every line's first 14 characters (the scene column, the headers), without
// the machine lines (one per shard in a merged run).
std::vector<std::string> layout(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("bench --budget", 0) != 0 && line.rfind("shard ", 0) != 0)
      rows.push_back(line.substr(0, 14));
  return rows;
}

std::vector<std::string> cellKeys(const nlohmann::json& j) {
  std::vector<std::string> keys;
  for (const auto& c : j.at("cells"))
    keys.push_back(c.at("scene").get<std::string>() + " " + c.at("resolution").get<std::string>() +
                   " " + c.at("backend").get<std::string>());
  return keys;
}

}  // namespace

TEST(BudgetRun, ShardsMergeIntoOneRunsTablesAndKeepTheirMachines) {
  const fs::path dir =
      fs::temp_directory_path() / ("tt_budget_shards_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto at = [&](const std::string& f) { return (dir / f).string(); };
  const std::string tt = std::string(TT_BINARY);
  const std::string bench =
      tt + " bench " + TT_SOURCE_DIR + "/scenes/scene2_config.xml --budget 16.7,1e-6 " +
      "--resolutions 16x12,32x24 --spheres 10,20 --backends thesis,embree --runs 1 " +
      "--warmup 0 --no-flip -q";
  ASSERT_EQ(shell(bench + " --json " + at("all.json") + " > " + at("all.txt") + " 2>/dev/null"), 0);
  ASSERT_EQ(
      shell(bench + " --shard 1/2 --json " + at("s1.json") + " > " + at("s1.txt") + " 2>/dev/null"),
      0);
  ASSERT_EQ(
      shell(bench + " --shard 2/2 --json " + at("s2.json") + " > " + at("s2.txt") + " 2>/dev/null"),
      0);
  const std::string merge = tt + " merge " + at("s2.json") + " " + at("s1.json");
  ASSERT_EQ(shell(merge + " --json " + at("m.json") + " --report " + at("rep") + " > " +
                  at("m.txt") + " 2>&1"),
            0)
      << slurp(at("m.txt"));
  EXPECT_NE(slurp(at("s1.txt")).find("shard 1/2 of 3 scenes: scene2, N=20"), std::string::npos)
      << slurp(at("s1.txt"));
  const std::string all = slurp(at("all.txt")), merged = slurp(at("m.txt"));
  EXPECT_EQ(layout(merged.substr(0, merged.find("\nreport:"))), layout(all)) << merged << "\n----\n"
                                                                             << all;
  const nlohmann::json a = nlohmann::json::parse(slurp(at("all.json"))),
                       m = nlohmann::json::parse(slurp(at("m.json")));
  EXPECT_EQ(cellKeys(m), cellKeys(a));
  EXPECT_EQ(m.at("thesis_c1").size(), a.at("thesis_c1").size());
  EXPECT_EQ(m.at("shard"), "1/1");
  ASSERT_EQ(m.at("shards").size(), 2u);
  EXPECT_EQ(m.at("shards")[0].at("scenes"), (std::vector<std::string>{"scene2", "N=20"}));
  EXPECT_EQ(m.at("shards")[1].at("scenes"), (std::vector<std::string>{"N=10"}));
  const nlohmann::json s1 = nlohmann::json::parse(slurp(at("s1.json")));
  EXPECT_EQ(m.at("shards")[0].at("machine"), s1.at("machine")) << "each shard's machine is kept";
  EXPECT_NE(merged.find("shard 2/2 (N=10): bench --budget: "), std::string::npos) << merged;
  EXPECT_TRUE(fs::exists(at("rep/index.html")));
  // A cell in two shards (timed on two machines) and a missing or repeated shard are refused.
  nlohmann::json fake = s1;
  fake["shard"] = "2/2";
  std::ofstream(at("fake.json")) << fake.dump();
  auto refused = [&](const std::string& files, const std::string& why) {
    EXPECT_EQ(
        shell(tt + " merge " + files + " --json " + at("x.json") + " > " + at("x.txt") + " 2>&1"),
        4)
        << files;
    EXPECT_NE(slurp(at("x.txt")).find(why), std::string::npos)
        << files << ": " << slurp(at("x.txt"));
    EXPECT_FALSE(fs::exists(at("x.json")));
  };
  refused(at("s1.json") + " " + at("fake.json"),
          "is in another shard too: a cell is never measured on two machines");
  refused(at("s1.json"), "shard 2/2 is missing");
  refused(at("s1.json") + " " + at("s1.json") + " " + at("s2.json"), "shard 1/2 again");
  refused(at("all.json") + " " + at("s1.json"), "is not one of 1");
  fs::remove_all(dir);
}
