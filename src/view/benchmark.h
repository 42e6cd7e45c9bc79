// --benchmark N M (Embree's tutorials' convention): N warm-up frames, then M timed frames through
// the frame loop, the camera following a path (static, orbit, or a file of cameras), and the
// summary: min / median / max ms per frame, fps and Mrays/s, as text or JSON. --headless and the
// frame loop without a window share it.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"
#include "view/frame_loop.h"

namespace tt::view {

// "static" (the file's camera), "orbit" (one turn about the target over the timed frames) or a
// file with one camera a line: "eye.x eye.y eye.z target.x target.y target.z" ('#' comments).
// Throws std::invalid_argument naming file:line on a bad file.
class CameraPath {
 public:
  CameraPath(const std::string& spec, const Camera& home);
  Camera at(int frame, int frames) const;  // frame in [0, frames)
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Camera home_;
  std::vector<Camera> cameras_;  // from a file
  bool orbit_ = false;
};

struct BenchmarkResult {
  std::string scene, backend, path;
  int width = 0, height = 0, warmup = 0, frames = 0;
  std::vector<double> ms;  // A's frame times of the timed frames
  double minMs = 0, medianMs = 0, maxMs = 0, fps = 0, mraysPerS = 0;
  RenderStats total;        // the timed frames' counters and times, summed
  std::vector<double> msB;  // comparing: B's
  double medianMsB = 0;
};

BenchmarkResult runBenchmark(FrameLoop& loop, int warmup, int frames, const CameraPath& path);
std::string benchmarkText(const BenchmarkResult& r);
std::string benchmarkJson(const BenchmarkResult& r);

}  // namespace tt::view
