// The timing harness: variants built once and rendered in interleaved rounds (A B A B ... so
// machine drift hits every variant alike).
#pragma once

#include <string>
#include <vector>

#include "core/image.h"
#include "render/renderer.h"
#include "scene/config.h"
#include "scene/scene.h"
#include "util/progress.h"

namespace tt::bench {

// A scene rendered with one config (backend + switches). Built once, rendered many times.
struct Cell {
  std::string label;  // for the progress line
  const Scene* scene = nullptr;
  Config config;
  // filled by runInterleaved
  std::string setupError;  // InputError from building its Pipeline: the cell is skipped
  std::vector<double> ms;  // timed frames, in run order
  RenderStats stats;       // counters of the last frame (times excluded)
  Image image;             // the first frame
  double buildMs = 0.0;    // backend construction
};

// Renders every cell `warmup` times, then `runs` rounds of one frame per cell in order
// (A B C A B C ...). A cell whose setup throws InputError keeps the message and is skipped.
// A signal (util/interrupt.h) stops the frame in flight and throws util::Interrupted.
// With `orbit`, timed run i sees the scene's camera turned by 2 pi i / runs about its target
// (orbitCamera): the moving-camera case, every per-frame optimization recomputed each frame. The
// warm-up frames and the kept image use the scene's camera.
void runInterleaved(std::vector<Cell>& cells, int runs, int warmup, const util::Progress* progress,
                    bool orbit = false);

}  // namespace tt::bench
