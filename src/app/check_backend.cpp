// twintrace check-backend: the conformance suite (check/check.h) on one backend, a built-in or a
// plugin, against the reference backend. One line per case; exit 0 all pass, 1 any fails.
#include <cstdio>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/table.h"
#include "check/check.h"

namespace tt {

namespace {

// A path (a '/' in it, or ending in .so) names a plugin file.
std::string backendSpelling(const std::string& arg) {
  const bool so = arg.size() > 3 && arg.compare(arg.size() - 3, 3, ".so") == 0;
  if (arg.rfind("plugin:", 0) != 0 && (arg.find('/') != std::string::npos || so))
    return "plugin:" + arg;
  return arg;
}

}  // namespace

int runCheckBackend(int argc, char** argv) {
  CLI::App app(
      "Holds a backend to the reference backend: closest and any hit on random, clustered,\n"
      "grazing, inside and far rays; batches equal to single rays; per-frame primary tiles\n"
      "(backends with per-frame data); 8 threads at once equal to one; under every structure\n"
      "it builds, on a random and a clustered scene. One line per case; a failing case\n"
      "prints its first differing ray (origin, direction, both answers).",
      "twintrace check-backend");
  describeExits(
      app, "0 every case passes, 1 a case fails, 4 unknown backend or a plugin that fails to load");
  std::string name;
  check::CheckOptions o;
  app.add_option("backend", name,
                 "a built-in name, plugin:PATH.so, a PATH (contains '/' or ends in .so) or a "
                 "name found in $TWINTRACE_PLUGIN_PATH")
      ->required()
      ->type_name("NAME|PATH");
  app.add_option("--threads", o.threads, "threads of the threads case (default 8)")
      ->check(CLI::Range(1, 256));
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  const BackendEntry& entry = findBackend(backendSpelling(name));
  std::printf("check-backend: %s%s%s\n", entry.name.c_str(), entry.file.empty() ? "" : " from ",
              entry.file.c_str());
  int failed = 0, cases = 0;
  o.onCase = [&](const check::CaseResult& c) {
    ++cases;
    failed += !c.pass();
    std::fputs(check::formatCase(c).c_str(), stdout);
    std::fflush(stdout);
  };
  check::checkBackend(entry, o);
  std::printf("check-backend: %s: %d of %d cases pass\n", failed ? "FAILED" : "ok", cases - failed,
              cases);
  return failed ? kExitCheckFailed : kExitOk;
}

}  // namespace tt
