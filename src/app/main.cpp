// twintrace: a CPU ray tracer running the thesis's hand-written tracer beside Intel Embree.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"

namespace {

struct Verb {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Verb kVerbs[] = {
    {"render", tt::runRender, "render a scene or config to PNG/EXR"},
    {"diff", tt::runDiff, "compare two images (exit 0 same, 1 warn, 2 fail)"},
    {"stress", tt::runStress, "numerical stress study: ray/sphere formulas, offsets (acne)"},
    {"regress", tt::runRegress, "image regression against reference/ (--update, --report)"},
    {"bench", tt::runBench, "time backends x presets, error vs reference, thesis tables, scaling"},
    {"view", tt::runView, "real-time window: fly, live switches, A|B and diff views (--headless)"},
};

void printHelp() {
  std::printf(
      "twintrace: the 2004 real-time ray tracing thesis's tracer beside Intel Embree\n\n"
      "usage: twintrace <verb> [options]   (twintrace <verb> --help for a verb's options)\n\n"
      "verbs:\n");
  for (const Verb& v : kVerbs) std::printf("  %-8s %s\n", v.name, v.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    printHelp();
    return argc < 2 ? 64 : 0;
  }
  for (const Verb& v : kVerbs) {
    if (std::strcmp(argv[1], v.name) != 0) continue;
    try {
      return v.run(argc - 1, argv + 1);
    } catch (const tt::UsageError& e) {
      std::fprintf(stderr, "twintrace %s: %s (see twintrace %s --help)\n", v.name, e.what(), v.name);
      return 64;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "twintrace %s: error: %s\n", v.name, e.what());
      return 4;
    }
  }
  std::fprintf(stderr, "twintrace: unknown verb '%s'\n\n", argv[1]);
  printHelp();
  return 64;
}
