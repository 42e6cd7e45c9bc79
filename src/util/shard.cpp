#include "util/shard.h"

#include <stdexcept>

#include "util/strings.h"

namespace tt::util {

Shard parseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const auto k = parseUnsigned(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parseUnsigned(text.substr(slash + 1));
  if (!k || !n)
    throw std::invalid_argument("needs K/N (shard K of N, e.g. 1/4), got '" + text + "'");
  if (*n < 1 || *n > 100000)
    throw std::invalid_argument("N must be 1 to 100000, got '" + text + "'");
  if (*k < 1 || *k > *n) throw std::invalid_argument("K must be 1 to N, got '" + text + "'");
  return Shard{int(*k), int(*n)};
}

}  // namespace tt::util
