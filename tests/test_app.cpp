// The command line as a user runs it: render, diff and their exit codes and files.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support.h"

namespace fs = std::filesystem;

namespace {

const std::string kBin = TT_BINARY;
const std::string kScenes = std::string(TT_SOURCE_DIR) + "/scenes/";

using Result = tt::testing::CmdResult;
using tt::testing::TempDir;

Result run(const std::string& args) {
  return tt::testing::runTwintrace(args);
}

}  // namespace

TEST(App, HelpNamesEveryVerb) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("render"), std::string::npos);
  EXPECT_NE(r.out.find("diff"), std::string::npos);
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("diff --help").code, 0);
  EXPECT_NE(run("frobnicate").code, 0);
}

TEST(App, RenderWritesPngAndExrAndDiffOfSameImageIsZero) {
  TempDir d("app");
  const std::string png = d / "a.png", exr = d / "a.exr";
  ASSERT_EQ(run("render " + kScenes + "scene2.xml --width 64 --height 48 -o " + png).code, 0);
  ASSERT_EQ(run("render " + kScenes + "scene2.xml --width 64 --height 48 -o " + exr).code, 0);
  EXPECT_TRUE(fs::exists(png));
  EXPECT_TRUE(fs::exists(exr));
  const Result same = run("diff " + png + " " + png + " -o " + (d / "diff.png"));
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find("PASS"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "diff.png"));
}

TEST(App, DiffExitCodesFollowIdiff) {
  TempDir d("app");
  const std::string a = d / "a.png", b = d / "b.png";
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 64 --height 48 -o " + a).code, 0);
  ASSERT_EQ(
      run("render " + kScenes + "scene3.xml --width 64 --height 48 --set shadow.use=0 -o " + b)
          .code,
      0);
  EXPECT_EQ(run("diff " + a + " " + b).code, 2);                            // fails
  EXPECT_EQ(run("diff " + a + " " + b + " --fail 1 --warn 1e-6").code, 1);  // only warns
  EXPECT_EQ(run("diff " + a + " " + b + " --fail 1 --warn 1").code, 0);     // passes
  const std::string small = d / "s.png";
  ASSERT_EQ(run("render " + kScenes + "scene3.xml --width 32 --height 24 -o " + small).code, 0);
  EXPECT_EQ(run("diff " + a + " " + small).code, 3);                // sizes differ
  EXPECT_EQ(run("diff " + a + " " + (d / "missing.png")).code, 4);  // unreadable
}

TEST(App, FailedRenderLeavesNoFile) {
  TempDir d("app");
  EXPECT_NE(run("render " + kScenes + "scene2.xml -o " + (d / "nodir/x.png")).code, 0);
  EXPECT_NE(run("render " + kScenes + "scene2.xml -o " + (d / "x.bmpx")).code, 0);
  EXPECT_NE(run("render " + kScenes + "missing.xml -o " + (d / "y.png")).code, 0);
  EXPECT_NE(run("render " + kScenes + "scene2.xml --set shadow.bogus=1 -o " + (d / "z.png")).code,
            0);
  EXPECT_TRUE(fs::is_empty(d.path()));
}

TEST(App, ExistingFileIsReplacedOnlyOnSuccess) {
  TempDir d("app");
  const std::string out = d / "keep.png";
  { std::ofstream(out) << "old"; }
  EXPECT_NE(run("render " + kScenes + "missing.xml -o " + out).code, 0);
  std::ifstream in(out);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "old");
}

TEST(App, ConfigFileRendersItsScene) {
  TempDir d("app");
  const Result r =
      run("render " + kScenes + "scene1_config.xml --backend embree -o " + (d / "c.png"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("320x240"), std::string::npos) << r.out;
}

TEST(App, AutoPresetPicksALosslessPresetAndKeepsTheImage) {
  TempDir d("app");
  const std::string base = d / "base.png", autoImg = d / "auto.png";
  const std::string common = kScenes + "scene3_config.xml --width 48 --height 36 ";
  ASSERT_EQ(run("render " + common + "-o " + base).code, 0);
  const Result r = run("render " + common + "--preset auto -o " + autoImg);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("auto: picked"), std::string::npos) << r.out;
  EXPECT_EQ(run("diff " + base + " " + autoImg).code, 0);
  EXPECT_NE(run("render " + common + "--preset nosuch -o " + (d / "x.png")).code, 0);
}

