// twintrace view: the real-time window (or --headless, the same frame loop without one) on the
// same Pipeline as render; --benchmark times frames along a camera path.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "view/benchmark.h"
#include "view/frame_loop.h"
#include "view/headless.h"
#include "view/window/window.h"

namespace tt {

static void printViewHelp() {
  std::printf(
      "usage: twintrace view SCENE.xml|CONFIG.xml [options]\n\n"
      "Shows the scene in a window, each frame rendered by the same pipeline as render (a frame\n"
      "equals render's image for the same camera, size and switches). Keys: WASD/arrows fly, Q/E\n"
      "down/up, mouse drag orbits the target, wheel dollies, R resets the camera, C prints it as a\n"
      "<camera> element, Space (or P) writes a screenshot, V cycles the compare views, F (or F11)\n"
      "toggles fullscreen, Esc quits. Saving the scene or config file reloads it.\n\n"
      "options:\n"
      "%s"
      "  --preset NAME      apply a preset of tools/presets.txt\n"
      "  --compare B2       also render with backend B2: A|B split, flicker, diff and FLIP views\n"
      "  --compare-preset P also render with preset P on top of A's switches\n"
      "  --view MODE        a | b | split | flicker | diff | flip (what screenshots show when comparing)\n"
      "  --fullscreen       start fullscreen (config: resolution.fullscreen)\n"
      "  --loop             render continuously, not only on change (config: misc.doloop)\n"
      "  --frames N         quit after N finished frames (renders continuously)\n"
      "  --screenshot F     write the last frame to F (.png | .exr) on quit\n"
      "  --headless         the same frame loop without a window (no display needed)\n"
      "  --benchmark N M    N warm-up and M timed frames along --path (the frame loop, no window);\n"
      "                     prints min/median/max ms, fps, Mrays/s and where the CPU time went\n"
      "  --path P           static (default) | orbit | FILE (a camera a line: eye xyz target xyz)\n"
      "  --json             print the benchmark as JSON\n",
      commonFlagsHelp());
}

namespace {

struct ViewArgs {
  view::ModelSpec spec;
  view::WindowOptions window;
  bool headless = false, json = false;
  int warmup = -1, timed = 0;
  std::string path = "static";
};

view::ViewMode parseMode(const std::string& m) {
  if (m == "a") return view::ViewMode::A;
  if (m == "b") return view::ViewMode::B;
  if (m == "split") return view::ViewMode::Split;
  if (m == "flicker") return view::ViewMode::Flicker;
  if (m == "diff") return view::ViewMode::Diff;
  if (m == "flip") return view::ViewMode::Flip;
  throw UsageError("--view takes a | b | split | flicker | diff | flip, got '" + m + "'");
}

bool takeViewFlag(const std::string& a, Args& args, ViewArgs& v) {
  if (a == "--preset") v.spec.preset = args.value(a);
  else if (a == "--compare") v.spec.compareBackend = args.value(a);
  else if (a == "--compare-preset") v.spec.comparePreset = args.value(a);
  else if (a == "--view") v.window.loop.compose.mode = parseMode(args.value(a));
  else if (a == "--fullscreen") v.window.fullscreen = true;
  else if (a == "--loop") v.window.doloop = true;
  else if (a == "--frames") v.window.loop.frames = args.intValue(a);
  else if (a == "--screenshot") v.window.loop.screenshot = args.value(a);
  else if (a == "--headless") v.headless = true;
  else if (a == "--json") v.json = true;
  else if (a == "--path") v.path = args.value(a);
  else if (a == "--benchmark") v.warmup = args.intValue(a), v.timed = args.intValue(a);
  else return false;
  return true;
}

ViewArgs parseViewArgs(int argc, char** argv, bool& help) {
  Args args(argc, argv, 1);
  ViewArgs v;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--help" || a == "-h") return help = true, v;
    if (takeViewFlag(a, args, v) || takeCommonFlag(a, args, v.spec.sets)) continue;
    if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    if (!v.spec.input.empty())
      throw UsageError("more than one input file ('" + v.spec.input + "', '" + a + "')");
    v.spec.input = a;
  }
  if (v.spec.input.empty()) throw UsageError("no scene or config file given");
  if (!v.spec.compareBackend.empty() && !v.spec.comparePreset.empty())
    throw UsageError("--compare and --compare-preset exclude each other");
  if (v.window.loop.frames < 0 || v.window.loop.frames > 1000000)
    throw UsageError("--frames must be in [0, 1000000]");
  if (v.warmup != -1 && (v.warmup < 0 || v.timed < 1 || v.warmup > 100000 || v.timed > 100000))
    throw UsageError("--benchmark N M needs N >= 0 warm-up and M >= 1 timed frames");
  if (v.warmup == -1 && (v.json || v.path != "static"))
    throw UsageError("--json and --path need --benchmark");
  if (v.window.loop.frames > 0) v.window.doloop = true;
  return v;
}

int runBenchmark(view::FrameLoop& loop, const ViewArgs& v) {
  const view::CameraPath path(v.path, loop.controller().home());
  const view::BenchmarkResult r = view::runBenchmark(loop, v.warmup, v.timed, path);
  std::printf("%s", (v.json ? view::benchmarkJson(r) : view::benchmarkText(r)).c_str());
  return 0;
}

}  // namespace

int runView(int argc, char** argv) {
  bool help = false;
  const ViewArgs v = parseViewArgs(argc, argv, help);
  if (help) return printViewHelp(), 0;
  view::FrameLoop loop = [&] {
    try {
      return view::FrameLoop(v.spec);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }();
  if (v.warmup >= 0) return runBenchmark(loop, v);
  if (!v.headless) return view::runWindow(loop, v.window);
  return view::runHeadless(loop, v.window.loop) ? 0 : 3;
}

}  // namespace tt
