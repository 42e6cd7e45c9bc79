// view --budget MS (issue 22): the viewer holds a frame budget by walking the quality ladder that
// bench --budget measures (scene/ladder.h): rung 0 is the fastest lossless preset (fast), the
// others its lossy rungs in order of the error measured at start-up (mean FLIP against rung 0 at
// the home camera). RungPicker decides, from the last frames' times, which rung the next frame
// renders; it is pure, so tests drive it with injected times.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "scene/ladder.h"
#include "view/benchmark.h"
#include "view/frame_loop.h"

namespace tt::view {

class RungPicker {
 public:
  RungPicker(double budgetMs, int rungs) : budget_(budgetMs), known_(size_t(rungs), Known{}) {}
  // After a frame rendered at `renderedRung` that took `ms`, the camera moving or not since the
  // frame before, at `now` seconds: the rung of the next frame. While the camera moves: a rung
  // lossier when the last frames' median is over budget, one back when it is under half of it
  // and the rung above was not over 90% of it in the last 5 s; at most one change a second. At
  // rest (0.5 s still) the next frames refine to rung 0, lossless, as the thesis's sub-sampling
  // did; moving again resumes the rung it held.
  int frame(int renderedRung, double ms, bool moving, double now);
  int rung() const { return resting_ ? 0 : rung_; }  // what the next frame renders
  int movingRung() const { return rung_; }
  bool resting() const { return resting_; }

 private:
  struct Known {
    double ms = -1.0, at = -1e9;  // the median last measured at this rung, and when
  };
  double budget_;
  std::vector<Known> known_;
  std::vector<double> recent_;  // frames at rung_ since it was picked (last 3)
  int rung_ = 0;
  double lastChange_ = -1e9, stillSince_ = -1.0;
  bool resting_ = false;
};

// The ladder the viewer walks: rung 0 preset fast, then each lossy rung on top of it, ordered by
// its mean FLIP against rung 0 rendered from `loop`'s model at the home camera (a progress note
// says so: one frame per rung).
std::vector<Rung> measuredLadder(FrameLoop& loop);

// The switches that put `rung` on the loop's model: every key any rung of `ladder` sets, to this
// rung's value or the model's own.
std::vector<std::pair<std::string, std::string>> rungSwitches(const std::vector<Rung>& ladder,
                                                              size_t rung,
                                                              const Config& modelConfig);

// "budget 16.7 ms: rung 3/13 fast+sub8 (F0.012 vs lossless), 12.31 ms": a frame rendered at `rung`.
std::string budgetLine(double budgetMs, const std::vector<Rung>& ladder, int rung, double ms);

// --headless --budget MS: `frames` frames along `path`, each at the rung the picker chose, one
// budgetLine a frame on stdout. The picker's clock is the sum of the frame times, so the rungs are
// a function of the frames' times alone. Returns the rung of each frame, in order.
std::vector<int> runBudgetHeadless(FrameLoop& loop, double budgetMs, int frames,
                                   const CameraPath& path);

}  // namespace tt::view
