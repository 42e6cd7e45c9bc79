// bench --budget's estimate of the time left (issue 22). Counting frames was off by 4x. What a
// cell costs, measured on the default sweep (reference/budget/budget.json): its resolution and
// its place among the backends (the first one renders the truth and the lossy rungs' errors), and
// hardly its sphere count, since the search stops timing whatever is far over budget. So a cell
// still to run costs the mean of the cells measured at its resolution on its backend (any
// backend's before its own ran; a resolution not yet measured: the largest one measured, scaled
// by pixels), and one the driver will skip (predicted far over budget) costs nothing.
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

class CostModel {
 public:
  void measured(const CellCost& cell, double seconds);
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
    double seconds = 0.0;
  };
  // The mean seconds of the measured cells at `pixels` (of `backend` unless empty); NaN if none.
  double meanAt(int64_t pixels, const std::string& backend) const;
  std::vector<Done> done_;
};

}  // namespace tt::bench
