// The command line (CLI11): --opt=value, registry ranges and choices, generated help that names
// every backend, --version, and every exit code of the table in `twintrace --help`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "backends/table.h"
#include "support.h"

namespace {

const std::string kScenes = std::string(TT_SOURCE_DIR) + "/scenes/";
using tt::testing::CmdResult;
using tt::testing::TempDir;

CmdResult run(const std::string& args) { return tt::testing::runTwintrace(args); }
bool has(const CmdResult& r, const std::string& text) { return r.out.find(text) != std::string::npos; }

// A scene whose lit colour overflows float: NaN/Inf pixels (render exits 3, writes them black).
std::string infScene(const TempDir& d) {
  const std::string path = d / "inf.xml";
  std::ofstream(path) << "<scene><camera><eye x='0' y='0' z='-5'/><target x='0' y='0' z='0'/></camera>"
                         "<material name='hot'><diffuse r='3e38' g='3e38' b='3e38'/></material>"
                         "<light><position x='0' y='0' z='-5'/><diffuse r='3e38' g='3e38' b='3e38'/></light>"
                         "<sphere><position x='0' y='0' z='0'/><radius value='1'/><material name='hot'/></sphere>"
                         "</scene>\n";
  return path;
}

}  // namespace

TEST(Cli, EqualsFormIsAccepted) {
  TempDir d("cli");
  const CmdResult r = run("render " + kScenes + "scene2.xml --width=40 --height=30 --backend=embree -o " + (d / "a.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "40x30, backend embree")) << r.out;
}

TEST(Cli, RegistryRangesAndChoicesAreChecked) {
  TempDir d("cli");
  const std::string scene = kScenes + "scene2.xml -o " + (d / "x.png");
  for (const char* bad : {"--width 0", "--width=16385", "--height abc", "--threads -1", "--backend optix",
                          "--repeat 0", "--set nokey", "--frobnicate"}) {
    const CmdResult r = run("render " + scene + " " + bad);
    EXPECT_EQ(r.code, 64) << bad << ": " << r.out;
  }
  EXPECT_TRUE(has(run("render " + scene + " --width 0"), "'resolution.width' must be an integer in [1, 16384]"));
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

TEST(Cli, HelpIsGeneratedFromTheRegistryAndNamesEveryBackend) {
  for (const char* verb : {"render", "bench", "regress"}) {
    const CmdResult r = run(std::string(verb) + " --help");
    ASSERT_EQ(r.code, 0) << verb;
    EXPECT_TRUE(has(r, "--threads int [0, 65536]")) << verb << r.out;
    for (const std::string& b : tt::backendNames()) EXPECT_TRUE(has(r, b)) << verb << ": " << b;
  }
  const CmdResult render = run("render --help");
  EXPECT_TRUE(has(render, "--width int [1, 16384]")) << render.out;
  EXPECT_TRUE(has(render, "image width in pixels (resolution.width, default 320)")) << render.out;
  for (const char* verb : {"diff", "stress"}) EXPECT_EQ(run(std::string(verb) + " --help").code, 0) << verb;
}

TEST(Cli, TopLevelHelpListsVerbsAndTheExitCodeTable) {
  const CmdResult r = run("--help");
  ASSERT_EQ(r.code, 0);
  for (const char* verb : {"render", "diff", "stress", "regress", "bench"}) EXPECT_TRUE(has(r, verb)) << verb;
  for (const char* code : {"   0  ok", "   1  check failed", "   2  diff", "   3  diff", "   4  unreadable",
                           "   5  bench --baseline", "  64  usage", "  70  internal error"})
    EXPECT_TRUE(has(r, code)) << code << "\n" << r.out;
  EXPECT_EQ(run("").code, 64);
  const CmdResult unknown = run("frobnicate");
  EXPECT_EQ(unknown.code, 64);
  EXPECT_TRUE(has(unknown, "unknown verb 'frobnicate'")) << unknown.out;
}

TEST(Cli, VersionNamesVersionCommitBuildAndIsa) {
  const CmdResult r = run("--version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "twintrace 0.")) << r.out;
  EXPECT_TRUE(has(r, "\ncommit ")) << r.out;
  EXPECT_TRUE(has(r, "\nbuild ")) << r.out;
  EXPECT_TRUE(has(r, "\nisa native (-march=") || has(r, "\nisa portable (-march=") ||
              has(r, "\nisa dispatch "))  // the dispatch build: the path the launcher chose
      << r.out;
}

// One check per code of the table (1 and 2 of diff and regress are also in test_app and
// test_regress; 5 is in test_bench's gate tests).
TEST(Cli, EveryExitCodeOfTheTable) {
  TempDir d("cli");
  const std::string a = d / "a.png", b = d / "b.png", small = d / "s.png";
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 32 --height 24 -o " + a).code, 0);
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 32 --height 24 --set shadow.use=0 -o " + b).code, 0);
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 16 --height 12 -o " + small).code, 0);
  EXPECT_EQ(run("diff " + a + " " + a).code, 0);
  EXPECT_EQ(run("diff " + a + " " + b + " --fail 1").code, 1);
  EXPECT_EQ(run("diff " + a + " " + b).code, 2);
  EXPECT_EQ(run("diff " + a + " " + small).code, 3);
  EXPECT_EQ(run("render " + infScene(d) + " --width 8 --height 8 -o " + (d / "inf.png")).code, 3);
  EXPECT_EQ(run("diff " + a + " " + (d / "missing.png")).code, 4);
  EXPECT_EQ(run("render " + kScenes + "missing.xml -o " + (d / "m.png")).code, 4);
  EXPECT_EQ(run("regress --manifest " + (d / "missing.txt")).code, 4);
  EXPECT_EQ(run("render " + kScenes + "scene2.xml --width=0 -o " + (d / "u.png")).code, 64);
  EXPECT_EQ(run("render " + kScenes + "scene2.xml -o " + (d / "nodir/x.png")).code, 4);  // unwritable
  // 70 (an internal error) has no trigger from the command line: it is what a bug would give.
}

// --set repeats (bench --scale passes --width/--height to its children as --set too): each one
// applies, in either form (--set K=V, --set=K=V), so two sets give the image of both switches and
// not of either alone, on scenes 2 and 3.
TEST(Cli, RepeatedSetAppliesEveryAssignment) {
  TempDir d("cli");
  for (const char* scene : {"scene2.xml --width 40 --height 30 ", "scene3.xml --width 32 --height 24 "}) {
    const std::string both = d / "both.png", one = d / "one.png", other = d / "other.png";
    const std::string base = "render " + kScenes + scene;
    ASSERT_EQ(run(base + "--set shadow.use=0 --set reflection.depth=0 -o " + both).code, 0);
    ASSERT_EQ(run(base + "--set shadow.use=0 -o " + one).code, 0);
    ASSERT_EQ(run(base + "--set=reflection.depth=0 -o " + other).code, 0);
    EXPECT_EQ(run("diff " + both + " " + one).code, 2) << scene;
    EXPECT_EQ(run("diff " + both + " " + other).code, 2) << scene;
  }
  const CmdResult r =
      run("bench --scale-point 200 --backends thesis --runs 1 --warmup 0 --width 16 "
          "--height 12 --set hierarchy.type=bvh --set shadow.use=0");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r, "SCALEPOINT 200 thesis ")) << r.out;
}

TEST(Cli, DiffWritesAFlipMapInMagmaAndPrintsTheMeanFlip) {
  TempDir d("cli");
  const std::string a = d / "a.png", b = d / "b.png", map = d / "map.png";
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 32 --height 24 -o " + a).code, 0);
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 32 --height 24 --set shadow.use=0 -o " + b).code, 0);
  const CmdResult r = run("diff " + a + " " + b + " --flip --map=flip -o " + map);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r, "mean FLIP 0.")) << r.out;
  EXPECT_TRUE(std::filesystem::exists(map));
  EXPECT_EQ(run("diff " + a + " " + b + " --map viridis -o " + map).code, 64);
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(Cli, RenderStatsJsonParses) {
  TempDir d("cli");
  const CmdResult r = tt::testing::runShell(std::string(TT_BINARY) + " render " + kScenes +
                                            "scene3_config.xml --width 64 --height 48 --stats --explain --json -o " +
                                            (d / "e.png") + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("width"), 64);
  EXPECT_EQ(j.at("stats").at("primary_rays"), 3072);
  EXPECT_EQ(j["stats"].at("unlit_objects"), 26);
  EXPECT_TRUE(j.at("explain").at("skipped").is_array());
}

TEST(Cli, RegressAndStressJsonParse) {
  TempDir d("cli");
  const std::string manifest = std::string(TT_SOURCE_DIR) + "/reference/manifest.txt";
  ASSERT_EQ(run("regress --quiet --manifest " + manifest + " --filter scene2 --json " + (d / "r.json")).code, 0);
  const nlohmann::json r = nlohmann::json::parse(slurp(d / "r.json"));
  EXPECT_EQ(r.at("cases"), 1);
  EXPECT_EQ(r.at("failed"), 0);
  ASSERT_EQ(r.at("outcomes").size(), 2u);  // thesis and embree
  EXPECT_EQ(r["outcomes"][0].at("status"), "PASS");
  EXPECT_EQ(r["outcomes"][0].at("comparison").at("pixels_over"), 0);

  const CmdResult s = run("stress --quiet --rays 2000 --regime unit --threads 2 --json " + (d / "s.json"));
  ASSERT_EQ(s.code, 0) << s.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "s.json"));
  ASSERT_EQ(j.at("regimes").size(), 1u);
  EXPECT_EQ(j["regimes"][0].at("name"), "unit");
  EXPECT_FALSE(j["regimes"][0].at("formulas").empty());
  EXPECT_TRUE(j.at("defaults").at("win").get<bool>());
}

