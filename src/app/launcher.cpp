// twintrace in a dispatch build (TWINTRACE_DISPATCH, the portable preset): a launcher that picks
// the engine module for the best ISA path this CPU runs (cpuid, as Embree does:
// x86-64-v4 = AVX-512 F/BW/CD/DQ/VL, v3 = AVX2/FMA/BMI, v2 = SSE4.2/POPCNT, and plain x86-64 =
// SSE2, which every x86-64 runs), or the one
// TWINTRACE_ISA names, opens libtwintrace_engine_NAME.so (beside it or PREFIX/lib/twintrace) and
// runs its twintrace_engine_main. Links only libc: nothing else is loaded before the choice.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "util/modules.h"

namespace {

struct Path {
  const char* name;
  bool (*runs)();
};

// Lowest first, as TT_ISA_LIST (src/CMakeLists.txt) names them.
const Path kPaths[] = {
    {"sse2", [] { return true; }},  // the x86-64 baseline
    {"sse4.2", [] { return bool(__builtin_cpu_supports("x86-64-v2")); }},
    {"avx2", [] { return bool(__builtin_cpu_supports("x86-64-v3")); }},
    {"avx512", [] { return bool(__builtin_cpu_supports("x86-64-v4")); }},
};

constexpr int kExitUsage = 64, kExitInternal = 70;  // app/cli.h

}  // namespace

int main(int argc, char** argv) {
  static_assert(sizeof(TT_ISA_LIST) > 1, "TT_ISA_LIST names the built paths");
  __builtin_cpu_init();
  const char* forced = std::getenv("TWINTRACE_ISA");
  const Path* chosen = nullptr;
  if (forced && *forced) {
    for (const Path& p : kPaths)
      if (!std::strcmp(p.name, forced)) chosen = &p;
    if (!chosen) {
      std::fprintf(stderr, "twintrace: TWINTRACE_ISA=%s is not a path of this build (%s)\n", forced,
                   TT_ISA_LIST);
      return kExitUsage;
    }
    if (!chosen->runs()) {
      std::fprintf(stderr, "twintrace: TWINTRACE_ISA=%s: this CPU does not run it\n", forced);
      return kExitUsage;
    }
  } else {
    for (const Path& p : kPaths)
      if (p.runs()) chosen = &p;
  }
  const std::string file = std::string("libtwintrace_engine_") + chosen->name + ".so";
  try {
    void* engine = tt::util::openModule(file, reinterpret_cast<const void*>(&kPaths));
    auto run = reinterpret_cast<int (*)(int, char**)>(
        tt::util::moduleSymbol(engine, "twintrace_engine_main", file));
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twintrace: %s\n", e.what());
    return kExitInternal;
  }
}
