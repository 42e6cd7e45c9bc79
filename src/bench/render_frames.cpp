// `twintrace render` once its arguments are parsed (src/app/render.cpp): frames timed, the image
// written, the summary, counters, profile and explanation printed.
#include "bench/render_frames.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backends/table.h"
#include "core/image.h"
#include "metrics/statistics.h"
#include "util/strings.h"
#include "render/analysis.h"
#include "render/pipeline.h"
#include "scene/settings.h"
#include "util/interrupt.h"
#include "util/progress.h"

namespace tt {

void printBackends() {
  for (const BackendEntry& e : builtinBackends()) {
    std::string caps = describeCapabilities(e.capabilities);
    if (!e.structures.empty()) {
      std::vector<std::string> names;
      for (Structure s : e.structures) names.push_back(structureName(s));
      caps += " (" + util::join(names, " | ") + ")";
    }
    if (!e.reads.empty()) caps += "; " + util::join(e.reads, ", ");
    std::printf("  %-14s %s\n  %-14s capabilities: %s\n", e.name.c_str(), e.help.c_str(), "", caps.c_str());
  }
  std::printf("  plugin:PATH.so, or NAME found as libtwintrace_backend_NAME.so in $TWINTRACE_PLUGIN_PATH\n");
}

void printSettings() {
  std::printf("  %-26s %-10s %-9s %-34s %s\n", "key", "default", "kind", "values",
              "help (applies to)");
  for (const Setting& k : settingsRegistry()) {
    std::string help = k.help;
    if (k.needs || k.backendOwn) help += " (" + describeAppliesTo(k) + ")";
    if (k.kind == SettingKind::Thesis) help += " (accepted, no effect in render)";
    std::printf("  %-26s %-10s %-9s %-34s %s\n", k.key.c_str(),
                k.defaultValue.empty() ? "\"\"" : k.defaultValue.c_str(), kindName(k.kind),
                describeValues(k).c_str(), help.c_str());
  }
}

namespace {

void printStats(const RenderStats& s, int width, int height) {
  using ull = unsigned long long;
  const ull pixels = ull(width) * ull(height);
  std::printf("rays: primary %llu of %llu pixels, shadow %llu, reflection %llu\n",
              ull(s.primaryRays), pixels, ull(s.shadowRays), ull(s.reflectionRays));
  std::printf("tests: ray/object %llu, ray/bound %llu\n", ull(s.objectTests), ull(s.boundTests));
  std::printf("shadows: %llu of %llu shadow rays blocked; cache: %llu hits, %llu cache tests\n",
              ull(s.shadowBlocked), ull(s.shadowRays), ull(s.shadowCacheHits),
              ull(s.shadowCacheTests));
  std::printf("pixels: %llu skipped (skip pixels), %llu filled (sub-sampling)\n",
              ull(s.skippedPixels), ull(s.filledPixels));
  std::printf("objects: %llu culled from primary rays, %llu beyond every light\n",
              ull(s.culledObjects), ull(s.unlitObjects));
}

void printExplain(const Analysis& a) {
  std::printf("skipped (cannot change the image):\n");
  if (a.skipped.empty()) std::printf("  nothing\n");
  for (const std::string& s : a.skipped) std::printf("  - %s\n", s.c_str());
  std::printf("switches that do not apply here:\n");
  if (a.notApplicable.empty()) std::printf("  none\n");
  for (const std::string& s : a.notApplicable) std::printf("  - %s\n", s.c_str());
}

nlohmann::json statsJson(const RenderStats& s) {
  return {{"primary_rays", s.primaryRays},
          {"shadow_rays", s.shadowRays},
          {"reflection_rays", s.reflectionRays},
          {"object_tests", s.objectTests},
          {"bound_tests", s.boundTests},
          {"shadow_blocked", s.shadowBlocked},
          {"shadow_cache_hits", s.shadowCacheHits},
          {"shadow_cache_tests", s.shadowCacheTests},
          {"skipped_pixels", s.skippedPixels},
          {"filled_pixels", s.filledPixels},
          {"culled_objects", s.culledObjects},
          {"unlit_objects", s.unlitObjects},
          {"non_finite_pixels", s.nonFinite}};
}

const std::vector<std::pair<const char*, double FrameProfile::*>> kProfileParts = {
    {"setup", &FrameProfile::setup},     {"primary", &FrameProfile::primary},
    {"shadow", &FrameProfile::shadow},   {"reflection", &FrameProfile::reflection},
    {"shading", &FrameProfile::shading}, {"output", &FrameProfile::output}};

nlohmann::json profileJson(const FrameProfile& p) {
  nlohmann::json j = {{"total_ms", p.total}};
  for (const auto& [name, part] : kProfileParts) j[std::string(name) + "_ms"] = p.*part;
  return j;
}

void printProfile(const FrameProfile& p) {
  std::printf("profile: frame %.3f ms =", p.total);
  for (const auto& [name, part] : kProfileParts)
    std::printf(" %s %.3f (%.1f%%)%s", name, p.*part,
                p.total > 0 ? 100.0 * (p.*part) / p.total : 0.0,
                part == kProfileParts.back().second ? "\n" : " +");
}

void printJson(const RenderRequest& o, const Pipeline& pipeline, const RenderStats& st,
               const std::vector<double>& ms, const FrameProfile* profile) {
  const RenderOptions& settings = pipeline.settings();
  nlohmann::json j = {{"input", o.input},
                      {"output", o.output},
                      {"width", settings.width},
                      {"height", settings.height},
                      {"backend", pipeline.backend().name()},
                      {"frames_ms", ms},
                      {"median_ms", median(ms)}};
  if (o.stats) j["stats"] = statsJson(st);
  if (profile) j["profile"] = profileJson(*profile);
  if (o.explain)
    j["explain"] = {{"skipped", pipeline.analysis().skipped},
                    {"not_applicable", pipeline.analysis().notApplicable}};
  std::printf("%s\n", j.dump(2).c_str());
}

void printSummary(const RenderRequest& o, const Pipeline& pipeline, const RenderStats& st,
                  const std::vector<double>& ms) {
  const RenderOptions& settings = pipeline.settings();
  const auto [lo, hi] = std::minmax_element(ms.begin(), ms.end());
  std::printf("%s: %dx%d, backend %s, %.2f ms", o.input.c_str(), settings.width, settings.height,
              pipeline.backend().name().c_str(), median(ms));
  if (o.repeat > 1) std::printf(" (median of %d, min %.2f, max %.2f)", o.repeat, *lo, *hi);
  std::printf(" -> %s\n", o.output.c_str());
  if (o.stats) printStats(st, settings.width, settings.height);
}

}  // namespace

uint64_t renderFrames(const Scene& scene, const Config& config, const RenderRequest& o) {
  Pipeline pipeline(scene, config);
  pipeline.setProfiling(o.profile);
  if (o.explain && !o.json) printExplain(pipeline.analysis());
  RenderStats st;
  Image img;
  std::vector<double> ms;
  std::vector<RenderStats> frames;  // for --profile: the median frame's split
  const util::Progress progress = util::stderrProgress("render");
  double elapsed = 0.0;
  FrameControl control;
  control.cancel = util::interruptFlag();  // Ctrl-C: the frame stops at its next tile, no file
  for (int i = 0; i < o.repeat; ++i) {
    img = pipeline.render(&st, control);
    util::checkInterrupt();
    ms.push_back(st.seconds * 1e3);
    if (o.profile) frames.push_back(st);
    elapsed += st.seconds;
    if (o.repeat > 1 && !o.quiet) progress.report(o.input, i + 1, o.repeat, elapsed);
  }
  const auto w0 = std::chrono::steady_clock::now();
  writeImage(img, o.output);
  const double writeSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  FrameProfile profile;
  if (o.profile) {  // the frame of median time (the upper middle one of an even count)
    std::vector<size_t> order(frames.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ms[a] < ms[b]; });
    profile = frameProfile(frames[order[order.size() / 2]], writeSeconds);
  }
  if (o.json)
    printJson(o, pipeline, st, ms, o.profile ? &profile : nullptr);
  else
    printSummary(o, pipeline, st, ms);
  if (o.profile && !o.json) printProfile(profile);
  return st.nonFinite;
}

}  // namespace tt
