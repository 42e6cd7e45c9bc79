// The statistics of timed runs that bench, its gate, frame budgets and the viewer's benchmark
// share.
#pragma once

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace tt {

// A value not measured (or not defined): NaN.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// NaN when `v` is empty.
double median(std::vector<double> v);
// Thesis form 1 - opt/base, from the median of the per-round ratios opt[i]/base[i].
double pairedSpeedup(const std::vector<double>& opt, const std::vector<double>& base);
// Indices of the points not dominated by another (lower-or-equal x and y, one strictly lower),
// sorted by x: the Pareto front of time against error.
std::vector<size_t> paretoFront(const std::vector<std::pair<double, double>>& points);

}  // namespace tt
