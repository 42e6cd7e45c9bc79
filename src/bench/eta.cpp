#include "bench/eta.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "bench/budget.h"

namespace tt::bench {

void CostModel::measured(const CellCost& cell, double seconds) {
  done_.push_back({cell, seconds});
}

void CostModel::series(int64_t pixels, const std::string& backend, std::vector<double>& xs,
                       std::vector<double>& ys) const {
  std::map<int, std::pair<double, int>> sum;  // spheres -> (seconds, cells)
  for (const Done& d : done_)
    if (d.cell.pixels == pixels && (backend.empty() || d.cell.backend == backend)) {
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
  series(pixels, cell.backend, xs, ys);
  if (xs.empty()) series(pixels, "", xs, ys);
  return predictMs(xs, ys, std::max(1, cell.spheres));
}

double CostModel::predict(const CellCost& cell) const {
  int64_t largest = 0;  // the largest resolution measured, for one not measured yet
  for (const Done& d : done_) {
    if (d.cell.pixels == cell.pixels) return predictAt(cell.pixels, cell);
    largest = std::max(largest, d.cell.pixels);
  }
  if (largest == 0) return 1.0;
  return predictAt(largest, cell) * double(cell.pixels) / double(largest);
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
