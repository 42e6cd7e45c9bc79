// twintrace regress: render every case of the regression manifest with its backends, compare
// with its reference image, print one line per case, optionally update references or write an
// HTML report. The logic lives in render/regression.{h,cpp}.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "compare/regression.h"

namespace tt {

namespace {

constexpr const char* kCiReportDir = "out/regress-report";

void printRegressHelp() {
  std::printf(
      "usage: twintrace regress [--manifest M] [--filter PATTERN] [--backend B] [--update]\n"
      "                         [--report DIR] [--threads N] [--set K=V]\n\n"
      "Renders every case of the manifest (default reference/manifest.txt, run from the source\n"
      "folder) with every backend the case names, compares each image with the case's reference\n"
      "(NAME.png beside the manifest) by ImageBufAlgo::compare and prints one line per case and\n"
      "backend: PASS/FAIL/NEW/ERROR, max error, pixels over the fail threshold, PSNR, time.\n"
      "Exit 0 when everything passes, 1 on any failure, 4 on a bad manifest (file:line).\n"
      "Default thresholds: a pixel is over when a channel differs by any 8-bit step (fail 0.002);\n"
      "at most 0.01%% of pixels may be over (failpercent) and none by more than one step\n"
      "(hardfail 0.004). The manifest's header explains its format.\n\n"
      "options:\n"
      "  --manifest M       the manifest file (default reference/manifest.txt)\n"
      "  --filter PATTERN   only cases whose name matches a shell glob; comma-separate several\n"
      "  --backend B        render with B instead of the case's backends (repeatable, or a,b)\n"
      "  --update           rewrite the references that fail or are missing (rendered by the\n"
      "                     case's reference backend), leave passing ones alone; names each\n"
      "  --report DIR       write DIR/index.html (new / reference / diff, failing cases first)\n"
      "                     with its images in DIR/img; opens from file:// without a server.\n"
      "                     With CI=true a failing run always writes one, to %s\n"
      "  --threads N        render threads, 0 = all cores (images are the same for any N)\n"
      "  --set K=V          apply a config switch to every case, e.g. --set shadow.caching=1:\n"
      "                     checks that a lossless switch keeps every reference\n",
      kCiReportDir);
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
  Args args(argc, argv, 1);
  regress::Options o;
  std::string reportDir;
  bool manifestGiven = false;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--help" || a == "-h") return printRegressHelp(), 0;
    if (a == "--manifest") {
      o.manifest = args.value(a);
      manifestGiven = true;
    } else if (a == "--filter") o.filter = args.value(a);
    else if (a == "--backend") {
      std::string list = args.value(a);
      for (size_t p = 0; p <= list.size();) {
        const size_t q = std::min(list.find(',', p), list.size());
        if (q > p) o.backends.push_back(list.substr(p, q - p));
        p = q + 1;
      }
    } else if (a == "--update") o.update = true;
    else if (a == "--report") reportDir = args.value(a);
    else if (a == "--threads") o.threads = args.intValue(a);
    else if (a == "--set") o.sets.push_back(args.value(a));
    else throw UsageError("unknown argument '" + a + "'");
  }
  o.updateCommand = selfPath() + " regress" + (manifestGiven ? " --manifest " + o.manifest : "");
  const regress::Summary s = regress::run(o, stdout);
  const char* ci = std::getenv("CI");
  const bool inCi = ci && (std::string(ci) == "true" || std::string(ci) == "1");
  if (reportDir.empty() && inCi && s.failed > 0) reportDir = kCiReportDir;
  if (!reportDir.empty()) {
    const std::string page = regress::writeReport(reportDir, s, o);
    std::error_code ec;
    std::printf("regress: report file://%s\n", std::filesystem::absolute(page, ec).c_str());
  }
  const bool updatable = std::any_of(s.outcomes.begin(), s.outcomes.end(), [](const regress::Outcome& oc) {
    return oc.status == regress::Status::Fail || oc.status == regress::Status::New;
  });
  if (updatable)
    std::printf("regress: FAILED. If the new images are right: %s --update\n", o.updateCommand.c_str());
  return s.failed > 0 || s.cases == 0 ? 1 : 0;
}

}  // namespace tt
