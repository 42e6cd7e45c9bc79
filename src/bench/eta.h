// bench --budget's estimate of the time left (issue 22). Counting frames was off by 4x: a cell of
// 1e6 spheres at 1920x1080 costs a thousand times one of 10 spheres at 320x240. Every cell still to
// run is predicted from the cells measured of its kind (the thesis scenes; the generated ones) at
// its resolution, its backend's if it ran: a power law in the sphere count through the two largest
// measured. A generated scene before any was measured costs what the thesis scenes did; a
// resolution not yet measured scales the largest one measured by its pixels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tt::bench {

struct CellCost {
  std::string backend;
  int spheres = 0;
  int64_t pixels = 0;
  bool generated = false;  // N random spheres (bench --budget --spheres), not a scene file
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
  // (spheres, seconds) of the cells like `cell` at `pixels` (its backend's only when `sameBackend`),
  // sphere counts ascending, repeated counts averaged.
  void series(int64_t pixels, const CellCost& cell, bool sameBackend, std::vector<double>& xs,
              std::vector<double>& ys) const;
  double predictAt(int64_t pixels, const CellCost& cell) const;  // NaN: nothing like it at `pixels`
  std::vector<Done> done_;
};

// y at x from points (xs ascending): a power law through the last two, its exponent clamped to
// [0, 1.5]; the square root from one point. NaN without points.
double powerLawFrom(const std::vector<double>& xs, const std::vector<double>& ys, double x);

}  // namespace tt::bench
