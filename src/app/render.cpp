// twintrace render: one frame of a scene or config, written atomically through OpenImageIO.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/backend.h"
#include "core/image.h"
#include "render/analysis.h"
#include "compare/autopreset.h"
#include "compare/bench.h"
#include "render/pipeline.h"
#include "render/renderer.h"

namespace tt {

static void printRenderHelp() {
  std::printf(
      "usage: twintrace render SCENE.xml|CONFIG.xml -o OUT.png|OUT.exr [options]\n\n"
      "Renders one frame. A config file (<rayman>) names its scene and switches; a scene file\n"
      "renders with the default config. The output is written atomically: a failed render\n"
      "leaves no file.\n\n"
      "options:\n"
      "  -o, --output F     output image (.png: clamped 8-bit, no gamma; .exr: float)\n"
      "%s"
      "  --stats            print ray and intersection-test counters\n"
      "  --repeat N         render N frames, print the median, min and max frame time\n"
      "  --explain          print the work skipped for this scene and switches that do not apply\n"
      "  --preset NAME      apply a preset of tools/presets.txt; 'auto' times every lossless\n"
      "                     preset for a few frames and renders with the fastest\n"
      "  --list-settings    print every config switch with its default\n",
      commonFlagsHelp());
}

static void listSettings() {
  std::printf("  %-26s %-10s %-9s %-34s %s\n", "key", "default", "kind", "values", "help (applies to)");
  for (const Setting& k : settingsRegistry()) {
    std::string help = k.help;
    if (k.appliesTo != kAllTargets) help += " (" + describeTargets(k.appliesTo) + ")";
    if (k.kind == SettingKind::Thesis) help += " (accepted, no effect in render)";
    std::printf("  %-26s %-10s %-9s %-34s %s\n", k.key.c_str(), k.defaultValue.empty() ? "\"\"" : k.defaultValue.c_str(),
                kindName(k.kind), describeValues(k).c_str(), help.c_str());
  }
}

static void printStats(const RenderStats& s, int width, int height) {
  using ull = unsigned long long;
  const ull pixels = ull(width) * ull(height);
  std::printf("rays: primary %llu of %llu pixels, shadow %llu, reflection %llu\n",
              ull(s.primaryRays), pixels, ull(s.shadowRays), ull(s.reflectionRays));
  std::printf("tests: ray/object %llu, ray/bound %llu\n", ull(s.objectTests), ull(s.boundTests));
  std::printf("shadows: %llu of %llu shadow rays blocked; cache: %llu hits, %llu cache tests\n",
              ull(s.shadowBlocked), ull(s.shadowRays), ull(s.shadowCacheHits), ull(s.shadowCacheTests));
  std::printf("pixels: %llu skipped (skip pixels), %llu filled (sub-sampling)\n",
              ull(s.skippedPixels), ull(s.filledPixels));
  std::printf("objects: %llu culled from primary rays, %llu beyond every light\n",
              ull(s.culledObjects), ull(s.unlitObjects));
}

static void printExplain(const Analysis& a) {
  std::printf("skipped (cannot change the image):\n");
  if (a.skipped.empty()) std::printf("  nothing\n");
  for (const std::string& s : a.skipped) std::printf("  - %s\n", s.c_str());
  std::printf("switches that do not apply here:\n");
  if (a.notApplicable.empty()) std::printf("  none\n");
  for (const std::string& s : a.notApplicable) std::printf("  - %s\n", s.c_str());
}

// --preset NAME from tools/presets.txt, or auto: the fastest lossless preset for this scene.
static void applyNamedPreset(Job& job, const std::string& name) {
  const auto presets = bench::loadPresets(bench::findDataFile("tools/presets.txt"));
  if (name != "auto") {
    const bench::Preset* p = bench::findPreset(presets, name);
    if (!p) throw UsageError("unknown preset '" + name + "' (see twintrace bench --list-presets)");
    bench::applyPreset(job.config, *p);
    return;
  }
  const AutoPick pick = pickFastestLossless(job.scene, job.config, presets);
  if (!pick.preset) throw UsageError("--preset auto: no lossless preset could run");
  std::printf("auto:");
  for (const auto& [n, ms] : pick.medians) std::printf(" %s %.2f ms;", n.c_str(), ms);
  std::printf("\nauto: picked '%s'\n", pick.preset->name.c_str());
  bench::applyPreset(job.config, *pick.preset);
}

int runRender(int argc, char** argv) {
  Args args(argc, argv, 1);
  std::string input, output;
  std::vector<std::string> sets;
  bool stats = false, explain = false;
  std::string preset;
  int repeat = 1;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--help" || a == "-h") return printRenderHelp(), 0;
    if (a == "--list-settings") return listSettings(), 0;
    if (a == "-o" || a == "--output") output = args.value(a);
    else if (a == "--stats") stats = true;
    else if (a == "--explain") explain = true;
    else if (a == "--preset") preset = args.value(a);
    else if (a == "--repeat") repeat = args.intValue(a);
    else if (takeCommonFlag(a, args, sets)) continue;
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else if (input.empty()) input = a;
    else throw UsageError("more than one input file ('" + input + "', '" + a + "')");
  }
  if (input.empty()) throw UsageError("no scene or config file given");
  if (output.empty()) throw UsageError("no output file given (-o OUT.png)");
  Job job = loadJob(input);
  for (const std::string& s : sets) applySet(job.config, s);
  if (!preset.empty()) applyNamedPreset(job, preset);
  if (repeat < 1 || repeat > 1000) throw UsageError("--repeat must be in [1, 1000]");
  const Pipeline pipeline(job.scene, job.config);
  if (explain) printExplain(pipeline.analysis());
  const RenderSettings& settings = pipeline.settings();
  RenderStats st;
  Image img;
  std::vector<double> ms;
  for (int i = 0; i < repeat; ++i) {
    img = pipeline.render(&st);
    ms.push_back(st.seconds * 1e3);
  }
  writeImage(img, output);
  const auto [lo, hi] = std::minmax_element(ms.begin(), ms.end());
  std::printf("%s: %dx%d, backend %s, %.2f ms", input.c_str(), settings.width, settings.height,
              pipeline.backend().name().c_str(), bench::median(ms));
  if (repeat > 1) std::printf(" (median of %d, min %.2f, max %.2f)", repeat, *lo, *hi);
  std::printf(" -> %s\n", output.c_str());
  if (stats) printStats(st, settings.width, settings.height);
  if (st.nonFinite) {
    std::fprintf(stderr, "error: %llu pixels were NaN/Inf (written black)\n",
                 (unsigned long long)st.nonFinite);
    return 3;
  }
  return 0;
}

}  // namespace tt
