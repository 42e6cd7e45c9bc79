#include "bench/eta.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tt::bench {

namespace {
constexpr double kScalableBuildS = 1e-3;  // a build this long is work, not overhead,
constexpr int kScalableSpheres = 1000;    // and so is one of this many spheres
}  // namespace

void CostModel::measured(const CellCost& cell, const CellSpent& spent) {
  if (!cell.skipped) done_.push_back({cell, spent});
}

double CostModel::meanAt(int64_t pixels, const std::string& backend, int spheres) const {
  const auto far = [spheres](const Done& d) {  // how unlike `spheres` the cell's scene is
    return std::abs(std::log(double(std::max(1, d.cell.spheres)) / std::max(1, spheres)));
  };
  const auto matches = [&](const Done& d) {
    return d.cell.pixels == pixels && (backend.empty() || d.cell.backend == backend);
  };
  double nearest = std::numeric_limits<double>::infinity();
  for (const Done& d : done_)
    if (matches(d)) nearest = std::min(nearest, far(d));
  double sum = 0.0;
  int n = 0;
  for (const Done& d : done_)
    if (matches(d) && far(d) == nearest) sum += d.frameSeconds(), ++n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double CostModel::framesOf(const CellCost& cell) const {
  for (const std::string& b : {cell.backend, std::string()})
    if (const double m = meanAt(cell.pixels, b, cell.spheres); std::isfinite(m))
      return std::max(0.0, m);
  int64_t largest = 0;  // a resolution not measured yet: the largest one measured, by pixels
  for (const Done& d : done_) largest = std::max(largest, d.cell.pixels);
  for (const std::string& b : {cell.backend, std::string()})
    if (const double m = meanAt(largest, b, cell.spheres); std::isfinite(m))
      return std::max(0.0, m) * double(cell.pixels) / double(largest);
  return 1.0;
}

double CostModel::buildsOf(const CellCost& cell) const {
  const Done* like = nullptr;     // the last cell at this resolution on this backend
  const Done* largest = nullptr;  // this backend's largest scene with builds worth scaling
  for (const Done& d : done_) {
    if (d.cell.backend != cell.backend) continue;
    if (d.cell.pixels == cell.pixels) like = &d;
    const bool scalable =
        d.spent.builds > 0 && (d.cell.spheres >= kScalableSpheres ||
                               d.spent.buildSeconds >= kScalableBuildS * d.spent.builds);
    if (scalable && (!largest || d.cell.spheres >= largest->cell.spheres)) largest = &d;
  }
  if (!largest) return 0.0;
  const int builds = like ? like->spent.builds : largest->spent.builds;
  const double each = largest->spent.buildSeconds / largest->spent.builds;
  return builds * each * std::max(1.0, double(cell.spheres) / largest->cell.spheres);
}

double CostModel::predict(const CellCost& cell) const {
  if (cell.skipped) return 0.0;
  if (done_.empty()) return 1.0;
  return framesOf(cell) + buildsOf(cell);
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