// Issue 23: from a folder with no project data in it (and no $TWINTRACE_DATA), wherever the
// build folder is, the presets come from the build's own source tree (util::findDataFile).
TEST(App, PresetsAreFoundFromAnyWorkingFolder) {
  TempDir d("app_elsewhere");
  const std::string in = "cd " + d.str() + " && env -u TWINTRACE_DATA " + kBin + " ";
  const Result fast = tt::testing::runShell(in + "render " + kScenes + "scene2.xml --width 32 --height 24 "
                                            "--preset fast -o fast.png");
  ASSERT_EQ(fast.code, 0) << fast.out;
  EXPECT_TRUE(fs::exists(d / "fast.png"));
  const Result presets = tt::testing::runShell(in + "bench --list-presets");
  EXPECT_EQ(presets.code, 0) << presets.out;
  EXPECT_NE(presets.out.find("fast"), std::string::npos) << presets.out;
}

TEST(App, ExplainAndStatsReportTheThesisCounts) {
  TempDir d("app");
  const Result r =
      run("render " + kScenes + "scene3_config.xml --width 64 --height 48 --explain --stats -o " +
          (d / "e.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("light loops for 26 of 122 objects"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("26 beyond every light"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rays: primary 3072 of 3072 pixels"), std::string::npos) << r.out;
}

// --repeat with an even count: the median is the mean of the two middle frames (it was the upper).
TEST(App, RepeatMedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  TempDir dir("repeat");
  const Result r = run("render " + kScenes + "scene1.xml --width 32 --height 24 --repeat 2 -o " +
                       (dir / "r.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  double median = 0, lo = 0, hi = 0;
  const size_t at = r.out.find(", ", r.out.find("backend thesis"));  // "thesis" or "thesis-bvh"
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(
      std::sscanf(r.out.c_str() + at, ", %lf ms (median of 2, min %lf, max %lf)",
                  &median, &lo, &hi),
      3)
      << r.out;
  EXPECT_NEAR(median, 0.5 * (lo + hi), 0.006);
}

// render --profile: the median frame split into its six parts, each present and non-negative,
// summing to the frame (+ writing the image); the rays traced one at a time (shadow caching turns
// the shadow batches off) are in the shadow part. Not a timing test: no part is bounded.
TEST(App, ProfileSplitsTheFrameIntoPartsThatSumToIt) {
  TempDir d("app_profile");
  for (const std::string preset : {"fast", "lossless"}) {
    const Result r =
        run("render " + kScenes +
            "scene3.xml --width 64 --height 48 --repeat 3 --profile --json -q --preset " + preset +
            " -o " + (d / "p.png"));
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("profile")) << r.out;
    const nlohmann::json& p = j["profile"];
    double sum = 0.0;
    for (const char* part :
         {"setup_ms", "primary_ms", "shadow_ms", "reflection_ms", "shading_ms", "output_ms"}) {
      ASSERT_TRUE(p.contains(part)) << part;
      EXPECT_GE(p[part].get<double>(), 0.0) << part;
      sum += p[part].get<double>();
    }
    const double total = p["total_ms"].get<double>();
    EXPECT_NEAR(sum, total, 1e-6 * total + 1e-9) << preset;
    // The render parts (all but output) lie within one of the timed frames.
    const double frame = total - p["output_ms"].get<double>();
    double longest = 0.0;
    for (const auto& ms : j["frames_ms"]) longest = std::max(longest, ms.get<double>());
    EXPECT_LE(frame, longest + 1e-6) << preset;
    EXPECT_GT(p["primary_ms"].get<double>(), 0.0) << preset;
    EXPECT_GT(p["shadow_ms"].get<double>(), 0.0) << preset;  // batched (fast) or single (lossless)
    EXPECT_GT(p["reflection_ms"].get<double>(), 0.0) << preset;
    EXPECT_GT(p["shading_ms"].get<double>(), 0.0) << preset;
  }
  const Result text =
      run("render " + kScenes + "scene1.xml --width 32 --height 24 --profile -o " + (d / "t.png"));
  ASSERT_EQ(text.code, 0) << text.out;
  for (const char* part :
       {"profile: frame ", "setup ", "primary ", "shadow ", "reflection ", "shading ", "output "})
    EXPECT_NE(text.out.find(part), std::string::npos) << part << "\n" << text.out;
}

#ifdef TT_DISPATCH_ISAS
// A dispatch build (TWINTRACE_DISPATCH): every ISA path this CPU runs, forced with
// TWINTRACE_ISA, renders bit for bit the image of the default path (EXR: every float bit), on
// every backend and with the lossless switches on; a path the CPU cannot run, or one the build
// does not have, is refused with a usage error; --version names the path.
#include <cstring>

#include "core/image.h"

namespace {

bool cpuRuns(const std::string& isa) {
  __builtin_cpu_init();
  if (isa == "sse2") return true;  // the x86-64 baseline
  if (isa == "sse4.2") return __builtin_cpu_supports("x86-64-v2");
  if (isa == "avx2") return __builtin_cpu_supports("x86-64-v3");
  if (isa == "avx512") return __builtin_cpu_supports("x86-64-v4");
  ADD_FAILURE() << "unknown path " << isa;
  return false;
}

Result runIsa(const std::string& isa, const std::string& args) {
  return tt::testing::runShell("TWINTRACE_ISA=" + isa + " " + kBin + " " + args);
}

bool sameBits(const tt::Image& a, const tt::Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         !std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(tt::Color));
}

}  // namespace

