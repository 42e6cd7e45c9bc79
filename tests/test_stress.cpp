// Issue 5: the numerical stress study (small), stress scenes on every backend, hostile input
// from the command line, and output safety.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "backends/table.h"
#include "core/error.h"
#include "core/image.h"
#include "core/intersect.h"
#include "core/offset.h"
#include "render/pipeline.h"
#include "render/renderer.h"
#include "scene/config.h"
#include "scene/loader.h"
#include "scene/settings.h"
#include "studies/stress.h"
#include "support.h"
#include "util/strings.h"

namespace fs = std::filesystem;
using namespace tt;

namespace {

std::string scenePath(const std::string& name) { return std::string(TT_SOURCE_DIR) + "/scenes/" + name; }

using tt::testing::CmdResult;

CmdResult run(const std::string& args) { return tt::testing::runTwintrace(args); }

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tt_stress_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ---------------------------------------------------------------------------------------------
// The study

class StressStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    StressOptions o;
    o.raysPerRegime = 12000;
    report_ = new StressReport(runStressStudy(o));
  }
  static void TearDownTestSuite() { delete report_; }
  static StressReport* report_;
};
StressReport* StressStudy::report_ = nullptr;

TEST_F(StressStudy, CoversEveryRegimeAndFormula) {
  EXPECT_EQ(report_->regimes.size(), stressRegimes().size());
  for (const RegimeResult& r : report_->regimes) {
    const bool plane = r.name.rfind("plane-", 0) == 0;  // issue 12: offsets only, no sphere formula
    EXPECT_GE(r.formulas.size(), plane ? 0u : 2u) << r.name;
    EXPECT_EQ(r.offsets.size(), 4u) << r.name;
    if (plane) {
      EXPECT_GT(r.offsets[0].rays, 12000u) << r.name;
    }
    for (const FormulaResult& f : r.formulas) EXPECT_GE(f.rays, 12000u) << r.name;
  }
  EXPECT_GT(report_->primaryRays, 100000u);
  const std::string table = formatStressReport(*report_);
  EXPECT_NE(table.find("huge-floor"), std::string::npos);
  EXPECT_NE(table.find("plane-contact"), std::string::npos);
  EXPECT_NE(table.find("t err p99"), std::string::npos);
}

TEST_F(StressStudy, RobustFormulaHasNoMisclassificationAndNaiveDoes) {
  const FormulaResult robust = formulaTotal(*report_, "robust");
  const FormulaResult naive = formulaTotal(*report_, "naive");
  EXPECT_EQ(robust.misclassified(), 0u);
  EXPECT_GT(naive.misclassified(), robust.misclassified() + 1000);
  for (const RegimeResult& r : report_->regimes)
    for (const FormulaResult& f : r.formulas)
      if (f.formula == "robust" && r.name != "huge-floor" && r.name != "inside") {
        EXPECT_LT(f.tErrP99, 1e-6) << r.name;  // a few float ulps
      }
}

TEST_F(StressStudy, PbrtOffsetHasNoPlaneAcne) {
  for (const RegimeResult& r : report_->regimes) {
    if (r.name.rfind("plane-", 0) != 0) continue;
    for (const OffsetResult& o : r.offsets) {
      if (o.method == "pbrt") {
        EXPECT_EQ(o.selfHits + o.lost, 0u) << r.name;
      }
    }
  }
}

TEST_F(StressStudy, DefaultsAreTheWinners) {
  const Config defaults;
  EXPECT_EQ(winningFormula(*report_), defaults.str("intersect.method"));
  EXPECT_EQ(winningOffset(*report_), defaults.str("offset.method"));
  const OffsetResult def = offsetTotal(*report_, defaults.str("offset.method"));
  EXPECT_EQ(def.selfHits, 0u);
  EXPECT_LT(double(def.lost), 1e-3 * double(def.rays));
  EXPECT_GT(offsetTotal(*report_, "none").selfHits, def.rays / 10);
  EXPECT_GT(offsetTotal(*report_, "ulp").selfHits, 0u);  // the huge floor
}

TEST(Stress, SameSeedSameTable) {
  StressOptions o;
  o.raysPerRegime = 2000;
  o.regimes = {"tiny", "inside"};
  const StressReport a = runStressStudy(o), b = runStressStudy(o);
  ASSERT_EQ(a.regimes.size(), 2u);
  for (size_t i = 0; i < 2; ++i)
    for (size_t k = 0; k < a.regimes[i].formulas.size(); ++k) {
      EXPECT_EQ(a.regimes[i].formulas[k].misclassified(), b.regimes[i].formulas[k].misclassified());
      EXPECT_EQ(a.regimes[i].formulas[k].tErrMax, b.regimes[i].formulas[k].tErrMax);
    }
  o.regimes = {"nope"};
  EXPECT_THROW(runStressStudy(o), std::invalid_argument);
}

