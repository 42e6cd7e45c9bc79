#include "metrics/statistics.h"

#include <algorithm>
#include <limits>

namespace tt {

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double pairedSpeedup(const std::vector<double>& opt, const std::vector<double>& base) {
  std::vector<double> r;
  for (size_t i = 0; i < std::min(opt.size(), base.size()); ++i)
    if (base[i] > 0) r.push_back(opt[i] / base[i]);
  return r.empty() ? kNaN : 1.0 - median(r);
}

std::vector<size_t> paretoFront(const std::vector<std::pair<double, double>>& pts) {
  std::vector<size_t> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return pts[a].first != pts[b].first ? pts[a].first < pts[b].first : pts[a].second < pts[b].second;
  });
  std::vector<size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i : idx)
    if (pts[i].second < best) {
      front.push_back(i);
      best = pts[i].second;
    }
  return front;
}

}  // namespace tt