TEST(Dispatch, EveryIsaPathRendersTheDefaultPathsImage) {
  TempDir d("dispatch");
  std::vector<std::string> paths;
  for (std::string list = TT_DISPATCH_ISAS; !list.empty();) {
    const size_t comma = list.find(',');
    paths.push_back(list.substr(0, comma));
    list = comma == std::string::npos ? "" : list.substr(comma + 1);
  }
  ASSERT_EQ(paths.size(), 4u);
  // The default is the best path the CPU runs.
  std::string best;
  for (const std::string& p : paths)
    if (cpuRuns(p)) best = p;
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("isa dispatch " + best + " "), std::string::npos) << v.out;

  const std::string cases[] = {
      "scene1.xml --width 96 --height 72",
      "scene2_config.xml --width 96 --height 72 --preset lossless",
      "scene3.xml --width 96 --height 72 --preset fast",
      "scene1.xml --width 96 --height 72 --preset binned",
      "scene3.xml --width 64 --height 48 --backend embree",
      "scene3.xml --width 64 --height 48 --backend embree-native",
      "scene1.xml --width 48 --height 36 --backend reference",
  };
  int rendered = 0;
  for (size_t c = 0; c < std::size(cases); ++c) {
    const std::string ref = d / ("ref" + std::to_string(c) + ".exr");
    const Result r = run("render " + kScenes + cases[c] + " -o " + ref);
    ASSERT_EQ(r.code, 0) << cases[c] << "\n" << r.out;
    for (const std::string& p : paths) {
      const std::string out = d / (p + std::to_string(c) + ".exr");
      const Result f = runIsa(p, "render " + kScenes + cases[c] + " -o " + out);
      if (!cpuRuns(p)) {
        EXPECT_EQ(f.code, 64) << p << ": " << f.out;
        EXPECT_NE(f.out.find("does not run"), std::string::npos) << f.out;
        continue;
      }
      ASSERT_EQ(f.code, 0) << p << " " << cases[c] << "\n" << f.out;
      EXPECT_TRUE(sameBits(tt::readImage(out), tt::readImage(ref))) << p << ": " << cases[c];
      ++rendered;
    }
  }
  EXPECT_GE(rendered, int(std::size(cases)));  // at least the lowest path ran every case
  for (const std::string& p : paths) {
    if (!cpuRuns(p)) continue;
    EXPECT_NE(runIsa(p, "--version").out.find("isa dispatch " + p + " "), std::string::npos) << p;
  }
  const Result bad = runIsa("mmx", "--version");
  EXPECT_EQ(bad.code, 64);
  EXPECT_NE(bad.out.find("not a path of this build"), std::string::npos) << bad.out;
}
#endif

// Memory exhaustion is input the machine cannot take, named with the sizes (exit 4, no file),
// never "std::bad_alloc" (exit 70). Under ulimit -v: a 200k-sphere file is refused before it is
// parsed (its estimate exceeds the headroom); 1e6 generated spheres before the build.
TEST(App, OutOfMemoryIsNamedWithTheSizes) {
  TempDir d("app_oom");
  const std::string scene = d / "r200k.xml";
  ASSERT_EQ(tt::testing::runShell("python3 " + std::string(TT_SOURCE_DIR) + "/tools/make_random_scene.py 200000 " + scene).code, 0);
  const tt::testing::CmdResult load = tt::testing::runShell("ulimit -v 300000; " + std::string(TT_BINARY) + " render " + scene + " -o " +
                                  (d / "x.png"));
  EXPECT_EQ(load.code, 4) << load.out;
  const size_t said = load.out.find("out of memory loading ");
  EXPECT_NE(said, std::string::npos) << load.out;
  EXPECT_NE(load.out.find(" MB of XML (about ", said), std::string::npos) << load.out;
  EXPECT_FALSE(fs::exists(d / "x.png"));
  const tt::testing::CmdResult build = tt::testing::runShell("ulimit -v 420000; " + std::string(TT_BINARY) +
                                   " bench --scale-point 1000000 --backends thesis --set hierarchy.type=bvh --runs 1 "
                                   "--warmup 0");
  EXPECT_EQ(build.code, 4) << build.out;
  EXPECT_NE(build.out.find("out of memory building thesis for 1000000 spheres (about"), std::string::npos)
      << build.out;
}

