// Image regression, and tests of the test: the references in reference/ pass unchanged on any
// thread count, and a sphere moved one unit, a radius changed, a material changed or a light
// dimmed 5% fails with the default thresholds. --update rewrites exactly the failing or new
// references; --report writes a page with failing cases first.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "junit_support.h"
#include "metrics/image_metrics.h"
#include "regress/regression.h"
#include "regress/results.h"
#include "support.h"

namespace fs = std::filesystem;
using namespace tt;

namespace {

const std::string kBin = TT_BINARY;
const std::string kSource = TT_SOURCE_DIR;
const std::string kManifest = kSource + "/reference/manifest.txt";

using Result = tt::testing::CmdResult;

// Runs `twintrace ARGS` with CI unset (unless `env` sets it) in folder `cwd`.
Result run(const std::string& args, const std::string& cwd = ".", const std::string& env = "") {
  return tt::testing::runShell("cd '" + cwd + "' && env -u CI " + env + " " + kBin + " " + args);
}

using tt::testing::TempDir;

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

regress::Case realCase(const std::string& name) {
  for (const regress::Case& c : regress::parseManifest(kManifest).cases)
    if (c.name == name) return c;
  ADD_FAILURE() << "no case " << name << " in " << kManifest;
  return {};
}

// --- perturbations of a scene's XML text --------------------------------------------------

// Replaces the number in attribute `attr` (e.g. `x="`) of the `which`-th (from the end when
// negative) occurrence of `element` with f(old).
std::string editNumber(std::string xml, const std::string& element, int which,
                       const std::string& attr, const std::function<double(double)>& f) {
  size_t at = 0;
  if (which < 0) {
    at = xml.size();
    for (int i = 0; i < -which; ++i) at = xml.rfind(element, at - 1);
  } else {
    for (int i = 0; i <= which; ++i) at = xml.find(element, i ? at + 1 : 0);
  }
  if (at == std::string::npos) throw std::runtime_error("no " + element);
  const size_t a = xml.find(attr, at) + attr.size();
  const size_t b = xml.find('"', a);
  xml.replace(a, b - a, std::to_string(f(std::stod(xml.substr(a, b - a)))));
  return xml;
}

std::string moveSphere(const std::string& xml, int which) {
  return editNumber(xml, "<sphere>", which, "x=\"", [](double v) { return v + 1.0; });
}
std::string growSphere(const std::string& xml) {
  return editNumber(xml, "<sphere>", -1, "<radius value=\"", [](double v) { return v + 1.0; });
}
std::string rematerialSphere(std::string xml) {
  const size_t s = xml.rfind("<sphere>");
  const std::string key = "<material name=\"";
  const size_t a = xml.find(key, s) + key.size();
  const size_t b = xml.find('"', a);
  const std::string now = xml.substr(a, b - a);
  xml.replace(a, b - a, now == "obsidian" ? "ruby" : "obsidian");
  return xml;
}
// Every r/g/b of the last light (ambient, diffuse, specular) times 0.95.
std::string dimLastLight(std::string xml) {
  const size_t s = xml.rfind("<light>"), e = xml.find("</light>", s);
  std::string block = xml.substr(s, e - s);
  for (const char* ch : {" r=\"", " g=\"", " b=\""})
    for (size_t at = block.find(ch); at != std::string::npos; at = block.find(ch, at + 1)) {
      const size_t a = at + 4, b = block.find('"', a);
      block.replace(a, b - a, std::to_string(std::stod(block.substr(a, b - a)) * 0.95));
    }
  return xml.replace(s, e - s, block);
}

// Writes the perturbed scene and a copy of its config into `dir`; returns the config's path.
std::string writePerturbed(const TempDir& dir, int scene, const std::string& xml) {
  const std::string n = "scene" + std::to_string(scene);
  writeText(dir / (n + ".xml"), xml);
  fs::copy_file(kSource + "/scenes/" + n + "_config.xml", dir / (n + "_config.xml"),
                fs::copy_options::overwrite_existing);
  return dir / (n + "_config.xml");
}

}  // namespace

// --- the thresholds' rules -------------------------------------------------------------------

