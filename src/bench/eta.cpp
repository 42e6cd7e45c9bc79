#include "bench/eta.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tt::bench {

void CostModel::measured(const CellCost& cell, double seconds) {
  if (!cell.skipped) done_.push_back({cell, seconds});
}

double CostModel::meanAt(int64_t pixels, const std::string& backend) const {
  double sum = 0.0;
  int n = 0;
  for (const Done& d : done_)
    if (d.cell.pixels == pixels && (backend.empty() || d.cell.backend == backend))
      sum += d.seconds, ++n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double CostModel::predict(const CellCost& cell) const {
  if (cell.skipped) return 0.0;
  if (done_.empty()) return 1.0;
  for (const std::string& b : {cell.backend, std::string()})
    if (const double m = meanAt(cell.pixels, b); std::isfinite(m)) return m;
  int64_t largest = 0;  // a resolution not measured yet: the largest one measured, by pixels
  for (const Done& d : done_) largest = std::max(largest, d.cell.pixels);
  for (const std::string& b : {cell.backend, std::string()})
    if (const double m = meanAt(largest, b); std::isfinite(m))
      return m * double(cell.pixels) / double(largest);
  return 1.0;
}

double CostModel::left(const std::vector<CellCost>& cells, size_t from, double spentOnFirst) const {
  double s = 0.0;
  for (size_t i = from; i < cells.size(); ++i) {
    const double p = predict(cells[i]);
    s += i == from ? std::max(0.0, p - spentOnFirst) : p;
  }
  return s;
}

}  // namespace tt::bench
