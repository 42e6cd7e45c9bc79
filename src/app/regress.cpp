// twintrace regress: render every case of the regression manifest with its backends, compare
// with its reference image, print one line per case, optionally update references or write an
// HTML report. The logic lives in src/regress.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/table.h"
#include "bench/bench_json.h"
#include "regress/regression.h"
#include "util/files.h"
#include "util/progress.h"

namespace tt {

namespace {

struct RegressFlags {
  std::string root, reportDir, json, junit, shard;
  std::vector<std::string> backends;
};

void addRegressOptions(CLI::App& app, regress::Options& o, RegressFlags& f, SwitchOptions& switches) {
  app.add_option("--manifest", o.manifest, "the manifest file (default: ROOT/reference/manifest.txt)");
  app.add_option("--root", f.root,
                 "data root holding reference/manifest.txt (default: the current folder if it has one, "
                 "else the source tree or the installed share/twintrace)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--filter", o.filter, "only cases whose name matches a shell glob; comma-separate several");
  app.add_option("--backend", f.backends, "render with B instead of the case's backends (repeatable, or a,b): " +
                                              backendList())
      ->allow_extra_args(false);
  app.add_flag("--update", o.update,
               "rewrite the references that fail or are missing (rendered by the case's reference backend), "
               "leave passing ones alone; names each");
  app.add_option("--report", f.reportDir,
                 std::string("write DIR/index.html (new / reference / diff, failing cases first) with its images "
                             "in DIR/img; with CI=true a failing run always writes one, to ") + regress::kCiReportDir);
  app.add_option("--json", f.json,
                 "write every case's outcome as JSON to F (twintrace merge joins shards' files)");
  app.add_option(
      "--junit", f.junit,
      "write JUnit XML to F: a testcase per case and backend, a failure with its numbers");
  app.add_option("--shard", f.shard,
                 "K/N: only the cases whose index among those matching --filter is K-1 mod N (a CI "
                 "matrix of N jobs; join their --json files with twintrace merge)");
  switches.add(app, "--threads", "threads.value");
  switches.addSet(app);
  app.add_flag("-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

// --manifest as given; else ROOT/reference/manifest.txt; else the current folder's, the source
// tree's or the installed one (util::findDataFile).
std::string manifestPath(const regress::Options& o, const RegressFlags& f, bool manifestGiven) {
  if (manifestGiven) return o.manifest;
  if (!f.root.empty()) return (std::filesystem::path(f.root) / "reference/manifest.txt").string();
  return util::findDataFile("reference/manifest.txt");
}

std::string selfPath() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "twintrace";
  const auto rel = exe.lexically_relative(std::filesystem::current_path(ec));
  return !rel.empty() && rel.native().rfind("..", 0) != 0 ? rel.string() : exe.string();
}

}  // namespace

int runRegress(int argc, char** argv) {
  CLI::App app("Renders every case of the manifest with every backend the case names, compares each image\n"
               "with the case's reference (NAME.png beside the manifest) by ImageBufAlgo::compare and\n"
               "prints one line per case and backend: PASS/FAIL/NEW/ERROR, max error, pixels over the\n"
               "fail threshold, PSNR, time. Default thresholds: a pixel is over when a channel differs\n"
               "by any 8-bit step (fail 0.002); at most 0.01% of pixels may be over (failpercent) and\n"
               "none by more than one step (hardfail 0.004). The manifest's header explains its format.",
               "twintrace regress");
  describeExits(app, "0 every case passes, 1 a case failed or none ran, 4 bad manifest (file:line)");
  regress::Options o;
  RegressFlags f;
  SwitchOptions switches;
  addRegressOptions(app, o, f, switches);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  const bool manifestGiven = app.count("--manifest") > 0;
  o.manifest = manifestPath(o, f, manifestGiven);
  o.backends = flatten(f.backends);
  for (const std::string& b : o.backends) requireBackend("--backend", b);
  o.sets = switches.sets(app);
  o.shard = shardOption("--shard", f.shard);
  o.updateCommand = selfPath() + " regress" + (manifestGiven || !f.root.empty() ? " --manifest " + o.manifest : "");
  if (!quiet()) o.progress = util::stderrProgress("regress", "case").report;
  regress::Outputs out;
  out.reportDir = f.reportDir, out.json = f.json, out.junit = f.junit;
  out.context = bench::runContext();
  const regress::Summary s = regress::runCommand(o, out, stdout);
  return s.failed > 0 || s.total == 0 ? kExitCheckFailed : kExitOk;
}

}  // namespace tt