TEST(Stress, ErrorBoundOffsetLeavesTheErrorBox) {
  // A point on a sphere of radius 1e6 centred 1e6 below: the bound grows with |c|, not |p|.
  const vec3 c(0.0f, -1e6f, 0.0f), p(3.0f, 0.0f, 4.0f), n(0.0f, 1.0f, 0.0f);
  const vec3 o = offsetHitOrigin(OffsetMethod::ErrorBound, p, n, 0.0f, c, 1e6f);
  EXPECT_GT(o.y, 0.06f);  // more than ulp(1e6) = 0.0625 above
  EXPECT_LT(o.y, 2.0f);
  EXPECT_EQ(intersectSphere(o, n, c, 1e6f, 0.0f, kInf), kInf);
  // A bound in one axis moves the origin in that axis only, past the rounded sum.
  const vec3 q = offsetRayOriginErrorBound(vec3(1.0f), vec3(1e-7f, 0.0f, 0.0f), vec3(1.0f, 0.0f, 0.0f));
  EXPECT_GT(q.x, 1.0f + 1e-7f);
  EXPECT_EQ(q.y, 1.0f);
}

TEST(Stress, VerbPrintsTablesAndExitsZeroOnDefaults) {
  const CmdResult r = run("stress --rays 3000 --threads 2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the defaults win"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Shadow acne"), std::string::npos);
  EXPECT_NE(r.out.find("stress_floor     thesis"), std::string::npos) << r.out;  // vs the reference
  EXPECT_EQ(run("stress --regime nope").code, 64);
  EXPECT_EQ(run("stress --rays 0").code, 64);
  EXPECT_EQ(run("stress --help").code, 0);
}

// ---------------------------------------------------------------------------------------------
// Stress scenes, every backend

const char* const kStressScenes[] = {"stress_far.xml", "stress_floor.xml", "stress_inside.xml",
                                     "stress_grazing.xml", "stress_touching.xml"};

class StressScene : public ::testing::TestWithParam<const char*> {};

TEST_P(StressScene, FiniteNoAcneBackendsAgree) {
  const Scene scene = loadScene(scenePath(GetParam()));
  Config config;
  config.set("resolution.width", "160");
  config.set("resolution.height", "120");
  config.set("reflection.depth", "3");
  Image first;
  std::string firstName;
  for (const std::string& name : floatBackendNames()) {  // the reference: test_reference.cpp
    config.set("backend.name", name);
    const Pipeline pipeline(scene, config);
    RenderStats st;
    const Image img = pipeline.render(&st);
    EXPECT_EQ(st.nonFinite, 0u) << name;
    for (const Color& c : img.pixels())
      ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b)) << name;
    const SelfHitStats sh = countSelfHits(pipeline.scene(), pipeline.backend(), pipeline.settings());
    EXPECT_GT(sh.primaryHits, 1000u) << name;
    EXPECT_GT(sh.shadowRays + sh.reflectionRays, 1000u) << name;
    EXPECT_EQ(sh.selfHits, 0u) << name << ": default offset " << config.str("offset.method");
    if (firstName.empty()) {
      first = img;
      firstName = name;
      continue;
    }
    size_t differ = 0;
    double maxDiff = 0.0;
    for (size_t i = 0; i < img.pixels().size(); ++i)
      for (int ch = 0; ch < 3; ++ch) {
        const double d = std::fabs(double(img.pixels()[i][ch]) - double(first.pixels()[i][ch]));
        maxDiff = std::max(maxDiff, d);
        differ += d > 1.0 / 255.0;
      }
    // The huge floor's surface is known to float only to ulp(1e6) = 0.06, and Embree's own
    // sphere formula (embree-native) rounds it differently: shadow edges on it move a little.
    const bool floor = std::string(GetParam()) == "stress_floor.xml";
    EXPECT_LE(differ, img.pixels().size() / (floor ? 20 : 1000))
        << name << " vs " << firstName << ", max " << maxDiff;
  }
}

// Without an offset the same scenes do show acne: the check above can see it.
TEST_P(StressScene, NoOffsetShowsAcne) {
  const Scene scene = loadScene(scenePath(GetParam()));
  Config config;
  config.set("resolution.width", "80");
  config.set("resolution.height", "60");
  config.set("offset.method", "none");
  const RenderOptions settings = config.options().render;
  const auto backend = makeBackend(backendNames().front(), scene, config);
  EXPECT_GT(countSelfHits(scene, *backend, settings).selfHits, 0u);
}