TEST(Regress, DefaultThresholdsAllowOnlyTheLosslessBound) {
  const regress::Thresholds t;
  Image ref(320, 240), img(320, 240);
  EXPECT_TRUE(regress::compareToReference(ref, img, t).pass);
  for (int i = 0; i < 7; ++i) img.at(i, 0)[0] = 1.0f / 255.0f;  // 7 px one step off: 0.0091%
  EXPECT_TRUE(regress::compareToReference(ref, img, t).pass);
  img.at(7, 0)[1] = 1.0f / 255.0f;  // 8 px: 0.0104% > 0.01%
  const regress::Comparison eight = regress::compareToReference(ref, img, t);
  EXPECT_FALSE(eight.pass);
  EXPECT_EQ(eight.over, 8u);
  Image two(320, 240);
  two.at(100, 100)[2] = 2.0f / 255.0f;  // one pixel two steps off: over hardfail
  EXPECT_FALSE(regress::compareToReference(ref, two, t).pass);
  EXPECT_TRUE(regress::compareToReference(ref, Image(160, 120), t).sizeMismatch);
  EXPECT_FALSE(regress::compareToReference(ref, Image(160, 120), t).pass);
}

TEST(Regress, FilterIsCommaSeparatedGlobs) {
  EXPECT_TRUE(regress::matchesFilter("scene1", ""));
  EXPECT_TRUE(regress::matchesFilter("scene1", "scene1"));
  EXPECT_FALSE(regress::matchesFilter("scene1-caching", "scene1"));
  EXPECT_TRUE(regress::matchesFilter("scene1-caching", "scene1*"));
  EXPECT_TRUE(regress::matchesFilter("scene3", "scene1,scene3"));
  EXPECT_FALSE(regress::matchesFilter("scene2", "scene1,scene3"));
}

// --- the manifest ------------------------------------------------------------------------

TEST(Regress, ManifestCoversTheThesisScenesOnBothBackends) {
  const regress::Manifest m = regress::parseManifest(kManifest);
  for (const char* name : {"scene1", "scene2", "scene3"}) {
    const regress::Case c = realCase(name);
    EXPECT_TRUE(fs::exists(c.reference)) << c.reference;
    EXPECT_EQ(c.backends, (std::vector<std::string>{"thesis", "embree"}));
    EXPECT_NE(std::find(c.sets.begin(), c.sets.end(), "shadow.use=1"), c.sets.end());
    EXPECT_NE(std::find(c.sets.begin(), c.sets.end(), "reflection.depth=1"), c.sets.end());
    const Image ref = regress::readReference(c.reference);
    EXPECT_EQ(ref.width(), c.width);
    EXPECT_EQ(ref.height(), c.height);
  }
  uintmax_t bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/reference"))  // budget/ too
    if (e.is_regular_file()) bytes += e.file_size();
  EXPECT_LT(bytes, 2u << 20) << "keep reference/ small";
}