TEST(Cli, ProgressWithAnEtaOnStderrUnlessQuiet) {
  TempDir d("cli");
  const std::string render = "render " + kScenes + "scene1.xml --width 16 --height 12 --repeat 3 -o " + (d / "r.png");
  EXPECT_TRUE(has(run(render), "[render]")) << run(render).out;
  EXPECT_TRUE(has(run(render), "s left")) << run(render).out;
  EXPECT_FALSE(has(run(render + " --quiet"), "[render]"));
  const std::string stress = "stress --rays 500 --regime unit --regime tiny --threads 2";
  EXPECT_TRUE(has(run(stress), "[stress] tiny")) << run(stress).out;
  EXPECT_FALSE(has(run(stress + " -q"), "[stress]"));
  const std::string regress = "regress --manifest " + std::string(TT_SOURCE_DIR) + "/reference/manifest.txt --filter scene2";
  EXPECT_TRUE(has(run(regress), "[regress] done")) << run(regress).out;
  EXPECT_FALSE(has(run(regress + " --quiet"), "[regress]"));
  const std::string autoPreset = "render " + kScenes + "scene2.xml --width 16 --height 12 --preset auto -o " + (d / "a.png");
  EXPECT_TRUE(has(run(autoPreset), "[preset auto]")) << run(autoPreset).out;
  EXPECT_FALSE(has(run(autoPreset + " --quiet"), "[preset auto]"));
}