INSTANTIATE_TEST_SUITE_P(Scenes, StressScene, ::testing::ValuesIn(kStressScenes));

// ---------------------------------------------------------------------------------------------
// Hostile input: each is a clear error naming its limit, fast, never an OOM kill

TEST(Hostile, TenMillionSpheresIsRejectedByCount) {
  const fs::path d = tempDir("spheres");
  const fs::path f = d / "huge.xml";
  {
    std::ofstream out(f);
    out << "<scene><camera><eye x=\"0\" y=\"0\" z=\"-5\"/><target x=\"0\" y=\"0\" z=\"0\"/></camera>\n";
    const std::string block = [] {
      std::string b;
      for (int i = 0; i < 1000; ++i) b += "<sphere/>";
      return b;
    }();
    for (int i = 0; i < 10000; ++i) out << block;  // 10^7 tags, 90 MB
    out << "</scene>\n";
  }
  const CmdResult r = run("render " + f.string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("too many spheres (the limit is 2000000)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("huge.xml:2: <sphere>"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "o.png"));
  fs::remove_all(d);
}

TEST(Hostile, OversizedFileIsRejectedBeforeReading) {
  const fs::path d = tempDir("bigfile");
  const fs::path f = d / "big.xml";
  { std::ofstream out(f); }
  fs::resize_file(f, (512ull << 20) + 1);  // sparse: no disk used
  const CmdResult r = run("render " + f.string() + " -o " + (d / "o.png").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("file too large"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the limit is 512 MiB"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(Hostile, HugeResolutionAndDepthFromTheCommandLine) {
  const std::string scene = scenePath("stress_touching.xml");
  const fs::path d = tempDir("limits");
  const std::string out = " -o " + (d / "o.png").string();
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"--width 100000 --height 100000", "[1, 16384]"},
      {"--set resolution.width=100000", "[1, 16384]"},
      {"--set resolution.height=4294967396", "[1, 16384]"},  // would wrap to 100 as an int
      {"--set reflection.depth=1000000", "[0, 64]"},
      {"--set reflection.depth=-1", "[0, 64]"},
      {"--set threads.value=1e12", "[0, 65536]"},
      {"--set offset.method=magic", "offset.method"},
      {"--set resolution.width=nan", "needs a number"},
  };
  for (const Case& c : cases) {
    const CmdResult r = run("render " + scene + " " + c.args + out);
    // --width is checked by the command line (CLI11, the registry's range): a usage error, 64;
    // a --set value by Config::set, as in a config file: invalid input, 4.
    EXPECT_EQ(r.code, c.args.rfind("--set", 0) == 0 ? 4 : 64) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << ": " << r.out;
  }
  // The same limits in a config file.
  const fs::path cfg = d / "cfg.xml";
  {
    std::ofstream o(cfg);
    o << "<rayman><system><scene name=\"" << scene << "\"/></system>"
      << "<raytracer><reflection depth=\"1000000\"/></raytracer></rayman>\n";
  }
  const CmdResult r = run("render " + cfg.string() + out);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("[0, 64]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cfg.xml:1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "o.png"));
  fs::remove_all(d);
}

TEST(Hostile, FuzzRegressionCorpusLoadsOrFailsCleanly) {
  // Every input the fuzzer ever crashed on, plus the seeds: an InputError or a scene, nothing else.
  const fs::path dir = fs::path(TT_SOURCE_DIR) / "tests/fuzz/corpus";
  ASSERT_TRUE(fs::is_directory(dir));
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    auto quiet = [](const std::string&) {};
    try {
      parseScene(xml, e.path().filename().string(), quiet);
    } catch (const InputError&) {
    }
    try {
      Config c;
      parseConfig(xml, e.path().filename().string(), c, quiet);
    } catch (const InputError&) {
    }
    ++n;
  }
  EXPECT_GE(n, 20u);
}

TEST(Hostile, ConfigSetFuzzCorpusLoadsOrFailsCleanly) {
  // tests/fuzz/fuzz_config_set's seeds and findings, read as the harness reads them: a document,
  // then after a "%%" line one --set assignment a line. Each step loads or throws InputError, and
  // what the config holds afterwards is still a value of every setting.
  const fs::path dir = fs::path(TT_SOURCE_DIR) / "tests/fuzz/corpus_config_set";
  ASSERT_TRUE(fs::is_directory(dir));
  size_t n = 0, assigned = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string input = ss.str();
    const size_t sep = input.find("\n%%\n");
    const std::string doc = input.substr(0, sep);
    auto quiet = [](const std::string&) {};
    Config c;
    try {
      parseConfig(doc, e.path().filename().string(), c, quiet);
    } catch (const InputError&) {
      c = Config();
    }
    if (sep != std::string::npos) {
      for (const std::string& line : util::split(input.substr(sep + 4), '\n')) {
        try {
          assigned += c.assign(line) ? 1 : 0;
        } catch (const InputError&) {
        }
      }
    }
    for (const Setting& s : settingsRegistry())
      EXPECT_NO_THROW(checkSetting(s.key, c.str(s.key), "check")) << e.path() << " " << s.key;
    EXPECT_NO_THROW(findBackend(c.options().backend)) << e.path();
    ++n;
  }
  EXPECT_GE(n, 10u);
  EXPECT_GE(assigned, 10u);  // the seeds do reach the --set lines
}

// ---------------------------------------------------------------------------------------------
// Output safety

Image smallImage() {
  Image img(4, 3);
  img.at(1, 1) = Color(0.5f, 0.25f, 1.0f);
  return img;
}

bool noTempFiles(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return false;
  return true;
}

TEST(Output, UnwritablePathIsAClearError) {
  // Root ignores permission bits: use paths no one can create files in.
  const fs::path d = tempDir("unwritable");
  const fs::path file = d / "plain";
  { std::ofstream(file) << "x"; }
  const std::string paths[] = {"/proc/tt_no_such.png", (file / "under_a_file.png").string(),
                               (d / "missing_dir" / "o.png").string()};
  for (const std::string& path : paths) {
    try {
      writeImage(smallImage(), path);
      ADD_FAILURE() << path << " was written";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(noTempFiles(d));
  const CmdResult r = run("render " + scenePath("stress_touching.xml") + " --width 8 --height 8 -o /proc/tt.png");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("/proc/tt.png"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(Output, UnknownExtensionWritesNothing) {
  const fs::path d = tempDir("ext");
  for (const char* name : {"o.jpgx", "o", "o.PNG.bak"}) {
    EXPECT_THROW(writeImage(smallImage(), (d / name).string()), std::runtime_error) << name;
    EXPECT_FALSE(fs::exists(d / name));
  }
  const CmdResult r = run("render " + scenePath("stress_touching.xml") + " --width 8 --height 8 -o " +
                    (d / "o.bmpx").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("unknown image extension"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(Output, ExistingFileReplacedOnlyOnSuccess) {
  const fs::path d = tempDir("replace");
  const fs::path out = d / "o.png";
  { std::ofstream(out) << "old contents"; }
  // A failing render (bad setting) leaves the old file as it was.
  CmdResult r = run("render " + scenePath("stress_touching.xml") + " --set reflection.depth=99 -o " + out.string());
  EXPECT_EQ(r.code, 4);
  {
    std::ifstream in(out);
    std::string s;
    std::getline(in, s);
    EXPECT_EQ(s, "old contents");
  }
  // A successful one replaces it with a readable image.
  r = run("render " + scenePath("stress_touching.xml") + " --width 16 --height 12 -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  const Image img = readImage(out.string());
  EXPECT_EQ(img.width(), 16);
  EXPECT_EQ(img.height(), 12);
  EXPECT_TRUE(noTempFiles(d));
  // Writing over a directory fails and leaves the directory.
  fs::create_directories(d / "dir.png");
  EXPECT_THROW(writeImage(smallImage(), (d / "dir.png").string()), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(d / "dir.png"));
  EXPECT_TRUE(noTempFiles(d));
  fs::remove_all(d);
}

TEST(Output, FullDiskLeavesNoPartialFile) {
  // A disk that fills up mid-write, made with a file-size limit (ulimit -f, in KiB) and SIGXFSZ
  // ignored, so the write fails with EFBIG as on a full disk: the render must fail, say which
  // file, and leave neither the output nor its temporary file.
  const fs::path d = tempDir("full");
  const std::string out = (d / "o.exr").string();
  const CmdResult r = tt::testing::runShell("bash -c \"trap '' XFSZ; ulimit -f 16; exec " +
                                            std::string(TT_BINARY) + " render " + scenePath("scene2.xml") +
                                            " --width 256 --height 256 -o " + out + "\"");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("o.exr"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(d)) << "a temporary file was left behind";
  fs::remove_all(d);
}

}  // namespace