TEST(Regress, ManifestErrorsNameFileAndLine) {
  const std::string scene = kSource + "/scenes/scene2.xml";
  auto message = [&](const std::string& text) -> std::string {
    try {
      regress::parseManifestText(text, "/x/m.txt");
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(
      message("# c\n\nok " + scene + " colour=red\n").find("/x/m.txt:3: unknown key 'colour'"),
      std::string::npos);
  EXPECT_NE(message("a " + scene + " shadow.cachng=1\n")
                .find("/x/m.txt:1: unknown setting 'shadow.cachng'"),
            std::string::npos);
  EXPECT_NE(message("a " + scene + "\na " + scene + "\n").find("/x/m.txt:2: duplicate case 'a'"),
            std::string::npos);
  EXPECT_NE(message("a no_such.xml\n").find("/x/m.txt:1: no such file"), std::string::npos);
  EXPECT_NE(message("defaults backends=thesis,optix\n").find("/x/m.txt:1: unknown backend 'optix'"),
            std::string::npos);
  EXPECT_NE(
      message("a " + scene + " fail=lots\n").find("/x/m.txt:1: fail needs a non-negative number"),
      std::string::npos);
  EXPECT_NE(message("a\n").find("/x/m.txt:1: case 'a' needs an input file"), std::string::npos);
  EXPECT_NE(message("a/b " + scene + "\n").find("/x/m.txt:1: case name"), std::string::npos);
  // Defaults carry to later cases only; relative paths resolve against the manifest's folder.
  const regress::Manifest m = regress::parseManifestText(
      "early " + scene + "\ndefaults width=64 failpercent=1\nlate ../scenes/scene2.xml\n",
      kSource + "/reference/m.txt");
  ASSERT_EQ(m.cases.size(), 2u);
  EXPECT_EQ(m.cases[0].width, 320);
  EXPECT_EQ(m.cases[1].width, 64);
  EXPECT_EQ(m.cases[1].thresholds.failPercent, 1.0);
  EXPECT_EQ(m.cases[1].input, kSource + "/scenes/scene2.xml");
  EXPECT_EQ(m.cases[1].reference, kSource + "/reference/late.png");
}

// width= and height= take the registry's resolution range (resolution.width: [1, 16384]), not a
// range of their own.
TEST(Regress, ManifestSizesFollowTheRegistry) {
  const std::string scene = kSource + "/scenes/scene2.xml";
  const regress::Manifest m =
      regress::parseManifestText("a " + scene + " width=16384 height=9000\n", "/x/m.txt");
  ASSERT_EQ(m.cases.size(), 1u);
  EXPECT_EQ(m.cases[0].width, 16384);
  EXPECT_EQ(m.cases[0].height, 9000);
  try {
    regress::parseManifestText("a " + scene + " width=16385\n", "/x/m.txt");
    ADD_FAILURE() << "width=16385 taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("width must be a whole number in [1, 16384]"),
              std::string::npos)
        << e.what();
  }
}

// --- test the test: unchanged passes, perturbed fails -------------------------------------

TEST(Regress, UnchangedRerenderPassesOnAnyThreadCount) {
  for (const regress::Case& c : regress::parseManifest(kManifest).cases) {
    const Image ref = regress::readReference(c.reference);
    for (const std::string& backend : c.backends)
      for (int threads : {1, 2}) {
        const regress::Comparison r = regress::compareToReference(
            ref, regress::renderCase(c, backend, {}, threads), c.thresholds);
        EXPECT_TRUE(r.pass) << c.name << " " << backend << " threads " << threads;
        // Exact on the backends that share the ray/sphere function; Embree's own sphere
        // (embree-native) has its own, looser case thresholds, and the truth-* cases compare
        // float backends with the double-precision reference (within their stated bound).
        if (backend != "embree-native" && c.referenceBackend != "reference") {
          EXPECT_EQ(r.maxError, 0.0) << c.name << " " << backend << " threads " << threads;
        }
      }
  }
}

struct Perturbation {
  const char* what;
  std::function<std::string(const std::string&)> apply;
};

TEST(Regress, PerturbedScenesFailWithDefaultThresholds) {
  const Perturbation perturbations[] = {
      {"last sphere moved 1 unit in x", [](const std::string& s) { return moveSphere(s, -1); }},
      {"last sphere's radius +1", growSphere},
      {"last sphere's material changed", rematerialSphere},
      {"last light dimmed 5%", dimLastLight},
  };
  TempDir dir("perturb");
  for (int scene = 1; scene <= 3; ++scene) {
    const std::string n = "scene" + std::to_string(scene);
    regress::Case c = realCase(n);
    const std::string xml = readText(kSource + "/scenes/" + n + ".xml");
    // Against a fresh render of the unchanged scene, so the test measures the thresholds even
    // while a renderer change makes the stored references fail (the `regress` test says so).
    c.input = writePerturbed(dir, scene, xml);
    const Image ref = regress::renderCase(c, "thesis", {}, 0);
    for (const Perturbation& p : perturbations) {
      const std::string changed = p.apply(xml);
      ASSERT_NE(changed, xml) << p.what;
      c.input = writePerturbed(dir, scene, changed);
      for (const std::string& backend : c.backends) {
        const regress::Comparison r =
            regress::compareToReference(ref, regress::renderCase(c, backend, {}, 0), c.thresholds);
        EXPECT_FALSE(r.pass) << n << ", " << p.what << ", " << backend << ": max " << r.maxError
                             << ", " << r.overPercent << "% over";
      }
    }
  }
}

// Stronger than one sphere: moving any single sphere of scenes 1 and 2, and every fourth of
// scene 3's 121 (to keep CI quick; all 121 fail too), by one unit fails.
TEST(Regress, MovingAnySphereOneUnitFails) {
  TempDir dir("every");
  for (int scene = 1; scene <= 3; ++scene) {
    const std::string n = "scene" + std::to_string(scene);
    regress::Case c = realCase(n);
    const std::string xml = readText(kSource + "/scenes/" + n + ".xml");
    c.input = writePerturbed(dir, scene, xml);
    const Image ref = regress::renderCase(c, "embree", {}, 0);
    int spheres = 0;
    for (size_t at = xml.find("<sphere>"); at != std::string::npos;
         at = xml.find("<sphere>", at + 1))
      ++spheres;
    for (int i = 0; i < spheres; i += scene == 3 ? 4 : 1) {
      c.input = writePerturbed(dir, scene, moveSphere(xml, i));
      const regress::Comparison r =
          regress::compareToReference(ref, regress::renderCase(c, "embree", {}, 0), c.thresholds);
      EXPECT_FALSE(r.pass) << n << " sphere " << i << ": max " << r.maxError << ", "
                           << r.overPercent << "% over";
    }
  }
}

// --- the verb as a user runs it -------------------------------------------------------------

TEST(Regress, HelpDescribesTheFlags) {
  const Result r = run("regress --help");
  EXPECT_EQ(r.code, 0);
  for (const char* flag : {"--filter", "--backend", "--update", "--report", "--manifest", "CI=true",
                           "--junit", "--shard"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  const Result merge = run("merge --help");
  EXPECT_EQ(merge.code, 0);
  for (const char* flag : {"--json", "--junit", "--report", "shard"})
    EXPECT_NE(merge.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(run("--help").out.find("merge"), std::string::npos);
  EXPECT_EQ(run("merge").code, 64) << "merge needs files";
  EXPECT_NE(run("regress --frobnicate").code, 0);
  EXPECT_NE(run("--help").out.find("regress"), std::string::npos);
}

TEST(Regress, ProjectManifestPassesWithOneLinePerCaseAndBackend) {
  const Result r = run("regress --manifest reference/manifest.txt", kSource);
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* name : {"scene1", "scene2", "scene3"})
    for (const char* backend : {"thesis", "embree"}) {
      const std::string line = std::string("PASS  ") + name;
      const size_t at = r.out.find(line);
      ASSERT_NE(at, std::string::npos) << r.out;
      EXPECT_NE(r.out.find(backend, at), std::string::npos);
    }
  EXPECT_NE(r.out.find("PSNR"), std::string::npos);
  EXPECT_NE(r.out.find(" ms"), std::string::npos);
  const Result one =
      run("regress --manifest reference/manifest.txt --filter scene2 --backend embree", kSource);
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_EQ(one.out.find("scene1"), std::string::npos) << one.out;
  EXPECT_EQ(one.out.find("thesis "), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("PASS  scene2"), std::string::npos) << one.out;
  EXPECT_NE(run("regress --manifest reference/manifest.txt --filter nothing", kSource).code, 0);
}

TEST(Regress, BadManifestLineIsAnErrorNamingIt) {
  TempDir dir("bad");
  writeText(dir / "m.txt", "# header\nscene2 " + kSource + "/scenes/scene2.xml shadow.usage=1\n");
  const Result r = run("regress --manifest " + (dir / "m.txt"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find(dir / "m.txt:2:"), std::string::npos) << r.out;
}

// A perturbed scene fails loudly, and the report shows it first with the update command.
TEST(Regress, PerturbedSceneFailsAndTheReportShowsItFirst) {
  TempDir dir("report");
  fs::create_directories(dir / "ref");
  const std::string xml = readText(kSource + "/scenes/scene1.xml");
  const std::string same =
      "same " + kSource + "/scenes/scene2_config.xml shadow.use=1 reflection.depth=1\n";
  const std::string moved =
      "moved " + (dir / "scene1_config.xml") + " shadow.use=1 reflection.depth=1\n";
  writePerturbed(dir, 1, xml);  // references of the unchanged scenes, made by --update
  writeText(dir / "ref/manifest.txt", same + moved);
  ASSERT_EQ(run("regress --manifest ref/manifest.txt --update", dir.str()).code, 0);
  writePerturbed(dir, 1, moveSphere(xml, -1));
  const Result r = run("regress --manifest ref/manifest.txt --report report", dir.str());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  moved                thesis"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS  same"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report file://"), std::string::npos) << r.out;
  const std::string page = readText(dir / "report/index.html");
  ASSERT_FALSE(page.empty());
  const size_t fail = page.find("badge FAIL"), pass = page.find("badge PASS");
  ASSERT_NE(fail, std::string::npos);
  ASSERT_NE(pass, std::string::npos);
  EXPECT_LT(fail, pass) << "failing cases come first";
  EXPECT_NE(page.find("regress --manifest ref/manifest.txt --filter moved --update"),
            std::string::npos);
  for (const char* img : {"img/0_moved_thesis_new.png", "img/0_moved_thesis_ref.png",
                          "img/0_moved_thesis_diff.png", "img/0_moved_thesis_flip.png"}) {
    EXPECT_NE(page.find(img), std::string::npos) << img;
    EXPECT_TRUE(fs::exists(dir / ("report/" + std::string(img)))) << img;
  }
  // The FLIP maps beside the diffs: the moved sphere lights up (magma: bright where FLIP is
  // large), the unchanged case is magma(0) everywhere.
  EXPECT_NE(page.find("FLIP map (magma), mean "), std::string::npos);
  const Image movedMap = readImage(dir / "report/img/0_moved_thesis_flip.png");
  std::string sameFile;  // N_same_thesis_flip.png, N after the failing cases
  for (const auto& e : fs::directory_iterator(dir / "report/img"))
    if (e.path().filename().string().find("_same_thesis_flip.png") != std::string::npos)
      sameFile = e.path().string();
  ASSERT_FALSE(sameFile.empty());
  EXPECT_NE(page.find("img/" + fs::path(sameFile).filename().string()), std::string::npos);
  const Image sameMap = readImage(sameFile);
  const Color zero = magma(0.0f);
  float brightest = 0.0f;
  for (int y = 0; y < movedMap.height(); ++y)
    for (int x = 0; x < movedMap.width(); ++x) brightest = std::max(brightest, movedMap.at(x, y).g);
  EXPECT_GT(brightest, magma(0.5f).g) << "the moved sphere shows in its FLIP map";
  for (int y = 0; y < sameMap.height(); ++y)
    for (int x = 0; x < sameMap.width(); ++x)
      ASSERT_NEAR(sameMap.at(x, y).g, zero.g, 1.0f / 255) << x << "," << y;
  // In CI a failing run writes the report even without --report.
  const Result ci = run("regress --manifest ref/manifest.txt --filter moved", dir.str(), "CI=true");
  EXPECT_EQ(ci.code, 1);
  EXPECT_TRUE(fs::exists(dir / "out/regress-report/index.html")) << ci.out;
  EXPECT_NE(ci.out.find("out/regress-report/index.html"), std::string::npos) << ci.out;
}

// --update rewrites exactly the failing and the new references, and says which.
TEST(Regress, UpdateRewritesOnlyFailingAndNewReferences) {
  TempDir dir("update");
  const std::string s1 = kSource + "/scenes/scene1_config.xml";
  const std::string s2 = kSource + "/scenes/scene2_config.xml";
  writeText(dir / "manifest.txt",
            "same " + s2 + " shadow.use=1 reflection.depth=1\nother " + s1 + "\n");
  ASSERT_EQ(run("regress --manifest " + (dir / "manifest.txt") + " --update").code, 0);
  fs::rename(dir / "other.png", dir / "stale.png");  // same size, wrong image
  writeText(dir / "manifest.txt", "same " + s2 +
                                      " shadow.use=1 reflection.depth=1\n"
                                      "stale " +
                                      s2 +
                                      " shadow.use=1 reflection.depth=1\n"
                                      "fresh " +
                                      s2 + " shadow.use=1 reflection.depth=1\n");
  const auto sameTime = fs::last_write_time(dir / "same.png");
  const std::string sameBytes = readText(dir / "same.png");
  const std::string m = "regress --manifest " + (dir / "manifest.txt");

  const Result before = run(m);
  EXPECT_EQ(before.code, 1);
  EXPECT_NE(before.out.find("FAIL  stale"), std::string::npos) << before.out;
  EXPECT_NE(before.out.find("NEW   fresh"), std::string::npos) << before.out;

  const Result up = run(m + " --update");
  EXPECT_EQ(up.code, 0) << up.out;
  EXPECT_NE(up.out.find("updated " + (dir / "stale.png")), std::string::npos) << up.out;
  EXPECT_NE(up.out.find("wrote new " + (dir / "fresh.png")), std::string::npos) << up.out;
  EXPECT_EQ(up.out.find("same.png"), std::string::npos) << up.out;
  EXPECT_NE(up.out.find("2 references updated"), std::string::npos) << up.out;
  EXPECT_EQ(fs::last_write_time(dir / "same.png"), sameTime);
  EXPECT_EQ(readText(dir / "same.png"), sameBytes);
  EXPECT_EQ(readText(dir / "stale.png"), sameBytes)
      << "the stale reference now holds the real image";

  const Result after = run(m + " --update");
  EXPECT_EQ(after.code, 0) << after.out;
  EXPECT_NE(after.out.find("0 references updated"), std::string::npos) << after.out;
  EXPECT_EQ(run(m).code, 0);
}

TEST(Regress, SharedReferenceCatchesALossySwitchAndUpdateNeverRewritesIt) {
  TempDir d("shared");
  const std::string scene = kSource + "/scenes/scene2.xml";
  writeText(d / "manifest.txt",
            "defaults width=64 height=48 backends=thesis\n"
            "base " +
                scene +
                "\n"
                "same " +
                scene +
                " image=base primary.precompute=1\n"
                "lossy " +
                scene + " image=base shadow.skipnext=1\n");
  const std::string manifest = d / "manifest.txt";
  ASSERT_EQ(run("regress --manifest " + manifest + " --filter base --update").code, 0);
  const auto written = fs::last_write_time(d / "base.png");
  const Result r = run("regress --manifest " + manifest);
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("PASS  same"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL  lossy"), std::string::npos) << r.out;
  const Result u = run("regress --manifest " + manifest + " --update");
  EXPECT_NE(u.out.find("KEEP  lossy"), std::string::npos) << u.out;
  EXPECT_EQ(fs::last_write_time(d / "base.png"), written);
  EXPECT_FALSE(fs::exists(d / "lossy.png"));
  EXPECT_FALSE(fs::exists(d / "same.png"));
}

// One HTML escaper (util::htmlEscape) for both reports: a quote of either kind cannot end an
// attribute, and markup in a message is shown as text.
TEST(Regress, ReportEscapesBothQuoteKinds) {
  TempDir dir("regress_escape");
  regress::Summary s;
  regress::Outcome oc;
  oc.c.name = "case";
  oc.backend = "thesis";
  oc.status = regress::Status::Error;
  oc.message = "it's <b>\"bad\"</b> & worse";
  s.outcomes.push_back(oc);
  s.failed = 1;
  s.cases = 1;
  regress::Options o;
  o.manifest = "m'anifest.txt";
  const std::string html = readText(regress::writeReport(dir.str(), s, o));
  EXPECT_NE(html.find("it&#39;s &lt;b&gt;&quot;bad&quot;&lt;/b&gt; &amp; worse"), std::string::npos)
      << html;
  EXPECT_NE(html.find("m&#39;anifest.txt"), std::string::npos);
  EXPECT_EQ(html.find("it's"), std::string::npos);
}

// --- JUnit XML, shards and their merge (issue 23) ---------------------------------------------

namespace {

// A small manifest in `dir`: five cases at 64x48 with references (made by --update), then the
// scene of one case moved (FAIL) and one case without a reference (NEW).
std::string smallManifest(const TempDir& dir) {
  const std::string xml = readText(kSource + "/scenes/scene1.xml");
  writePerturbed(dir, 1, xml);
  std::string m = "defaults width=64 height=48 backends=thesis,embree\n";
  for (const char* c :
       {"a ../scenes/scene2_config.xml", "b ../scenes/scene3_config.xml shadow.use=0",
        "c ../scenes/scene2.xml reflection.depth=0", "d ../scenes/thesis_example.xml"})
    m += std::string(c) + "\n";
  // At 160x120, so the moved sphere shows.
  m += "moved " + (dir / "scene1_config.xml") + " width=160 height=120\n";
  const std::string manifest = dir / "ref/manifest.txt";
  fs::create_directories(dir / "ref");
  fs::create_directory_symlink(kSource + "/scenes", dir / "scenes");
  writeText(manifest, m);
  EXPECT_EQ(run("regress -q --manifest " + manifest + " --update", dir.str()).code, 0);
  writePerturbed(dir, 1, moveSphere(xml, -1));
  writeText(manifest, m + "fresh ../scenes/scene1.xml\n");
  return manifest;
}

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(readText(path));
}

// The document without what differs between runs of the same cases: times, machine, shards,
// the report's image files.
nlohmann::json withoutTimings(nlohmann::json j) {
  for (const char* key : {"seconds", "context", "shards"}) j.erase(key);
  for (nlohmann::json& oc : j.at("outcomes")) oc.erase("ms"), oc.erase("images");
  return j;
}

}  // namespace

TEST(Regress, JunitHasTheSchemasElementsAndTheFailuresNumbers) {
  TempDir dir("junit");
  const std::string manifest = smallManifest(dir);
  const Result r =
      run("regress -q --manifest " + manifest + " --junit out/r.xml --report rep", dir.str());
  EXPECT_EQ(r.code, 1) << r.out;
  const std::vector<std::string> cases = tt::testing::junitCases(dir / "out/r.xml");
  ASSERT_EQ(cases.size(), 12u) << r.out;  // 6 cases x 2 backends
  EXPECT_EQ(cases[0], "regress.thesis a");
  EXPECT_EQ(cases[1], "regress.embree a");
  const std::string moved = cases[8];
  EXPECT_EQ(moved.rfind("regress.thesis moved: failure max error ", 0), 0u) << moved;
  EXPECT_NE(moved.find("pixels over 0.002"), std::string::npos) << moved;
  EXPECT_NE(moved.find("PSNR"), std::string::npos) << moved;
  EXPECT_EQ(cases[10].rfind("regress.thesis fresh: failure no reference", 0), 0u) << cases[10];
  // The failure's text names the report's images, which exist.
  const std::string xml = readText(dir / "out/r.xml");
  for (const char* img : {"rep/img/0_moved_thesis_new.png", "rep/img/0_moved_thesis_diff.png",
                          "rep/img/0_moved_thesis_flip.png"}) {
    EXPECT_NE(xml.find(img), std::string::npos) << img;
    EXPECT_TRUE(fs::exists(dir / img)) << img;
  }
  // Markup in a message is escaped, so the file still parses.
  regress::Summary s;
  regress::Outcome oc;
  oc.c.name = "x";
  oc.backend = "thesis";
  oc.message = "<b>&\"'\x01";
  s.outcomes.push_back(oc);
  writeText(dir / "odd.xml", regress::junitXml(s));
  EXPECT_EQ(tt::testing::junitCases(dir / "odd.xml"),
            (std::vector<std::string>{"regress.thesis x: error <b>&\"'"}));
}

TEST(Regress, ShardsMergeIntoTheUnshardedRun) {
  TempDir dir("shards");
  const std::string m = "regress -q --manifest " + smallManifest(dir);
  EXPECT_EQ(run(m + " --json all.json --junit all.xml --report rall", dir.str()).code, 1);
  const Result one = run(m + " --shard 1/2 --json s1.json --report r1", dir.str());
  const Result two = run(m + " --shard 2/2 --json s2.json --report r2", dir.str());
  EXPECT_EQ(one.code, 1) << one.out;  // moved (index 4) is in shard 1
  EXPECT_NE(one.out.find("shard 1/2 of 6"), std::string::npos) << one.out;
  const nlohmann::json s1 = readJson(dir / "s1.json"), s2 = readJson(dir / "s2.json");
  auto names = [](const nlohmann::json& j) {
    std::vector<std::string> n;
    for (const auto& oc : j.at("outcomes")) n.push_back(oc.at("case"));
    return n;
  };
  EXPECT_EQ(names(s1), (std::vector<std::string>{"a", "a", "c", "c", "moved", "moved"}));
  EXPECT_EQ(names(s2), (std::vector<std::string>{"b", "b", "d", "d", "fresh", "fresh"}));
  EXPECT_TRUE(s1.at("context").contains("cpu_model"));

  const Result merged =
      run("merge s2.json s1.json --json m.json --junit m.xml --report rm", dir.str());
  EXPECT_EQ(merged.code, 1) << merged.out;
  EXPECT_NE(merged.out.find("merge: shard 1/2 ran 3 cases"), std::string::npos) << merged.out;
  const nlohmann::json all = readJson(dir / "all.json"), m2 = readJson(dir / "m.json");
  EXPECT_EQ(withoutTimings(m2), withoutTimings(all)) << withoutTimings(m2).dump(1);
  ASSERT_EQ(m2.at("shards").size(), 2u);
  EXPECT_EQ(m2.at("shards")[0].at("context"), s1.at("context")) << "each shard's machine is kept";
  EXPECT_EQ(tt::testing::junitCases(dir / "m.xml"), tt::testing::junitCases(dir / "all.xml"));
  // The merged report is the unsharded run's page, drawn from the shards' images.
  const std::string page = readText(dir / "rm/index.html");
  EXPECT_NE(page.find("<b>4 failed</b>, 8 passed"), std::string::npos) << page.substr(0, 2000);
  for (const char* img :
       {"0_moved_thesis_new.png", "0_moved_thesis_ref.png", "0_moved_thesis_diff.png"})
    EXPECT_EQ(readImage(dir / ("rm/img/" + std::string(img))).width(), 160) << img;
}

TEST(Regress, MergeRefusesMissingRepeatedAndForeignShards) {
  TempDir dir("shardbad");
  const std::string base = "regress -q --manifest " + smallManifest(dir);
  const std::string m = base + " --filter a,b,c";
  run(m + " --shard 1/2 --json h1.json", dir.str());
  run(m + " --shard 2/2 --json h2.json", dir.str());
  run(m + " --shard 1/3 --json t1.json", dir.str());
  run(base + " --filter a,b --shard 1/2 --json other.json", dir.str());
  auto refused = [&](const std::string& files, const std::string& why) {
    const Result r = run("merge " + files + " --json out.json", dir.str());
    EXPECT_EQ(r.code, 4) << files << ": " << r.out;
    EXPECT_NE(r.out.find(why), std::string::npos) << files << ": " << r.out;
    EXPECT_FALSE(fs::exists(dir / "out.json")) << files;
  };
  refused("h1.json", "shard 2/2 is missing");
  refused("h1.json h1.json h2.json", "h1.json: shard 1/2 again");
  refused("h1.json t1.json", "t1.json: shard 1/3 is not one of 2");
  refused("other.json h2.json", "h2.json: another run (3 cases");
  refused("h1.json nothing.json", "nothing.json: cannot read");
  writeText(dir / "bench.json", "{\"tool\": \"twintrace bench\"}");
  refused("bench.json h1.json", "not");
  EXPECT_EQ(run("merge h1.json h2.json --json out.json", dir.str()).code, 0);
  // --shard K/N is checked as usage.
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/0", "1/2/3"}) {
    const Result r = run(m + " --shard " + bad, dir.str());
    EXPECT_EQ(r.code, 64) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--shard"), std::string::npos) << bad << ": " << r.out;
  }
  // More shards than cases: an empty shard passes (a matrix may be wider than the manifest).
  const Result empty = run(base + " --filter a --shard 2/2", dir.str());
  EXPECT_EQ(empty.code, 0) << empty.out;
  EXPECT_NE(empty.out.find("shard 2/2 takes none of the 1 cases"), std::string::npos) << empty.out;
}
