// twintrace view: the real-time window (or --headless, the same frame loop without one) on the
// same Pipeline as render; --benchmark times frames along a camera path.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "view/benchmark.h"
#include "view/budget.h"
#include "view/frame_loop.h"
#include "view/headless.h"
#include "view/window/window.h"

namespace tt {

namespace {

constexpr const char* kViewAbout =
    "Shows the scene in a window, each frame rendered by the same pipeline as render (a frame\n"
    "equals render's image for the same camera, size and switches). Keys: WASD/arrows fly, Q/E\n"
    "down/up, mouse drag orbits the target, wheel dollies, R resets the camera, C prints it as a\n"
    "<camera> element, Space (or P) writes a screenshot, V cycles the compare views, F (or F11)\n"
    "toggles fullscreen, Tab hides the panel, Esc quits. The panel sits beside the image;\n"
    "resizing the window resizes the render unless --width/--height fix its size (then it is\n"
    "scaled to fit, its aspect kept). Saving the scene or config file reloads it.";

struct ViewArgs {
  view::ModelSpec spec;
  view::WindowOptions window;
  bool headless = false, json = false;
  std::vector<int> benchmark;  // N warm-up, M timed
  std::string path = "static", mode;
  int warmup = -1, timed = 0;
  double budgetMs = 0.0, fps = 0.0;  // --budget MS / --fps N: hold a frame budget (0: off)
};

view::ViewMode parseMode(const std::string& m) {
  if (m == "b") return view::ViewMode::B;
  if (m == "split") return view::ViewMode::Split;
  if (m == "flicker") return view::ViewMode::Flicker;
  if (m == "diff") return view::ViewMode::Diff;
  if (m == "flip") return view::ViewMode::Flip;
  return view::ViewMode::A;
}

void addViewOptions(CLI::App& app, ViewArgs& v) {
  app.add_option("input", v.spec.input, "scene or config file")->type_name("SCENE|CONFIG");
  app.add_option("--preset", v.spec.preset, "apply a preset of tools/presets.txt");
  app.add_option("--compare", v.spec.compareBackend,
                 "also render with backend B2: A|B split, flicker, diff, FLIP");
  app.add_option("--compare-preset", v.spec.comparePreset,
                 "also render with preset P on top of A's switches");
  app.add_option("--view", v.mode,
                 "a | b | split | flicker | diff | flip (what screenshots show when comparing)")
      ->check(CLI::IsMember({"a", "b", "split", "flicker", "diff", "flip"}));
  app.add_flag("--fullscreen", v.window.fullscreen,
               "start fullscreen (config: resolution.fullscreen)");
  app.add_flag("--loop", v.window.doloop,
               "render continuously, not only on change (config: misc.doloop)");
  app.add_option("--frames", v.window.loop.frames,
                 "quit after N finished frames (renders continuously)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--screenshot", v.window.loop.screenshot,
                 "write the last frame to F (.png | .exr) on quit");
  app.add_flag("--headless", v.headless,
               "the same frame loop without a window (no display needed)");
  app.add_option("--benchmark", v.benchmark,
                 "N warm-up and M timed frames along --path (no window): min/median/"
                 "max ms, fps, Mrays/s, where the CPU time went")
      ->expected(2)
      ->type_name("N M");
  app.add_option("--path", v.path,
                 "static (default) | orbit | FILE (a camera a line: eye xyz target xyz)");
  app.add_flag("--json", v.json, "print the benchmark as JSON");
  app.add_option("--budget", v.budgetMs,
                 "hold each frame within MS ms, walking the quality ladder of bench --budget "
                 "(rung 0 preset fast, then lossy rungs by measured error; lossless at rest)")
      ->check(CLI::Range(0.1, 1e6))
      ->type_name("MS");
  app.add_option("--fps", v.fps, "the same as --budget 1000/N")
      ->check(CLI::Range(0.1, 1e4))
      ->type_name("N");
  app.add_flag(
      "-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

void checkViewArgs(ViewArgs& v) {
  if (v.spec.input.empty()) throw UsageError("no scene or config file given");
  if (!v.spec.compareBackend.empty() && !v.spec.comparePreset.empty())
    throw UsageError("--compare and --compare-preset exclude each other");
  if (!v.spec.compareBackend.empty()) requireBackend("--compare", v.spec.compareBackend);
  if (!v.benchmark.empty()) {
    v.warmup = v.benchmark[0], v.timed = v.benchmark[1];
    if (v.warmup < 0 || v.timed < 1 || v.warmup > 100000 || v.timed > 100000)
      throw UsageError("--benchmark N M needs N >= 0 warm-up and M >= 1 timed frames");
  }
  if (v.fps > 0) {
    if (v.budgetMs > 0) throw UsageError("--budget and --fps exclude each other");
    v.budgetMs = 1000.0 / v.fps;
  }
  if (v.budgetMs > 0 && (v.warmup >= 0 || v.spec.comparing()))
    throw UsageError("--budget holds one side's frame time: not with --benchmark or --compare");
  if (v.warmup == -1 && v.budgetMs == 0 && (v.json || v.path != "static"))
    throw UsageError("--json and --path need --benchmark (or --path with --budget --headless)");
  if (!v.mode.empty()) v.window.loop.compose.mode = parseMode(v.mode);
  if (v.window.loop.frames > 0) v.window.doloop = true;
}

int runBenchmark(view::FrameLoop& loop, const ViewArgs& v) {
  const view::CameraPath path(v.path, loop.controller().home());
  const view::BenchmarkResult r = view::runBenchmark(loop, v.warmup, v.timed, path);
  std::printf("%s", (v.json ? view::benchmarkJson(r) : view::benchmarkText(r)).c_str());
  return 0;
}

}  // namespace

int runView(int argc, char** argv) {
  CLI::App app(kViewAbout, "twintrace view");
  describeExits(app, "0 ok, 3 a frame failed (headless), 4 unreadable input or no display");
  ViewArgs v;
  SwitchOptions switches;
  switches.addCommon(app);
  addViewOptions(app, v);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  v.spec.sets = switches.sets(app);
  for (const std::string& kv :
       v.spec.sets)  // --width/--height (or --set): the render keeps its size
    if (kv.rfind("resolution.width=", 0) == 0 || kv.rfind("resolution.height=", 0) == 0)
      v.window.fixedSize = true;
  checkViewArgs(v);
  view::FrameLoop loop = [&] {
    try {
      return view::FrameLoop(v.spec);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }();
  if (v.warmup >= 0) return runBenchmark(loop, v);
  if (v.budgetMs > 0 && v.headless) {
    const int frames = v.window.loop.frames > 0 ? v.window.loop.frames : 30;
    view::runBudgetHeadless(loop, v.budgetMs, frames,
                            view::CameraPath(v.path, loop.controller().home()));
    return 0;
  }
  v.window.budgetMs = v.budgetMs;
  if (!v.headless) return view::runWindow(loop, v.window);
  return view::runHeadless(loop, v.window.loop) ? 0 : 3;
}

}  // namespace tt
