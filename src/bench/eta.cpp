#include "bench/eta.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace tt::bench {

double powerLawFrom(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  const size_t n = std::min(xs.size(), ys.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double k = 0.5;
  if (n >= 2 && xs[n - 1] != xs[n - 2])
    k = std::clamp(std::log(ys[n - 1] / ys[n - 2]) / std::log(xs[n - 1] / xs[n - 2]), 0.0, 1.5);
  return ys[n - 1] * std::pow(x / xs[n - 1], k);
}

void CostModel::measured(const CellCost& cell, double seconds) { done_.push_back({cell, seconds}); }

void CostModel::series(int64_t pixels, const CellCost& cell, bool sameBackend, std::vector<double>& xs,
                       std::vector<double>& ys) const {
  std::map<int, std::pair<double, int>> sum;  // spheres -> (seconds, cells)
  for (const Done& d : done_)
    if (d.cell.pixels == pixels && d.cell.generated == cell.generated &&
        (!sameBackend || d.cell.backend == cell.backend)) {
      auto& [s, n] = sum[d.cell.spheres];
      s += d.seconds, ++n;
    }
  xs.clear(), ys.clear();
  for (const auto& [spheres, sn] : sum) {
    xs.push_back(std::max(1, spheres));
    ys.push_back(std::max(1e-3, sn.first / sn.second));
  }
}

double CostModel::predictAt(int64_t pixels, const CellCost& cell) const {
  std::vector<double> xs, ys;
  for (bool sameBackend : {true, false}) {
    series(pixels, cell, sameBackend, xs, ys);
    if (!xs.empty()) return powerLawFrom(xs, ys, std::max(1, cell.spheres));
  }
  if (!cell.generated) return std::numeric_limits<double>::quiet_NaN();
  CellCost asScene = cell;  // no generated scene measured yet: the thesis scenes' mean
  asScene.generated = false;
  for (bool sameBackend : {true, false}) {
    series(pixels, asScene, sameBackend, xs, ys);
    double sum = 0.0;
    for (double y : ys) sum += y;
    if (!ys.empty()) return sum / double(ys.size());
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double CostModel::predict(const CellCost& cell) const {
  int64_t largest = 0;  // the largest resolution measured, for one not measured yet
  for (const Done& d : done_) largest = std::max(largest, d.cell.pixels);
  if (largest == 0) return 1.0;
  const double here = predictAt(cell.pixels, cell);
  if (std::isfinite(here)) return here;
  const double there = predictAt(largest, cell);
  return std::isfinite(there) ? there * double(cell.pixels) / double(largest) : 1.0;
}

double CostModel::left(const std::vector<CellCost>& toRun, double spentOnFirst) const {
  double s = 0.0;
  for (size_t i = 0; i < toRun.size(); ++i) {
    const double p = predict(toRun[i]);
    s += i == 0 ? std::max(0.0, p - spentOnFirst) : p;
  }
  return s;
}

}  // namespace tt::bench
