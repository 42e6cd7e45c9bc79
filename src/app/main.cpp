// twintrace: a CPU ray tracer running the thesis's hand-written tracer beside Intel Embree.
// main picks the verb (each parses its own options with CLI11) and maps exceptions to the exit
// codes of cli.h: UsageError 64; InputError and other runtime errors (an output that cannot be
// written) 4; anything else (a bug: logic_error, bad_alloc) 70.
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "build_info.h"
#include "util/interrupt.h"

namespace {

struct Verb {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Verb kVerbs[] = {
    {"render", tt::runRender, "render a scene or config to PNG/EXR"},
    {"diff", tt::runDiff, "compare two images (exit 0 same, 1 warn, 2 fail, 3 sizes differ)"},
    {"stress", tt::runStress, "numerical stress study: ray/sphere formulas, offsets (acne)"},
    {"regress", tt::runRegress, "image regression against reference/ (--update, --report, --junit, --shard)"},
    {"merge", tt::runMerge, "join the --json files of sharded regress or bench runs (--json, --junit, --report)"},
    {"bench", tt::runBench, "time backends x presets, error vs reference, thesis tables, scaling"},
    {"view", tt::runView, "real-time window: fly, live switches, A|B and diff views (--headless)"},
    {"check-backend", tt::runCheckBackend, "hold a backend or plugin to the reference (exit 0 pass, 1 fail)"},
};

std::string versionText() {
  std::string isa = std::string(TT_ISA_KIND) + " (-march=" + TT_MARCH + ")";
#ifdef TT_ENGINE_MODULE
  isa += ", chosen by the launcher from cpuid (TWINTRACE_ISA=NAME forces one)";
#endif
  return std::string("twintrace ") + TT_VERSION + "\ncommit " + TT_GIT_COMMIT + "\nbuild " +
         TT_BUILD_TYPE + ", " + TT_COMPILER + "\nisa " + isa + "\nflags " + TT_CXX_FLAGS;
}

// A run that a signal stopped exits 128 + the signal, whatever it returned.
int interruptedExit(const Verb& v, int rc) {
  const int sig = tt::util::interruptSignal();
  if (!sig) return rc;
  std::fprintf(stderr, "twintrace %s: %s: stopped\n", v.name, tt::util::signalName(sig).c_str());
  return 128 + sig;
}

int runVerb(const Verb& v, int argc, char** argv) {
  if (std::strcmp(v.name, "view") != 0) tt::util::catchInterrupts();  // the window quits as windows do
  try {
    return interruptedExit(v, v.run(argc, argv));
  } catch (const tt::util::Interrupted&) {
    return interruptedExit(v, 0);
  } catch (const tt::UsageError& e) {
    std::fprintf(stderr, "twintrace %s: %s (see twintrace %s --help)\n", v.name, e.what(), v.name);
    return tt::kExitUsage;
  } catch (const std::runtime_error& e) {  // InputError, or an output that cannot be written
    std::fprintf(stderr, "twintrace %s: error: %s\n", v.name, e.what());
    return tt::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twintrace %s: error: %s\n", v.name, e.what());
    return tt::kExitInternal;
  }
}

// No verb: --help, --version, or a usage error (no verb, unknown verb).
int runTop(int argc, char** argv) {
  CLI::App app("twintrace: the 2004 real-time ray tracing thesis's tracer beside Intel Embree",
               "twintrace");
  app.set_version_flag("--version", versionText());
  for (const Verb& v : kVerbs) app.add_subcommand(v.name, v.summary);
  app.require_subcommand(1);
  app.footer(std::string("\n'twintrace VERB --help' for a verb's options.\n\n") +
             tt::exitCodeTable());
  if (argc < 2) {
    std::fputs(app.help().c_str(), stderr);
    return tt::kExitUsage;
  }
  if (argv[1][0] != '-') {
    std::fprintf(stderr, "twintrace: unknown verb '%s' (see twintrace --help)\n", argv[1]);
    return tt::kExitUsage;
  }
  if (auto rc = tt::parseArgs(app, argc, argv)) return *rc;
  return tt::kExitUsage;
}

}  // namespace

#ifdef TT_ENGINE_MODULE
// A dispatch build's engine module (src/CMakeLists.txt): its one exported symbol, called by the
// launcher (app/launcher.cpp) that chose this ISA path.
extern "C" __attribute__((visibility("default"))) int twintrace_engine_main(int argc, char** argv) {
#else
int main(int argc, char** argv) {
#endif
  if (argc >= 2)
    for (const Verb& v : kVerbs)
      if (!std::strcmp(argv[1], v.name)) return runVerb(v, argc - 1, argv + 1);
  return runTop(argc, argv);
}
