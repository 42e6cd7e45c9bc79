// A CI matrix's share of the work: shard K of N takes the items whose index (in the full, ordered
// list) is K-1 modulo N, so N jobs given 1/N .. N/N cover every item exactly once. Standard
// library only.
#pragma once

#include <cstddef>
#include <string>

namespace tt::util {

struct Shard {
  int k = 1, n = 1;  // 1 <= k <= n
  bool takes(size_t index) const { return int(index % size_t(n)) == k - 1; }
  bool whole() const { return n == 1; }
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
};

// "K/N" with whole numbers 1 <= K <= N. Throws std::invalid_argument saying what is wrong.
Shard parseShard(const std::string& text);

}  // namespace tt::util
