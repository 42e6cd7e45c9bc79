#include "view/benchmark.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "metrics/statistics.h"
#include "render/camera.h"
#include "view/camera_control.h"
#include "view/compose.h"

namespace tt::view {

static std::vector<Camera> readPathFile(const std::string& path, const Camera& home) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot read the camera path");
  std::vector<Camera> cams;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    Camera c = home;
    std::string rest;
    if (!(words >> c.eye.x)) continue;
    if (!(words >> c.eye.y >> c.eye.z >> c.target.x >> c.target.y >> c.target.z) || (words >> rest))
      throw std::invalid_argument(path + ":" + std::to_string(no) +
                                  ": need 'eye.x eye.y eye.z target.x target.y target.z'");
    cams.push_back(c);
  }
  if (cams.empty()) throw std::invalid_argument(path + ": no camera in the path file");
  return cams;
}

CameraPath::CameraPath(const std::string& spec, const Camera& home) : name_(spec), home_(home) {
  if (spec == "orbit") orbit_ = true;
  else if (spec != "static") cameras_ = readPathFile(spec, home);
}

Camera CameraPath::at(int frame, int frames) const {
  if (orbit_) return orbitCamera(home_, 6.28318531f * float(frame) / float(std::max(frames, 1)));
  if (!cameras_.empty()) return cameras_[size_t(frame) % cameras_.size()];
  return home_;
}

static uint64_t rays(const RenderStats& s) { return s.primaryRays + s.shadowRays + s.reflectionRays; }

static Frame renderAt(FrameLoop& loop, const Camera& cam) {
  loop.controller().set(cam);
  loop.request();
  std::optional<Frame> f = loop.wait();
  if (!f) throw std::runtime_error("benchmark: the frame did not finish");
  return std::move(*f);
}

static std::string jsonText(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

BenchmarkResult runBenchmark(FrameLoop& loop, int warmup, int frames, const CameraPath& path) {
  BenchmarkResult r;
  const Pipeline& a = *loop.model()->a;
  r.scene = loop.spec().input;
  r.backend = a.backend().name();
  if (loop.model()->b) r.backend += " vs " + loop.model()->b->backend().name();
  if (!loop.spec().comparePreset.empty()) r.backend += " + preset " + loop.spec().comparePreset;
  r.path = path.name();
  r.width = a.settings().width, r.height = a.settings().height;
  r.warmup = warmup, r.frames = frames;
  for (int i = 0; i < warmup; ++i) renderAt(loop, path.at(0, frames));
  uint64_t totalRays = 0;
  double totalSeconds = 0;
  for (int i = 0; i < frames; ++i) {
    const Frame f = renderAt(loop, path.at(i, frames));
    r.ms.push_back(f.msA());
    if (f.model->b) r.msB.push_back(f.msB());
    totalRays += rays(f.statsA);
    r.total.add(f.statsA);
    totalSeconds += f.statsA.seconds;
  }
  loop.controller().reset();
  r.minMs = *std::min_element(r.ms.begin(), r.ms.end());
  r.maxMs = *std::max_element(r.ms.begin(), r.ms.end());
  r.medianMs = median(r.ms);
  r.fps = 1000.0 / r.medianMs;
  r.mraysPerS = totalSeconds > 0 ? double(totalRays) / totalSeconds * 1e-6 : 0.0;
  if (!r.msB.empty()) r.medianMsB = median(r.msB);
  return r;
}

std::string benchmarkText(const BenchmarkResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "benchmark: %s, %dx%d, backend %s, path %s, %d warm-up + %d frames\n"
                "frame: min %.2f ms, median %.2f ms, max %.2f ms; %.1f fps; %.2f Mrays/s\n",
                r.scene.c_str(), r.width, r.height, r.backend.c_str(), r.path.c_str(), r.warmup, r.frames,
                r.minMs, r.medianMs, r.maxMs, r.fps, r.mraysPerS);
  std::string out = buf;
  const TimeSplit t = timeSplit(r.total);
  std::snprintf(buf, sizeof buf,
                "CPU time: primary %.1f%%, shadow %.1f%%, reflection %.1f%%, shading+rest %.1f%%\n",
                t.primary, t.shadow, t.reflection, t.rest);
  out += buf;
  if (r.msB.empty()) return out;
  std::snprintf(buf, sizeof buf, "B: median %.2f ms; A/B time ratio %.3f\n", r.medianMsB,
                r.medianMs / r.medianMsB);
  return out + buf;
}

std::string benchmarkJson(const BenchmarkResult& r) {
  std::ostringstream o;
  o.precision(6);
  o << "{\"scene\": " << jsonText(r.scene) << ", \"backend\": " << jsonText(r.backend)
    << ", \"path\": " << jsonText(r.path) << ", \"width\": " << r.width << ", \"height\": " << r.height
    << ", \"warmup\": " << r.warmup
    << ", \"frames\": " << r.frames << ", \"min_ms\": " << r.minMs << ", \"median_ms\": " << r.medianMs
    << ", \"max_ms\": " << r.maxMs << ", \"fps\": " << r.fps << ", \"mrays_per_s\": " << r.mraysPerS;
  if (!r.msB.empty()) o << ", \"median_ms_b\": " << r.medianMsB;
  const TimeSplit t = timeSplit(r.total);
  o << ", \"cpu_percent\": {\"primary\": " << t.primary << ", \"shadow\": " << t.shadow
    << ", \"reflection\": " << t.reflection << ", \"rest\": " << t.rest << "}";
  o << ", \"ms\": [";
  for (size_t i = 0; i < r.ms.size(); ++i) o << (i ? ", " : "") << r.ms[i];
  o << "]}\n";
  return o.str();
}

}  // namespace tt::view
