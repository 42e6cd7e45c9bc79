// bench --budget's estimate of the time left (issue 22). Counting frames was off by 4x: a cell of
// 1e6 spheres at 1920x1080 costs a thousand times one of 10 spheres at 320x240. Every cell still to
// run is predicted from the cells measured: the same resolution (same backend if it ran), a power
// law in the sphere count through the two largest measured; a resolution not yet measured scales
// the largest one measured by its pixels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tt::bench {

struct CellCost {
  std::string backend;
  int spheres = 0;
  int64_t pixels = 0;
};

class CostModel {
 public:
  void measured(const CellCost& cell, double seconds);
  // Seconds `cell` is expected to take; 1 s before anything was measured.
  double predict(const CellCost& cell) const;
  // Seconds left: the cells to run predicted, less what the one running has spent already.
  double left(const std::vector<CellCost>& toRun, double spentOnFirst) const;

 private:
  struct Done {
    CellCost cell;
    double seconds = 0.0;
  };
  // (spheres, seconds) of the cells at `pixels` (one backend, or every one when empty),
  // sphere counts ascending, repeated counts averaged.
  void series(int64_t pixels, const std::string& backend, std::vector<double>& xs,
              std::vector<double>& ys) const;
  double predictAt(int64_t pixels, const CellCost& cell) const;  // from the cells at `pixels`
  std::vector<Done> done_;
};

}  // namespace tt::bench
