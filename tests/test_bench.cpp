// twintrace bench: presets, statistics, error metrics (FLIP), the random scene generator, and a
// tiny end-to-end run checking the JSON/CSV shape and that a lossless preset's error is zero.
// No timing assertions anywhere.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "bench/bench.h"
#include "bench/bench_json.h"
#include "bench/bench_thesis.h"
#include "bench/plot.h"
#include "bench/scale.h"
#include "core/error.h"
#include "junit_support.h"
#include "metrics/image_metrics.h"
#include "metrics/statistics.h"
#include "regress/regression.h"
#include "scene/loader.h"
#include "scene/presets.h"
#include "scene/random_scene.h"
#include "support.h"
#include "util/files.h"

namespace fs = std::filesystem;
using namespace tt;

namespace {

Image flat(int w, int h, Color c) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = c;
  return img;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int run(const std::string& args, const std::string& out) {
  const std::string cmd = std::string(TT_BINARY) + " " + args + " > " + out + " 2>&1";
  return std::system(cmd.c_str());
}

}  // namespace

TEST(BenchPresets, ParsesNamesSwitchesAndKinds) {
  const auto p = parsePresets(
      "# comment\n\nnone: shadow.caching=0  # lossless baseline\nskip: shadow.skipnext=1 # lossy "
      "§4.1.3\n",
      "p.txt");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].name, "none");
  EXPECT_FALSE(p[0].lossy);
  EXPECT_EQ(p[0].comment, "baseline");
  EXPECT_EQ(p[0].where, "p.txt:3");
  EXPECT_TRUE(p[1].lossy);
  ASSERT_EQ(p[1].sets.size(), 1u);
  EXPECT_EQ(p[1].sets[0].first, "shadow.skipnext");
  EXPECT_EQ(p[1].sets[0].second, "1");
}

TEST(BenchPresets, UnknownKeyFailsOnlyWhenSelected) {
  const auto p =
      parsePresets("ok: shadow.use=0 # lossless\nfuture: warp.drive=1 # lossy\n", "p.txt");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p[0].error.empty());
  EXPECT_NE(p[1].error.find("p.txt:2"), std::string::npos) << p[1].error;
  EXPECT_NE(p[1].error.find("unknown setting"), std::string::npos) << p[1].error;
  Config c;
  EXPECT_NO_THROW(applyPreset(c, p[0]));
  EXPECT_EQ(c.str("shadow.use"), "0");
  EXPECT_THROW(applyPreset(c, p[1]), InputError);
}

