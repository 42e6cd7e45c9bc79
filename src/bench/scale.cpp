#include "bench/scale.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "bench/harness.h"
#include "bench/plot.h"
#include "core/error.h"
#include "metrics/statistics.h"
#include "scene/random_scene.h"

namespace tt::bench {

double growthExponent(const std::vector<double>& x, const std::vector<double>& y) {
  return plot::fitPowerLaw(x, y).exponent;
}

double vmKb(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::strtod(line.c_str() + key.size(), nullptr);
  return 0.0;
}

ScalePoint measureScalePoint(int n, int lights, uint64_t seed, const std::string& backend,
                             const Config& config, int runs, int warmup) {
  ScalePoint p;
  p.n = n;
  p.backend = backend;
  p.startRssMb = vmKb("VmRSS") / 1024.0;
  const Scene scene = makeRandomScene(n, lights, seed);
  std::vector<Cell> cells(1);
  cells[0].label = std::to_string(n) + " spheres " + backend;
  cells[0].scene = &scene;
  cells[0].config = config;
  cells[0].config.setBackend(backend, "--backends");
  runInterleaved(cells, runs, warmup, nullptr);
  if (!cells[0].setupError.empty()) throw InputError(cells[0].setupError);
  p.medianMs = median(cells[0].ms);
  p.minMs = *std::min_element(cells[0].ms.begin(), cells[0].ms.end());
  p.maxMs = *std::max_element(cells[0].ms.begin(), cells[0].ms.end());
  p.buildMs = cells[0].buildMs;
  p.peakRssMb = vmKb("VmHWM") / 1024.0;
  return p;
}

}  // namespace tt::bench