// A disk that fills while the image is written: a clear error naming the file, exit 4, and no
// file, whole or half, left behind (a 16 KB tmpfs; skipped where mounting one is not allowed).
TEST(App, AFullDiskIsNamedAndLeavesNoFile) {
  TempDir d("app_full");
  const std::string tiny = d / "tiny";
  fs::create_directories(tiny);
  // Root (as on the developers' and CI's machines) must be able to mount it: only others skip.
  const bool mounted = tt::testing::runShell("mount -t tmpfs -o size=16k tmpfs " + tiny).code == 0;
  if (!mounted && geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  ASSERT_TRUE(mounted) << "root could not mount a tmpfs at " << tiny;
  for (const char* ext : {"png", "exr"}) {
    const std::string out = tiny + "/x." + ext;
    const tt::testing::CmdResult r = run("render " + kScenes + "scene3.xml --width 640 --height 480 -o " + out);
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find(out + ": cannot write the image"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::is_empty(tiny)) << ext;
  }
  tt::testing::runShell("umount " + tiny);
}

namespace {

// Starts `twintrace ARGS` in the background (stdout to OUT, stderr to ERR), waits until its
// stderr shows `ready` (a progress line: work is under way), sends `signal`, and returns its
// exit code. Polls; nothing here depends on how fast the machine is.
int interruptAfter(const std::string& args, const std::string& ready, const char* signal, const std::string& out,
                   const std::string& err) {
  const std::string script = err + ".sh";
  std::ofstream(script) << TT_BINARY << " " << args << " >" << out << " 2>" << err << " & pid=$!\n"
                        << "until grep -q '" << ready << "' " << err << " || ! kill -0 $pid 2>/dev/null; do sleep 0.05; done\n"
                        << "kill -" << signal << " $pid\nwait $pid\necho rc=$?\n";
  const tt::testing::CmdResult r = tt::testing::runShell("bash " + script);
  const size_t at = r.out.rfind("rc=");
  return at == std::string::npos ? -1 : std::stoi(r.out.substr(at + 3));
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

}  // namespace

// Ctrl-C in the middle of a bench: it stops, writes its JSON marked partial, says so, exits 130,
// and leaves no temporary file beside the JSON.
TEST(App, SigintStopsABenchWhichWritesWhatItMeasured) {
  TempDir d("app_sigint");
  const std::string json = d / "b.json";
  const int rc = interruptAfter("bench " + kScenes + "scene1.xml " + kScenes + "scene2.xml --presets none,fast "
                                "--runs 10000 --warmup 0 --no-flip --width 32 --height 24 --json " + json,
                                "\\[bench\\]", "INT", d / "out.txt", d / "err.txt");
  EXPECT_EQ(rc, 130);
  const nlohmann::json j = readJson(json);
  ASSERT_FALSE(j.is_discarded()) << "no JSON written";
  EXPECT_TRUE(j["partial"].is_string()) << j.dump();
  EXPECT_NE(j["partial"].get<std::string>().find("SIGINT"), std::string::npos);
  std::ifstream out(d / "out.txt");
  const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("PARTIAL RUN: SIGINT stopped it"), std::string::npos) << text;
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(d.path()))
    files += e.path().extension() != ".txt" && e.path().extension() != ".sh";
  EXPECT_EQ(files, 1u) << "only b.json beside the logs";
}

// kill (SIGTERM) during a stress study: the regimes finished before it are kept in the JSON,
// marked partial, and the exit code is 143.
TEST(App, SigtermStopsAStressStudyWhichKeepsTheRegimesItFinished) {
  TempDir d("app_sigterm");
  const std::string json = d / "s.json";
  const int rc = interruptAfter("stress --rays 400000 --no-scenes --json " + json,
                                "regime 1/", "TERM", d / "out.txt", d / "err.txt");
  EXPECT_EQ(rc, 143);
  const nlohmann::json j = readJson(json);
  ASSERT_FALSE(j.is_discarded()) << "no JSON written";
  EXPECT_TRUE(j["partial"].is_string()) << j.dump().substr(0, 300);
  EXPECT_GE(j["regimes"].size(), 1u);
  EXPECT_LT(j["regimes"].size(), 15u);
}