TEST(BenchPresets, MalformedLinesNameFileAndLine) {
  auto msg = [](const std::string& text) {
    try {
      parsePresets(text, "p.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("a: shadow.use=0\n").find("p.txt:1"), std::string::npos);          // no kind
  EXPECT_NE(msg("\na: shadow.use # lossy\n").find("p.txt:2"), std::string::npos);  // no '='
  EXPECT_NE(msg("a: # lossy\na: # lossless\n").find("defined twice"), std::string::npos);
  EXPECT_NE(msg("just words\n").find("p.txt:1"), std::string::npos);
}

TEST(BenchPresets, ProjectFileLoadsAndHasTheBaseline) {
  const auto p = loadPresets(std::string(TT_SOURCE_DIR) + "/tools/presets.txt");
  const Preset* none = findPreset(p, "none");
  ASSERT_NE(none, nullptr);
  EXPECT_FALSE(none->lossy);
  EXPECT_TRUE(none->error.empty()) << none->error;
}

TEST(BenchThesisTables, ProjectFileParses) {
  const auto t = bench::loadThesisTables(std::string(TT_SOURCE_DIR) + "/tools/thesis_tables.txt");
  std::vector<std::string> ids;
  for (const auto& tab : t) ids.push_back(tab.id);
  for (const char* id : {"3.4.1", "3.4.2", "3.4.3", "4.3.1", "4.3.2", "4.3.3", "4.3.4", "4.3.5",
                         "5.4.1", "5.4.2", "6.3.1", "6.3.2", "C.1"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
  const auto& c1 = t.back();
  EXPECT_EQ(c1.id, "C.1");
  ASSERT_EQ(c1.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(c1.rows[0].published[2], 5.42);
}

TEST(BenchThesisTables, FigureCountMustMatchColumns) {
  EXPECT_THROW(bench::parseThesisTables("table X | t\ncol A | scene=a\nrow r | | 1 2\n", "t.txt"),
               InputError);
}

TEST(BenchStats, MedianPairedSpeedupAndGrowth) {
  EXPECT_DOUBLE_EQ(tt::median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(tt::median({4, 1, 2, 3}), 2.5);
  EXPECT_NEAR(pairedSpeedup({5, 10, 2}, {10, 20, 4}), 0.5, 1e-12);
  EXPECT_NEAR(bench::growthExponent({10, 100, 1000}, {3, 300, 30000}), 2.0, 1e-9);
  EXPECT_TRUE(std::isnan(bench::growthExponent({10}, {1})));
}

TEST(BenchStats, ParetoFront) {
  // (time, error): (1, .5) (2, .2) (3, .3: dominated by (2,.2)) (4, 0)
  const auto f = paretoFront({{3, 0.3}, {1, 0.5}, {4, 0.0}, {2, 0.2}});
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0], 1u);
  EXPECT_EQ(f[1], 3u);
  EXPECT_EQ(f[2], 2u);
}

TEST(BenchFlip, IdenticalImagesAreZero) {
  Image a(24, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x) a.at(x, y) = Color(x / 24.0f, y / 16.0f, ((x ^ y) & 1) * 0.8f);
  EXPECT_EQ(meanFlip(a, a), 0.0);
  const ErrorMetrics m = errorMetrics(a, a);
  EXPECT_EQ(m.meanAbs, 0.0);
  EXPECT_EQ(m.pixelsOver, 0u);
  EXPECT_TRUE(std::isinf(m.psnr));
}

TEST(BenchFlip, UniformBlackAgainstWhiteByHand) {
  // Uniform images have no features, so FLIP is the colour term alone: HyAB(black, white) = 100
  // in Hunt-adjusted L*a*b*, raised to 0.7, redistributed against cmax = HyAB(green, blue)^0.7.
  // Hunt-adjusted green (87.737, -75.6, 72.98), blue (32.297, 25.58, -34.84) (CIELAB, D65).
  const double green[3] = {87.7370, -86.1846 * 0.877370, 83.1812 * 0.877370};
  const double blue[3] = {32.2970, 79.1875 * 0.322970, -107.8602 * 0.322970};
  const double cmax = std::pow(
      std::abs(green[0] - blue[0]) + std::hypot(green[1] - blue[1], green[2] - blue[2]), 0.7);
  const double e = std::pow(100.0, 0.7);
  const double expected = 0.95 + (e - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05;
  const double got = meanFlip(flat(16, 12, Color(0.0f)), flat(16, 12, Color(1.0f)));
  EXPECT_NEAR(got, expected, 2e-3);
  EXPECT_GT(got, 0.95);
  EXPECT_LE(got, 1.0);
}

TEST(BenchFlip, BoundedMonotoneAndSymmetricEnough) {
  const Image ref = flat(20, 20, Color(0.5f));
  double prev = 0.0;
  for (float d : {0.01f, 0.05f, 0.2f, 0.5f}) {
    const double f = meanFlip(ref, flat(20, 20, Color(0.5f + d * 0.99f)));
    EXPECT_GT(f, prev);
    EXPECT_LE(f, 1.0);
    prev = f;
  }
  // A single bright dot on grey: small mean error, per-pixel map within [0, 1].
  Image dot = ref;
  dot.at(10, 10) = Color(1.0f);
  const auto map = flipErrorMap(ref, dot);
  double mean = 0.0;
  for (float v : map) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
    mean += v;
  }
  mean /= double(map.size());
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(mean, 0.1);
  EXPECT_NEAR(meanFlip(ref, dot), meanFlip(dot, ref), 0.02);
}

// Every layout: seeded, and tools/make_random_scene.py writes the very same floats.
TEST(BenchScene, RandomSceneIsSeededAndMatchesThePythonGenerator) {
  for (const Layout layout : {Layout::Field, Layout::Cube, Layout::Clusters}) {
    SCOPED_TRACE(layoutName(layout));
    const Scene a = makeRandomScene(300, 2, 7, layout), b = makeRandomScene(300, 2, 7, layout);
    ASSERT_EQ(a.spheres.size(), 300u);
    EXPECT_EQ(a.lights.size(), 2u);
    EXPECT_EQ(a.planes.size(), 1u);
    for (size_t i = 0; i < 300; ++i) EXPECT_EQ(a.spheres[i].center, b.spheres[i].center);
    EXPECT_NE(makeRandomScene(300, 2, 8, layout).spheres[0].center, a.spheres[0].center);
    const fs::path xml =
        fs::temp_directory_path() / ("tt_bench_layout_" + std::to_string(::getpid()) + ".xml");
    const std::string cmd = "python3 " + std::string(TT_SOURCE_DIR) +
                            "/tools/make_random_scene.py 300 " + xml.string() + " --layout " +
                            layoutName(layout) + " --lights 2 --seed 7";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << " failed (python3 is a set-up dependency)";
    const Scene p = loadScene(xml.string());
    fs::remove(xml);
    ASSERT_EQ(p.spheres.size(), 300u);
    ASSERT_EQ(p.lights.size(), 2u);
    size_t differ = 0;
    for (size_t i = 0; i < 300; ++i)
      differ += p.spheres[i].center != a.spheres[i].center ||
                p.spheres[i].radius != a.spheres[i].radius ||
                p.materials[p.spheres[i].material].name != a.materials[a.spheres[i].material].name;
    EXPECT_EQ(differ, 0u);
    for (size_t i = 0; i < 2; ++i) EXPECT_EQ(p.lights[i].position, a.lights[i].position);
    EXPECT_EQ(p.camera.eye, a.camera.eye);
    EXPECT_EQ(p.camera.target, a.camera.target);
  }
}

// The layouts are what their names say: the field is flat (spheres within 15 units of the
// floor), the cube fills its volume, the clusters' spheres span three decades of radius and
// their densest knot holds far more spheres per volume than the cube.
TEST(BenchScene, LayoutsHaveTheirShapes) {
  const int n = 20000;
  auto spread = [](const Scene& s, int axis) {
    float lo = 1e30f, hi = -1e30f;
    for (const Sphere& sp : s.spheres)
      lo = std::min(lo, sp.center[axis]), hi = std::max(hi, sp.center[axis]);
    return hi - lo;
  };
  const Scene field = makeRandomScene(n, 3, 1, Layout::Field),
              cube = makeRandomScene(n, 3, 1, Layout::Cube),
              clusters = makeRandomScene(n, 3, 1, Layout::Clusters);
  EXPECT_LT(spread(field, 1), 15.0f);
  EXPECT_GT(spread(field, 0), 50.0f * spread(field, 1));
  EXPECT_NEAR(spread(cube, 1) / spread(cube, 0), 1.0, 0.05);
  float rlo = 1e30f, rhi = 0.0f;
  for (const Sphere& sp : clusters.spheres)
    rlo = std::min(rlo, sp.radius), rhi = std::max(rhi, sp.radius);
  EXPECT_GT(rhi / rlo, 1000.0f);
  EXPECT_EQ(parseLayout("clusters"), Layout::Clusters);
  EXPECT_FALSE(parseLayout("grid").has_value());
}

TEST(BenchVerb, TinyRunWritesJsonCsvReportAndLosslessIsExact) {
  const fs::path dir = fs::temp_directory_path() / ("tt_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string json = (dir / "b.json").string(), csv = (dir / "b.csv").string();
  const std::string scene = std::string(TT_SOURCE_DIR) + "/scenes/scene2_config.xml";
  const int rc = run("bench " + scene +
                         " --width 32 --height 24 --runs 2 --warmup 1 --backends thesis,embree "
                         "--presets none,subsample --json " +
                         json + " --csv " + csv + " --report " + (dir / "r").string(),
                     (dir / "out.txt").string());
  ASSERT_EQ(rc, 0) << slurp((dir / "out.txt").string());
  // CSV: a header and one line per raw run: 2 backends x 2 presets x 2 runs.
  std::ifstream c(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(c, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 2 * 2 * 2);
  EXPECT_EQ(lines[0].rfind("scene,backend,preset,lossy,run,ms,", 0), 0u);
  const size_t columns = size_t(std::count(lines[0].begin(), lines[0].end(), ',')) + 1;
  for (const auto& l : lines)
    EXPECT_EQ(size_t(std::count(l.begin(), l.end(), ',')) + 1, columns) << l;
  // JSON: four results, each with its raw runs and error block; the lossless ones exact; the
  // context block names the machine and the build.
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(j.at("results").size(), 4u);
  for (const auto& r : j["results"]) {
    EXPECT_EQ(r.at("runs_ms").size(), 2u);
    for (const char* key : {"median_ms", "mrays_per_s", "speedup_vs_none", "error"})
      EXPECT_TRUE(r.contains(key)) << key;
    EXPECT_TRUE(r["error"].contains("flip") && r["error"].contains("psnr"));
    if (r["preset"] == "none") {
      EXPECT_EQ(r["error"]["mae"].get<double>(), 0.0);
    }
  }
  for (const char* key :
       {"date", "cpu_model", "num_cpus", "git_commit", "build_type", "flags", "isa"})
    EXPECT_TRUE(j.at("context").contains(key)) << key;
  EXPECT_GE(j["context"]["num_cpus"].get<int>(), 1);
  for (const auto& l : lines) {
    if (l.find(",none,") == std::string::npos) continue;
    // mae,rmse,psnr,max_error,pixels_over_1_255,flip are the last six fields
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    ASSERT_GE(f.size(), 6u);
    EXPECT_EQ(std::stod(f[f.size() - 6]), 0.0) << l;  // mae
    EXPECT_EQ(f[f.size() - 4], "null") << l;          // psnr: infinite
    EXPECT_EQ(f[f.size() - 2], "0") << l;             // pixels over 1/255
    EXPECT_EQ(std::stod(f[f.size() - 1]), 0.0) << l;  // flip
  }
  EXPECT_TRUE(fs::exists(dir / "r" / "index.html"));
  EXPECT_NE(slurp((dir / "r" / "index.html").string()).find("<svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "r" / "scene2_config_thesis_none.png"));
  // A FLIP map beside every lossy image (subsample), none beside the lossless ones; the map is
  // the FLIP map of the image against the reference backend's.
  ASSERT_EQ(run("render " + scene + " --width 32 --height 24 --backend reference -o " +
                    (dir / "ref.png").string(),
                (dir / "ref.txt").string()),
            0);
  const Image reference = readImage((dir / "ref.png").string());
  const std::string html = slurp((dir / "r" / "index.html").string());
  for (const char* b : {"thesis", "embree"}) {
    const std::string map = std::string("scene2_config_") + b + "_subsample_flip.png";
    EXPECT_NE(html.find("src='" + map + "'"), std::string::npos) << map;
    ASSERT_TRUE(fs::exists(dir / "r" / map)) << map;
    EXPECT_FALSE(fs::exists(dir / "r" / (std::string("scene2_config_") + b + "_none_flip.png")));
    const Image shown = readImage((dir / "r" / map).string());
    const Image image =
        readImage((dir / "r" / (std::string("scene2_config_") + b + "_subsample.png")).string());
    const Image expected = flipMapImage(reference, image);
    ASSERT_EQ(shown.width(), expected.width());
    ASSERT_EQ(shown.height(), expected.height());
    // The image went through an 8-bit PNG before this FLIP, the report's map did not: a few levels.
    double worst = 0;
    for (int y = 0; y < shown.height(); ++y)
      for (int x = 0; x < shown.width(); ++x)
        for (int k = 0; k < 3; ++k)
          worst = std::max(worst, double(std::abs(shown.at(x, y)[k] - expected.at(x, y)[k])));
    EXPECT_LT(worst, 8.0 / 255) << map;
  }
  for (const auto& r : j["results"]) {
    if (r["preset"] == "subsample") {
      EXPECT_GT(r["truth"]["flip"].get<double>(), 0.0) << r["backend"];
    }
  }
  fs::remove_all(dir);
}

TEST(BenchVerb, UnavailablePresetIsAClearErrorOnlyWhenSelected) {
  const fs::path dir = fs::temp_directory_path() / ("tt_bench_p_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string presets = (dir / "p.txt").string();
  std::ofstream(presets) << "none: shadow.caching=0 # lossless\nfuture: warp.drive=1 # lossy\n";
  const std::string scene = std::string(TT_SOURCE_DIR) + "/scenes/scene2_config.xml";
  const std::string common = "bench " + scene +
                             " --width 16 --height 12 --runs 1 --warmup 0 --backends thesis "
                             "--no-flip --presets-file " +
                             presets;
  EXPECT_EQ(run(common, (dir / "a.txt").string()), 0) << slurp((dir / "a.txt").string());
  EXPECT_NE(slurp((dir / "a.txt").string()).find("skipping preset 'future'"), std::string::npos);
  EXPECT_NE(run(common + " --presets future", (dir / "b.txt").string()), 0);
  const std::string err = slurp((dir / "b.txt").string());
  EXPECT_NE(err.find("unknown setting 'warp.drive'"), std::string::npos) << err;
  EXPECT_NE(err.find("p.txt:2"), std::string::npos) << err;
  fs::remove_all(dir);
}

namespace {

// RFC 4180 records: quoted fields may hold commas, doubled quotes and line breaks.
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false, wasQuoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
        field += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        field += c;
    } else if (c == '"') {
      EXPECT_TRUE(field.empty() && !wasQuoted) << "quote inside an unquoted field";
      quoted = wasQuoted = true;
    } else if (c == ',' || c == '\n') {
      rows.back().push_back(field);
      field.clear();
      wasQuoted = false;
      if (c == '\n') rows.emplace_back();
    } else {
      field += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quote";
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

bench::Result fakeResult(const std::string& scene, const std::string& preset, double flip) {
  bench::Result r;
  r.scene = scene;
  r.sceneLabel = "s";
  r.backend = "thesis";
  r.preset = preset;
  r.ms = {2.0, 3.0};
  r.medianMs = r.minMs = 2.0;
  r.maxMs = 3.0;
  r.speedupVsNone = r.speedupVsThesis = std::nan("");
  r.error.flip = flip;
  r.truth.flip = flip;
  r.image = flat(4, 3, Color(0.5f));
  return r;
}

bench::BenchPlan fakePlan(const std::string& scene) {
  bench::BenchPlan plan;
  bench::BenchScene bs;
  bs.path = scene;
  plan.scenes.push_back(std::move(bs));
  plan.backends = {"thesis"};
  plan.runs = 2;
  plan.warmup = 0;
  return plan;
}

}  // namespace

TEST(BenchCsv, FieldsWithCommasQuotesAndNewlinesAreQuoted) {
  tt::testing::TempDir dir("bench_csv");
  const std::string scene = "my scenes/a,b \"quoted\"\nline.xml";
  bench::writeCsv({fakeResult(scene, "p,1", 0.25)}, dir / "out.csv");
  const auto rows = parseCsv(slurp(dir / "out.csv"));
  ASSERT_EQ(rows.size(), 3u);  // header + two runs
  for (const auto& row : rows) EXPECT_EQ(row.size(), rows[0].size());
  EXPECT_EQ(rows[1][0], scene);
  EXPECT_EQ(rows[1][1], "thesis");
  EXPECT_EQ(rows[1][2], "p,1");
  EXPECT_EQ(rows[2][4], "1");  // run index
  EXPECT_EQ(std::stod(rows[1].back()), 0.25);
}

TEST(BenchFlip, NotMeasuredIsNotZero) {
  const Image a = flat(8, 8, Color(0.2f)), b = flat(8, 8, Color(0.3f));
  EXPECT_TRUE(std::isnan(errorMetrics(a, b, false).flip));
  EXPECT_GT(errorMetrics(a, b, true).flip, 0.0);

  tt::testing::TempDir dir("bench_noflip");
  const bench::BenchPlan plan = fakePlan("s.xml");
  std::vector<bench::Result> results = {fakeResult("s.xml", "none", std::nan(""))};
  // Table: "-" in the FLIP column, never 0.00000.
  const std::string tablePath = dir / "table.txt";
  std::FILE* f = std::fopen(tablePath.c_str(), "w");
  ASSERT_TRUE(f);
  bench::printTable(plan, results, f);
  std::fclose(f);
  const std::string table = slurp(tablePath);
  EXPECT_EQ(table.find("0.00000"), std::string::npos) << table;
  std::string row = table.substr(table.find("\nthesis"));
  while (!row.empty() && (row.back() == '\n' || row.back() == ' ')) row.pop_back();
  EXPECT_EQ(row.substr(row.size() - 2), " -") << row;
  // JSON: null. CSV: an empty last field.
  bench::writeJson(plan, results, dir / "out.json");
  EXPECT_TRUE(
      nlohmann::json::parse(slurp(dir / "out.json"))["results"][0]["error"]["flip"].is_null());
  bench::writeCsv(results, dir / "out.csv");
  const auto rows = parseCsv(slurp(dir / "out.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].back(), "");
  EXPECT_EQ(rows[1].size(), rows[0].size());
}

TEST(BenchReport, EscapesQuotesInsideSingleQuotedAttributes) {
  tt::testing::TempDir dir("bench_report");
  const bench::BenchPlan plan = fakePlan("s.xml");
  std::vector<bench::Result> results = {fakeResult("s.xml", "it's", 0.1)};
  bench::writeReport(plan, results, dir / "r");
  const std::string html = slurp(dir / "r/index.html");
  EXPECT_EQ(html.find("it's"), std::string::npos) << html;
  EXPECT_NE(html.find("src='s_thesis_it&#39;s.png'"), std::string::npos) << html;
}

// The label boxes of the time-vs-error plot, read back from the SVG: x, y - baseline, textLength.
static std::vector<plot::Box> svgLabelBoxes(const std::string& svg) {
  std::vector<plot::Box> boxes;
  const std::regex re("<text class='lbl' x='([-0-9.e]+)' y='([-0-9.e]+)' textLength='([-0-9.e]+)'");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator();
       ++it)
    boxes.push_back({std::stod((*it)[1]), std::stod((*it)[2]) - plot::kBaseline,
                     std::stod((*it)[3]), plot::kLabelH});
  return boxes;
}

TEST(BenchReport, TimeVsErrorLabelsNeverOverlap) {
  // Twenty-four presets on two backends crowded near two points (what the thesis scenes give:
  // many lossless switches with the same error and nearly the same time).
  tt::testing::TempDir dir("bench_labels");
  bench::BenchPlan plan = fakePlan("s.xml");
  plan.backends = {"thesis", "embree"};
  plan.flip = true;
  std::vector<bench::Result> results;
  for (int i = 0; i < 24; ++i) {
    bench::Result r = fakeResult("s.xml", "preset_" + std::to_string(i), i % 3 == 0 ? 0.02 : 0.0);
    r.backend = i < 12 ? "thesis" : "embree";
    r.medianMs = (i < 12 ? 10.0 : 2.0) + 0.01 * i;
    results.push_back(r);
  }
  bench::writeReport(plan, results, dir / "r");
  const std::string html = slurp(dir / "r/index.html");
  const std::vector<plot::Box> boxes = svgLabelBoxes(html);
  ASSERT_EQ(boxes.size(), results.size()) << html;
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(plot::overlaps(boxes[i], boxes[j])) << i << " " << j;
  // The labels are stretched to exactly their box (lengthAdjust), and the error is the reference's.
  EXPECT_NE(html.find("lengthAdjust='spacingAndGlyphs'"), std::string::npos);
  EXPECT_NE(html.find("mean FLIP vs the reference backend"), std::string::npos);
}

TEST(BenchReport, TimeVsErrorPlotsTheErrorAgainstTheReference) {
  tt::testing::TempDir dir("bench_truth");
  bench::BenchPlan plan = fakePlan("s.xml");
  bench::Result r = fakeResult("s.xml", "lossy_one", 0.0);
  r.truth.flip = 0.125;  // thesis/none agrees with the image, the reference does not
  std::vector<bench::Result> results = {r};
  bench::writeReport(plan, results, dir / "r");
  const std::string html = slurp(dir / "r/index.html");
  EXPECT_NE(html.find("thesis/lossy_one: 2.00 ms, FLIP 0.1250"), std::string::npos) << html;
}

TEST(BenchScaleReport, LogLogPlotsOfTimeBuildAndMemoryWithTheirFits) {
  tt::testing::TempDir dir("bench_scale");
  std::vector<bench::ScalePoint> pts;
  for (int n : {100, 1000, 10000, 100000}) {
    bench::ScalePoint p;
    p.n = n;
    p.backend = "thesis";
    p.medianMs = p.minMs = p.maxMs = 0.02 * n;        // N^1
    p.buildMs = 1e-3 * n * std::log2(double(n)) / 4;  // N log N: R^2 just under 1
    p.startRssMb = 10;
    p.peakRssMb = 10 + 1e-4 * std::pow(double(n), 1.5);  // N^1.5
    pts.push_back(p);
    p.backend = "embree";
    p.medianMs = p.minMs = p.maxMs = 0.5 * std::sqrt(double(n));  // N^0.5
    p.buildMs = 1e-4 * n;
    p.peakRssMb = 10 + 1e-3 * n;
    if (n == 100000) p.skipped = "skipped: predicted 99 s > --scale-budget 60 s";
    pts.push_back(p);
  }
  bench::writeScaleReport(pts, "test points", dir / "r");
  const std::string html = slurp(dir / "r/index.html");
  for (const char* f : {"scale_frame.svg", "scale_build.svg", "scale_memory.svg"})
    EXPECT_TRUE(fs::exists(fs::path(dir / "r") / f)) << f;
  const std::string frame = slurp(dir / "r/scale_frame.svg"),
                    memory = slurp(dir / "r/scale_memory.svg");
  const std::string build = slurp(dir / "r/scale_build.svg");
  EXPECT_NE(frame.find("thesis: ~ N^1.00, R\u00b2 1.0000 (4 points)"), std::string::npos) << frame;
  EXPECT_NE(frame.find("embree: ~ N^0.50, R\u00b2 1.0000 (3 points)"), std::string::npos) << frame;
  EXPECT_NE(memory.find("thesis: ~ N^1.50, R\u00b2 1.0000 (4 points)"), std::string::npos)
      << memory;
  // N log N over three decades reads as ~N^1.13 with R^2 just below 1 (0.999x).
  EXPECT_NE(build.find("thesis: ~ N^1.13, R\u00b2 0.999"), std::string::npos) << build;
  EXPECT_NE(html.find("skipped: predicted 99 s"), std::string::npos);
  EXPECT_NE(html.find(frame.substr(0, 60)), std::string::npos);  // the plots are inline too
}

TEST(BenchVerb, ScaleWritesItsReport) {
  tt::testing::TempDir dir("bench_scale_verb");
  const auto r = tt::testing::runTwintrace(
      "bench --scale 4,16,64 --backends thesis --width 16 --height 12 "
      "--runs 1 --warmup 0 --report " +
      dir / "r");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("R^2 "), std::string::npos) << r.out;
  const std::string html = slurp(dir / "r/index.html"), frame = slurp(dir / "r/scale_frame.svg");
  size_t circles = 0;
  for (size_t at = frame.find("class='pt'"); at != std::string::npos;
       at = frame.find("class='pt'", at + 1))
    ++circles;
  EXPECT_EQ(circles,
            3u);  // one per measured N (memory above the start may be 0 at N = 4: not drawn)
  EXPECT_NE(frame.find("thesis: ~ N^"), std::string::npos) << frame;
  EXPECT_NE(html.find(frame.substr(0, 80)), std::string::npos);
  EXPECT_NE(slurp(dir / "r/scale_memory.svg").find("thesis: "), std::string::npos);
}

TEST(BenchVerb, ThesisAndScaleRefuseFileOutputs) {
  for (const char* mode : {"--thesis", "--scale 10"})
    for (const char* flag : {"--json", "--csv", "--report"}) {
      if (std::string(mode) == "--scale 10" && std::string(flag) == "--report")
        continue;  // its plots
      const auto r = tt::testing::runTwintrace(std::string("bench ") + mode + " " + flag +
                                               " /tmp/tt_never_written");
      EXPECT_EQ(r.code, 64) << mode << " " << flag << ": " << r.out;
      EXPECT_NE(r.out.find(std::string(flag) + " is not supported with"), std::string::npos)
          << r.out;
    }
  EXPECT_FALSE(fs::exists("/tmp/tt_never_written"));
}

TEST(BenchVerb, SeedIsAnUnsigned64BitNumber) {
  for (const char* bad : {"-1", "18446744073709551616", "1.5", "x"}) {
    const auto r = tt::testing::runTwintrace(std::string("bench --scale 10 --seed ") + bad);
    EXPECT_EQ(r.code, 64) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--seed needs an unsigned 64-bit integer"), std::string::npos) << r.out;
  }
  // The largest seed runs; one point has no fitted exponent: "n/a", never "nan".
  const auto r = tt::testing::runTwintrace(
      "bench --scale 5 --seed 18446744073709551615 --backends thesis --width 8 --height 6 --runs 1 "
      "--warmup 0");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seed 18446744073709551615"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame time ~ n/a, build ~ n/a, memory above start ~ n/a"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

// bench, regress and diff share one pixel-difference pass: its counts match a count by hand, and
// the bench metrics and the regression comparison report the same numbers from it.
TEST(ImageDiff, OnePassServesBenchRegressAndDiff) {
  Image a(29, 17), b(29, 17);
  uint64_t overWarn = 0, overFail = 0;
  double sum = 0.0, maxErr = 0.0;
  for (int y = 0; y < 17; ++y)
    for (int x = 0; x < 29; ++x) {
      bool w = false, f = false;
      for (int c = 0; c < 3; ++c) {
        a.at(x, y)[c] = float((x * 7 + y * 13 + c * 5) % 256) / 255.0f;
        b.at(x, y)[c] =
            float((x * 7 + y * 13 + c * 5 + ((x * y + c) % 4 == 0 ? (x % 3) : 0)) % 256) / 255.0f;
        const double d = std::abs(double(a.at(x, y)[c]) - double(b.at(x, y)[c]));
        sum += d;
        maxErr = std::max(maxErr, d);
        w |= d > 0.003;
        f |= d > 0.006;
      }
      overWarn += w;
      overFail += f;
    }
  const PixelDiff d = diffPixels(a, b, 0.006f, 0.003f, false);
  EXPECT_EQ(d.overWarn, overWarn);
  EXPECT_EQ(d.overFail, overFail);
  EXPECT_GT(d.overFail, 0u);
  EXPECT_LT(d.overFail, d.overWarn);
  EXPECT_NEAR(d.meanError, sum / (29 * 17 * 3), 1e-9);
  EXPECT_NEAR(d.maxError, maxErr, 1e-7);
  const ErrorMetrics m = errorMetrics(a, b, false);
  regress::Thresholds t;
  t.fail = 1.0 / 255.0;
  const regress::Comparison c = regress::compareToReference(a, b, t);
  EXPECT_EQ(m.meanAbs, c.meanError);
  EXPECT_EQ(m.maxError, c.maxError);
  EXPECT_EQ(m.psnr, c.psnr);
  EXPECT_EQ(m.pixelsOver, c.over);
  EXPECT_TRUE(std::isinf(diffPixels(a, a, 0.0f, 0.0f, false).psnr));
  EXPECT_THROW(diffPixels(a, Image(3, 3), 0.1f, 0.1f, false), std::invalid_argument);
}

namespace {
// Runs the thesis tables `text` (SCENE in it names a one-sphere scene) with `presets` at 8x6, 3
// runs after 1 warm-up; what they print, and each interleaved run's frame count.
std::string runTinyTables(const std::string& name, std::string text, const std::string& presets,
                          std::vector<int>& framesPerRun) {
  tt::testing::TempDir dir(name);
  const std::string scene = dir / "s.xml";
  std::ofstream(scene)
      << "<scene><camera><eye x='0' y='1' z='-6'/><target x='0' y='0' z='0'/></camera>"
         "<light><position x='2' y='4' z='-3'/></light>"
         "<sphere><position x='0' y='0' z='0'/><radius value='1'/></sphere></scene>\n";
  for (size_t at; (at = text.find("SCENE")) != std::string::npos;) text.replace(at, 5, scene);
  bench::ThesisOptions opt;
  opt.runs = 3;
  opt.warmup = 1;
  opt.commonSets = {"resolution.width=8", "resolution.height=6", "threads.value=1"};
  util::Progress progress;
  progress.report = [&](const std::string&, int done, int total, double) {
    if (done == 1) framesPerRun.push_back(total);
  };
  const std::string outPath = dir / "out.txt";
  std::FILE* out = std::fopen(outPath.c_str(), "w");
  if (!out) return "cannot write " + outPath;
  bench::runThesisTables(bench::parseThesisTables(text, "t.txt"), parsePresets(presets, "p.txt"),
                         opt, out, &progress);
  std::fclose(out);
  return slurp(outPath);
}

std::string lineOf(const std::string& printed, const std::string& row) {
  const size_t at = printed.find("\n" + row);
  if (at == std::string::npos) return "";
  return printed.substr(at + 1, printed.find('\n', at + 1) - at - 1);
}
}  // namespace

// Every thesis table is one interleaved run of its rows and its baseline: a row equal to a cell of
// an earlier table is measured again, and a `vs` table runs the baseline table's cells beside
// its own. Counted by the frames of each run (runs + warm-up per distinct cell).
TEST(BenchThesisTables, EachTableRunsItsRowsWithItsOwnBaseline) {
  std::vector<int> framesPerRun;
  const std::string printed = runTinyTables("bench_thesis_pairing",
                                            "table A | first\nbase preset=none scene=SCENE\ncol c "
                                            "| \nrow r0 | | 1\nrow r1 | shadow.use=0 | 2\n"
                                            "table B | against A\nvs A\nbase preset=none "
                                            "scene=SCENE\ncol c | \nrow q0 | shadow.use=0 | 1\n"
                                            "row q1 | light.rangechecking=1 | 1\n"
                                            "table C | own first row, equal to A's\nbase "
                                            "preset=none scene=SCENE\ncol c | \nrow p0 | | 1\n"
                                            "row p1 | reflection.depth=0 | 1\n",
                                            "none: shadow.caching=0 # lossless\n", framesPerRun);
  // A: r0, r1. B: q0 (= A's r1), q1, and A's r0 as q0's baseline: three cells, run again.
  // C: p0 (= A's r0) and p1, both measured in C's own run.
  EXPECT_EQ(framesPerRun, (std::vector<int>{2 * 4, 3 * 4, 2 * 4})) << printed;
  // Every row after a baseline has a percentage of ours (paired: the same run).
  for (const char* row : {"r1", "q0", "q1", "p1"}) {
    const std::string line = lineOf(printed, row);
    ASSERT_FALSE(line.empty()) << row << "\n" << printed;
    EXPECT_EQ(std::count(line.begin(), line.end(), '%'), 2) << line;
  }
}

// Each row is also measured on top of preset fast (issue 20), against the first row on fast.
TEST(BenchThesisTables, EachRowAlsoRunsOnTopOfFast) {
  std::vector<int> framesPerRun;
  const std::string printed = runTinyTables(
      "bench_thesis_fast",
      "table A | first\nbase preset=none scene=SCENE\ncol c | \nrow r0 | | 1\nrow r1 | "
      "shadow.use=0 | 2\n",
      "none: hierarchy.type=none # lossless\nfast: hierarchy.type=bvh # lossless\n", framesPerRun);
  EXPECT_EQ(framesPerRun, (std::vector<int>{4 * 4})) << "r0, r1 and both on fast, one run\n"
                                                     << printed;
  const std::string line = lineOf(printed, "r1");
  ASSERT_FALSE(line.empty()) << printed;
  EXPECT_EQ(std::count(line.begin(), line.end(), '%'), 3) << "2004 %, ours %, fast %: " << line;
}

// The bench plan reads the settings registry: a preset's switch that means nothing for a backend
// is named beside its row.
TEST(BenchPlan, NotesPresetSwitchesThatDoNotApply) {
  const auto presets = tt::parsePresets(
      "bvh: hierarchy.type=bvh  # lossless\noct: hierarchy.type=octree octree.depth=5 "
      "camera.steps=1  # lossless\n",
      "p.txt");
  tt::Config embree, bvh;
  embree.setBackend("embree");
  bvh.setStructure(tt::Structure::Bvh, "test");
  EXPECT_EQ(tt::bench::notApplicableKeys(presets[0], embree),
            std::vector<std::string>{"hierarchy.type"});
  EXPECT_TRUE(tt::bench::notApplicableKeys(presets[0], bvh).empty());
  EXPECT_EQ(tt::bench::notApplicableKeys(presets[1], bvh),
            std::vector<std::string>{"octree.depth"});
}

// ---- the baseline gate -------------------------------------------------------------------------

namespace {

nlohmann::json runsDoc(const std::vector<double>& ms) {
  return {{"results",
           {{{"scene", "s.xml"}, {"backend", "thesis"}, {"preset", "none"}, {"runs_ms", ms}}}}};
}

}  // namespace

TEST(BenchGate, MannWhitneyTellsAShiftFromNoise) {
  const std::vector<double> a = {10, 11, 9, 10.5, 9.5, 10.2, 9.8, 10.1};
  std::vector<double> slower;
  for (double v : a) slower.push_back(v * 1.3);
  EXPECT_LT(bench::mannWhitneyGreater(a, slower), 0.01);
  EXPECT_GT(bench::mannWhitneyGreater(slower, a), 0.99);
  EXPECT_GT(bench::mannWhitneyGreater(a, a), 0.3);
  EXPECT_EQ(bench::mannWhitneyGreater({}, a), 1.0);
}

TEST(BenchGate, FlagsASignificantSlowdownOnly) {
  const std::vector<double> base = {10, 11, 9, 10.5, 9.5, 10.2, 9.8};
  std::vector<double> slow, slightly;
  for (double v : base) slow.push_back(v * 1.25), slightly.push_back(v * 1.05);
  EXPECT_EQ(bench::compareRuns(runsDoc(base), runsDoc(slow), 0.10, "b.json").slower, 1);
  EXPECT_EQ(bench::compareRuns(runsDoc(base), runsDoc(slightly), 0.10, "b.json").slower, 0);
  EXPECT_EQ(bench::compareRuns(runsDoc(base), runsDoc(base), 0.10, "b.json").slower, 0);
  // 25% slower on the median but the runs overlap wholly: not significant, not flagged.
  EXPECT_EQ(
      bench::compareRuns(runsDoc({10, 10, 10, 10, 30}), runsDoc({12.5, 12.5, 1, 1, 30}), 0.10, "b")
          .slower,
      0);
  const bench::GateResult other =
      bench::compareRuns(runsDoc(base), {{"results", nlohmann::json::array()}}, 0.1, "b");
  EXPECT_TRUE(other.cases.empty());
  EXPECT_THROW(bench::compareRuns({{"tool", "x"}}, runsDoc(base), 0.1, "b.json"), tt::InputError);
}

// ---- the gate's small-sample rule (issue 23): 1-4 runs on either side --------------------------

namespace {

// n runs of a steady case: 10 ms, 10.01 ms, ... (times scale)
std::vector<double> steady(size_t n, double scale = 1.0) {
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) v.push_back((10.0 + 0.01 * double(i)) * scale);
  return v;
}

// n runs whose median is far slower than steady()'s (24.5 ms or more) but whose lower half (9 ms)
// is faster than every steady run: the U test alone never calls them slower.
std::vector<double> slowMedianOverlapping(size_t n) {
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) v.push_back(i < n / 2 ? 9.0 : 40.0);
  return v;
}

bench::CaseChange gateCase(const std::vector<double>& base, const std::vector<double>& now) {
  const bench::GateResult g = bench::compareRuns(runsDoc(base), runsDoc(now), 0.10, "b.json");
  EXPECT_EQ(g.cases.size(), 1u);
  return g.cases.empty() ? bench::CaseChange{} : g.cases.front();
}

std::string printedGate(const std::vector<double>& base, const std::vector<double>& now) {
  char* text = nullptr;
  size_t size = 0;
  std::FILE* out = open_memstream(&text, &size);
  bench::printGate(bench::compareRuns(runsDoc(base), runsDoc(now), 0.10, "b.json"), 0.10, out);
  std::fclose(out);
  const std::string s(text, size);
  std::free(text);
  return s;
}

// Every pair of run counts with 1-4 runs on one side: (small, other) and (other, small). Written
// out, not from kMinRunsForTest, so that lowering the minimum fails these tests.
std::vector<std::pair<size_t, size_t>> smallSamplePairs() {
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t small : {1, 2, 3, 4})
    for (size_t other : {1, 2, 3, 4, 5, 9, 20})
      pairs.insert(pairs.end(), {{small, other}, {other, small}});
  return pairs;
}

}  // namespace

// The planted mutant of issue 23 never flagged a slowdown with fewer than 5 runs on a side: with
// too few runs a median change past the gate is SLOWER, though the U test alone would pass it.
TEST(BenchGateSmallSamples, FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide) {
  for (const auto& [nb, nn] : smallSamplePairs()) {
    const bench::CaseChange c = gateCase(steady(nb), slowMedianOverlapping(nn));
    ASSERT_GT(c.change, 1.0) << nb << " and " << nn;
    ASSERT_GE(c.pValue, bench::kAlpha) << nb << " and " << nn;  // the U test would not flag it
    EXPECT_FALSE(c.tested) << nb << " and " << nn;
    EXPECT_TRUE(c.slower) << nb << " and " << nn;
    EXPECT_EQ(c.baseRuns, nb);
    EXPECT_EQ(c.newRuns, nn);
  }
}

// ... and a change within the gate passes, however clean the separation (every new run slower).
TEST(BenchGateSmallSamples, PassesAChangeWithinTheGateWithOneToFourRuns) {
  for (const auto& [nb, nn] : smallSamplePairs()) {
    const bench::CaseChange c = gateCase(steady(nb), steady(nn, 1.05));
    ASSERT_LT(c.change, 0.10) << nb << " and " << nn;
    EXPECT_FALSE(c.tested) << nb << " and " << nn;
    EXPECT_FALSE(c.slower) << nb << " and " << nn;
  }
}

// The output says why: the verdict names the rule and the counts, p is "-", and a note follows.
TEST(BenchGateSmallSamples, SaysTooFewRunsForTheUTest) {
  for (const auto& [nb, nn] : smallSamplePairs()) {
    const std::string text = printedGate(steady(nb), slowMedianOverlapping(nn));
    const std::string counts = std::to_string(nb) + " and " + std::to_string(nn);
    EXPECT_NE(
        text.find("SLOWER (too few runs for the U test: " + counts + ", need 5 each; median only)"),
        std::string::npos)
        << text;
    EXPECT_NE(text.find("%       -  SLOWER"), std::string::npos) << text;
    EXPECT_NE(text.find("note: 1 of 1 cases have too few runs for the U test"), std::string::npos)
        << text;
    EXPECT_NE(text.find("gate: 1 of 1 cases slower than +10.0%: FAIL"), std::string::npos) << text;
    EXPECT_NE(printedGate(steady(nb), steady(nn, 1.05))
                  .find("ok (too few runs for the U test: " + counts),
              std::string::npos)
        << counts;
  }
  const std::string tested = printedGate(steady(5), slowMedianOverlapping(5));
  EXPECT_EQ(tested.find("too few runs"), std::string::npos) << tested;
  EXPECT_NE(tested.find("noise (not significant)"), std::string::npos) << tested;
}

// From 5 runs on each side the U test decides: a wholly overlapping slowdown of the median is
// noise, a clean one is SLOWER, at 5 and 5 as at more.
TEST(BenchGateSmallSamples, UsesTheUTestFromFiveRunsOnEachSide) {
  for (const auto& [nb, nn] :
       std::vector<std::pair<size_t, size_t>>{{5, 5}, {5, 9}, {9, 5}, {5, 20}, {20, 5}}) {
    const bench::CaseChange noise = gateCase(steady(nb), slowMedianOverlapping(nn));
    EXPECT_TRUE(noise.tested) << nb << " and " << nn;
    EXPECT_GT(noise.change, 1.0) << nb << " and " << nn;
    EXPECT_FALSE(noise.slower) << nb << " and " << nn;
    const bench::CaseChange clean = gateCase(steady(nb), steady(nn, 1.5));
    EXPECT_TRUE(clean.tested) << nb << " and " << nn;
    EXPECT_LT(clean.pValue, bench::kAlpha) << nb << " and " << nn;
    EXPECT_TRUE(clean.slower) << nb << " and " << nn;
  }
}

// Why 5: the U test's p with k of the new runs below some base runs (U = n*n - k). At 2 a side it
// never reaches alpha; at 3 one run out of order, at 4 two, hide the slowdown; at 5 four do not.
TEST(BenchGateSmallSamples, TheMinimumIsWhereTheUTestSurvivesRunsOutOfOrder) {
  auto pWithInversions = [](size_t n, size_t k) {
    std::vector<double> now = steady(n, 2.0);
    if (k) now[0] = steady(n)[n - k] - 0.005;  // below the k slowest base runs
    return bench::mannWhitneyGreater(steady(n), now);
  };
  EXPECT_GE(pWithInversions(2, 0), bench::kAlpha);
  EXPECT_GE(pWithInversions(3, 1), bench::kAlpha);
  EXPECT_GE(pWithInversions(4, 2), bench::kAlpha);
  EXPECT_LT(pWithInversions(bench::kMinRunsForTest, 4), bench::kAlpha);
}

// The exit code of `twintrace ARGS > out`.
int code(const std::string& args, const std::string& out) {
  const int status = run(args, out);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The verb: a baseline made from a real run with a synthetic slowdown (its runs scaled so today's
// run is 1000x slower) fails with exit 5; scaled the other way it passes. (A factor of 3 was
// within the noise of a 32x24 frame under a loaded CI machine: the test failed once there.)
TEST(BenchGate, VerbExitsFiveOnlyWhenSlowerThanTheBaseline) {
  tt::testing::TempDir dir("bench_gate");
  const std::string scene = std::string(TT_SOURCE_DIR) + "/scenes/scene2_config.xml";
  const std::string common = "bench " + scene +
                             " --width 32 --height 24 --runs 7 --warmup 1 --backends thesis "
                             "--presets none --no-flip --quiet ";
  ASSERT_EQ(code(common + "--json " + (dir / "a.json"), dir / "a.txt"), 0) << slurp(dir / "a.txt");
  const nlohmann::json a = nlohmann::json::parse(slurp(dir / "a.json"));
  auto scaled = [&](double f, const std::string& name) {
    nlohmann::json b = a;
    for (auto& r : b["results"])
      for (auto& ms : r["runs_ms"]) ms = ms.get<double>() * f;
    std::ofstream(dir / name) << b.dump();
    return dir / name;
  };
  const std::string faster = scaled(1e-3, "old_faster.json"),
                    slower = scaled(1e3, "old_slower.json");
  EXPECT_EQ(code(common + "--baseline " + faster, dir / "f.txt"), 5) << slurp(dir / "f.txt");
  EXPECT_NE(slurp(dir / "f.txt").find("SLOWER"), std::string::npos) << slurp(dir / "f.txt");
  EXPECT_EQ(code(common + "--baseline " + slower + " --max-slowdown=10%", dir / "s.txt"), 0)
      << slurp(dir / "s.txt");
  EXPECT_NE(slurp(dir / "s.txt").find("gate: 0 of 1 cases"), std::string::npos)
      << slurp(dir / "s.txt");
  EXPECT_EQ(code(common + "--baseline " + (dir / "missing.json"), dir / "m.txt"), 4);
  EXPECT_EQ(code(common + "--baseline " + faster + " --max-slowdown lots", dir / "u.txt"), 64);
}

// bench --baseline B --junit F: the gate as JUnit XML, a testcase per case and backend; the slower
// one fails with its medians, change and p; a case the baseline lacks is skipped.
TEST(BenchGate, JunitNamesTheSlowerCaseWithItsNumbers) {
  tt::testing::TempDir dir("bench_junit");
  const std::string scene = std::string(TT_SOURCE_DIR) + "/scenes/scene2_config.xml";
  const std::string common =
      "bench " + scene +
      " --width 32 --height 24 --runs 7 --warmup 1 --presets none --no-flip --quiet ";
  ASSERT_EQ(code(common + "--backends thesis,embree --json " + (dir / "a.json"), dir / "a.txt"), 0)
      << slurp(dir / "a.txt");
  nlohmann::json a = nlohmann::json::parse(slurp(dir / "a.json"));
  for (auto& r : a["results"])  // the baseline: thesis 1000x faster, embree 1000x slower
    for (auto& ms : r["runs_ms"]) ms = ms.get<double>() * (r["backend"] == "thesis" ? 1e-3 : 1e3);
  std::ofstream(dir / "base.json") << a.dump();
  EXPECT_EQ(code(common + "--backends thesis,embree,embree-native --baseline " +
                     (dir / "base.json") + " --junit " + (dir / "gate.xml"),
                 dir / "g.txt"),
            5)
      << slurp(dir / "g.txt");
  const std::vector<std::string> cases = tt::testing::junitCases(dir / "gate.xml");
  ASSERT_EQ(cases.size(), 3u) << slurp(dir / "gate.xml");
  EXPECT_EQ(cases[0].rfind("bench.thesis scene2_config.xml none: failure slower: median ", 0), 0u)
      << cases[0];
  EXPECT_NE(cases[0].find(" ms -> "), std::string::npos) << cases[0];
  EXPECT_NE(cases[0].find("gate +10.0%), p 0.0"), std::string::npos) << cases[0];
  EXPECT_EQ(cases[1], "bench.embree scene2_config.xml none");
  EXPECT_NE(cases[2].find("embree-native"), std::string::npos) << cases[2];
  EXPECT_NE(cases[2].find(": skipped not in the baseline"), std::string::npos) << cases[2];
  EXPECT_EQ(code(common + "--junit " + (dir / "x.xml"), dir / "u.txt"), 64)
      << "--junit needs --baseline";
  EXPECT_FALSE(fs::exists(dir / "x.xml"));
}

// bench --shard K/N takes every Nth scene; twintrace merge joins the shards' --json files into
// the unsharded run's cases, in its order, each result marked with its shard (its machine in
// "shards"); the merged file serves as a --baseline. A case in two shards is refused.
TEST(BenchVerb, ShardsMergeIntoTheUnshardedCases) {
  tt::testing::TempDir dir("bench_shards");
  const std::string s = std::string(TT_SOURCE_DIR) + "/scenes/";
  const std::string common =
      "bench " + s + "scene1_config.xml " + s + "scene2_config.xml " + s +
      "scene3_config.xml --width 16 --height 12 --runs 2 --warmup 0 --backends "
      "thesis,embree --presets none,fast --no-flip --quiet ";
  ASSERT_EQ(code(common + "--json " + (dir / "all.json"), dir / "a.txt"), 0)
      << slurp(dir / "a.txt");
  ASSERT_EQ(code(common + "--shard 1/2 --json " + (dir / "s1.json"), dir / "1.txt"), 0)
      << slurp(dir / "1.txt");
  ASSERT_EQ(code(common + "--shard 2/2 --json " + (dir / "s2.json"), dir / "2.txt"), 0)
      << slurp(dir / "2.txt");
  EXPECT_EQ(
      code("merge " + (dir / "s2.json") + " " + (dir / "s1.json") + " --json " + (dir / "m.json"),
           dir / "m.txt"),
      0)
      << slurp(dir / "m.txt");
  const nlohmann::json all = nlohmann::json::parse(slurp(dir / "all.json"));
  const nlohmann::json m = nlohmann::json::parse(slurp(dir / "m.json"));
  const nlohmann::json s1 = nlohmann::json::parse(slurp(dir / "s1.json"));
  auto cases = [](const nlohmann::json& j) {
    std::vector<std::string> out;
    for (const auto& r : j.at("results"))
      out.push_back(fs::path(r.at("scene").get<std::string>()).filename().string() + " " +
                    r.at("backend").get<std::string>() + " " + r.at("preset").get<std::string>());
    return out;
  };
  EXPECT_EQ(cases(m), cases(all));
  EXPECT_EQ(cases(s1).size(), 8u);                   // scenes 1 and 3: 2 backends x 2 presets each
  EXPECT_EQ(m.at("results")[4].at("shard"), "2/2");  // scene 2
  ASSERT_EQ(m.at("shards").size(), 2u);
  EXPECT_EQ(m.at("shards")[0].at("context"), s1.at("context"));
  EXPECT_FALSE(m.contains("context"));
  EXPECT_EQ(
      code(common + "--baseline " + (dir / "m.json") + " --max-slowdown 1000000%", dir / "g.txt"),
      0)
      << slurp(dir / "g.txt");
  EXPECT_NE(slurp(dir / "g.txt").find("gate: 0 of 12 cases"), std::string::npos)
      << slurp(dir / "g.txt");
  nlohmann::json twice = s1;
  twice["shard"] = "2/2";
  std::ofstream(dir / "twice.json") << twice.dump();
  EXPECT_EQ(code("merge " + (dir / "s1.json") + " " + (dir / "twice.json"), dir / "t.txt"), 4);
  EXPECT_NE(slurp(dir / "t.txt").find("in another shard too"), std::string::npos)
      << slurp(dir / "t.txt");
  EXPECT_EQ(code(common + "--shard 1/3 --scale 10", dir / "u.txt"), 64) << slurp(dir / "u.txt");
}

// The --scale child's line reads back as the point it printed; any other line is not a point.
TEST(BenchScale, ScalePointLineRoundTrips) {
  bench::ScalePoint p;
  p.n = 1000, p.backend = "embree", p.medianMs = 1.25, p.minMs = 1.0, p.maxMs = 2.5;
  p.buildMs = 0.5, p.peakRssMb = 120.125, p.startRssMb = 80.5;
  const auto q = bench::parseScalePointLine(bench::scalePointLine(p));
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->n, 1000);
  EXPECT_EQ(q->backend, "embree");
  EXPECT_DOUBLE_EQ(q->medianMs, 1.25);
  EXPECT_DOUBLE_EQ(q->maxMs, 2.5);
  EXPECT_DOUBLE_EQ(q->peakRssMb, 120.125);
  EXPECT_DOUBLE_EQ(q->startRssMb, 80.5);
  EXPECT_FALSE(bench::parseScalePointLine("SCALEPOINT 10 thesis").has_value());
  EXPECT_FALSE(bench::parseScalePointLine("warning: something").has_value());
}
