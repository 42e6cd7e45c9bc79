// bench --budget's estimate of the time left (issue 22). Counting frames was off by 4x. What a
// cell costs, measured on the default sweep (reference/budget/budget.json), is two parts:
// - its frames: set by its resolution and its place among the backends (the first one renders
//   the truth), less by its sphere count, since the search stops timing whatever is far over
//   budget. A cell still to run spends the mean of the cells measured at its resolution on its
//   backend whose sphere count is nearest its own (any backend's before its own ran; a
//   resolution not measured yet: the largest one measured, scaled by pixels);
// - its pipeline builds, which grow with N (1e6 spheres: 0.3-1.3 s each, a third of the 1e6
//   cells' time): as many as the last cell at its resolution on its backend made, each taking
//   what its backend's largest scene took per build, scaled up by spheres. Builds under 1 ms of
//   scenes under 1000 spheres are fixed overhead and say nothing about growth: not scaled.
// A cell the driver will skip (predicted far over budget) costs nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tt::bench {

struct CellCost {
  std::string backend;
  int spheres = 0;
  int64_t pixels = 0;
  bool skipped = false;  // the driver's prediction: it will not be measured
};

struct CellSpent {  // what a measured cell took
  double seconds = 0.0;
  int builds = 0;             // pipelines built
  double buildSeconds = 0.0;  // their total
};

class CostModel {
 public:
  void measured(const CellCost& cell, const CellSpent& spent);
  // Seconds `cell` is expected to take; 1 s before anything was measured.
  double predict(const CellCost& cell) const;
  // Seconds left: the cells to run predicted, less what the one running has spent already.
  double left(const std::vector<CellCost>& toRun, double spentOnFirst) const {
    return left(toRun, 0, spentOnFirst);
  }
  // The same for cells[from..] (the driver's whole order, no copy).
  double left(const std::vector<CellCost>& cells, size_t from, double spentOnFirst) const;

 private:
  struct Done {
    CellCost cell;
    CellSpent spent;
    double frameSeconds() const { return spent.seconds - spent.buildSeconds; }
  };
  double framesOf(const CellCost& cell) const;
  double buildsOf(const CellCost& cell) const;
  // The mean frame seconds of the measured cells at `pixels` (of `backend` unless empty) whose
  // sphere count is nearest `spheres` (by ratio); NaN if none.
  double meanAt(int64_t pixels, const std::string& backend, int spheres) const;
  std::vector<Done> done_;
};

}  // namespace tt::bench
