#include "bench/harness.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "core/error.h"
#include "render/camera.h"
#include "render/pipeline.h"
#include "util/interrupt.h"

namespace tt::bench {

void runInterleaved(std::vector<Cell>& cells, int runs, int warmup, const util::Progress* progress,
                    bool orbit) {
  std::vector<std::unique_ptr<Pipeline>> live(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    Cell& c = cells[i];
    try {
      live[i] = std::make_unique<Pipeline>(*c.scene, c.config);
      c.buildMs = live[i]->buildMs();
    } catch (const InputError& e) {
      c.setupError = e.what();
    }
  }
  int active = 0;
  for (const auto& l : live) active += l ? 1 : 0;
  const int total = active * (runs + warmup);
  int done = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < warmup + runs; ++round) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (!live[i]) continue;
      Cell& c = cells[i];
      RenderStats st;
      const float angle = orbit ? 6.28318531f * float(std::max(0, round - warmup)) / float(runs) : 0.0f;
      FrameControl control;
      control.cancel = util::interruptFlag();  // Ctrl-C: the frame stops at its next tile
      Image img = live[i]->render(orbitCamera(c.scene->camera, angle), &st, control);
      util::checkInterrupt();
      if (round == 0) c.image = std::move(img);
      if (round >= warmup) {
        c.ms.push_back(st.seconds * 1e3);
        c.stats = st;
      }
      ++done;
      if (progress && progress->report)
        progress->report(c.label + (round < warmup ? " (warm-up)" : ""), done, total,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  }
}

}  // namespace tt::bench
