// twintrace render: one frame of a scene or config, written atomically (PNG via libpng, EXR via OpenEXR: core/image.h).
#include <cstdint>
#include <cstdio>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "bench/autopreset.h"
#include "bench/render_frames.h"
#include "scene/presets.h"
#include "util/files.h"
#include "util/progress.h"

namespace tt {

namespace {

struct RenderArgs : RenderRequest {
  std::string preset;
  bool listSettings = false, listBackends = false;
};

void addRenderOptions(CLI::App& app, RenderArgs& o, SwitchOptions& switches) {
  app.add_option("input", o.input, "scene file, or config file (<rayman>) naming its scene")
      ->type_name("SCENE|CONFIG");
  app.add_option("-o,--output", o.output,
                 "output image (.png: clamped 8-bit, no gamma; .exr: float)")
      ->type_name("OUT.png|OUT.exr");
  switches.addCommon(app);
  app.add_flag("--stats", o.stats, "print ray and intersection-test counters");
  app.add_flag(
      "--profile", o.profile,
      "split the frame (the median of --repeat) into setup, primary, shadow and reflection "
      "traversal, shading and output (image writing), in ms and %");
  app.add_flag("--json", o.json,
               "print the frame, its counters and --explain as one JSON document on stdout");
  app.add_option("--repeat", o.repeat, "render N frames, print the median, min and max frame time")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--explain", o.explain,
               "print the work skipped for this scene and switches that do not apply");
  app.add_option(
      "--preset", o.preset,
      "apply a preset of tools/presets.txt; 'auto' times every lossless preset for a few "
      "frames and renders with the fastest");
  app.add_flag("--list-settings", o.listSettings, "print every config switch with its default");
  app.add_flag("--list-backends", o.listBackends, "print the backend table: capabilities, structures, settings");
  app.add_flag(
      "-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

}  // namespace

int runRender(int argc, char** argv) {
  CLI::App app(
      "Renders one frame. A config file (<rayman>) names its scene and switches; a scene file\n"
      "renders with the default config. The output is written atomically: a failed render\n"
      "leaves no file.",
      "twintrace render");
  describeExits(app, "0 ok, 3 NaN/Inf pixels, 4 unreadable input");
  RenderArgs o;
  SwitchOptions switches;
  addRenderOptions(app, o, switches);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  if (o.listSettings) return printSettings(), 0;
  if (o.listBackends) return printBackends(), 0;
  if (o.input.empty()) throw UsageError("no scene or config file given");
  if (o.output.empty()) throw UsageError("no output file given (-o OUT.png)");
  Job job = loadJob(o.input);
  for (const std::string& s : switches.sets(app)) applySet(job.config, s);
  if (!o.preset.empty()) {
    const auto presets = loadPresets(util::findDataFile("tools/presets.txt"));
    if (o.preset != "auto" && !findPreset(presets, o.preset))
      throw UsageError("unknown preset '" + o.preset + "' (see twintrace bench --list-presets)");
    const util::Progress progress = util::stderrProgress("preset auto");
    applyNamedPreset(job.scene, job.config, presets, o.preset, quiet() ? nullptr : &progress, stdout);
  }
  o.quiet = quiet();
  if (const uint64_t bad = renderFrames(job.scene, job.config, o)) {
    std::fprintf(stderr, "error: %llu pixels were NaN/Inf (written black)\n", (unsigned long long)bad);
    return kExitBadImage;
  }
  return kExitOk;
}

}  // namespace tt
