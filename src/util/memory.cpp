#include "util/memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

namespace tt::util {

namespace {

constexpr uint64_t kUnknown = std::numeric_limits<uint64_t>::max();

// The address space this process maps now (/proc/self/statm's first field, in pages).
uint64_t mappedBytes() {
  std::ifstream f("/proc/self/statm");
  uint64_t pages = 0;
  if (!(f >> pages)) return 0;
  return pages * uint64_t(sysconf(_SC_PAGESIZE));
}

uint64_t memAvailable() {
  std::ifstream f("/proc/meminfo");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream in(line.substr(13));
    uint64_t kb = 0;
    if (in >> kb) return kb * 1024;
  }
  return kUnknown;
}

}  // namespace

uint64_t memoryHeadroom() {
  uint64_t headroom = memAvailable();
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const uint64_t cap = uint64_t(limit.rlim_cur), used = mappedBytes();
    headroom = std::min(headroom, cap > used ? cap - used : 0);
  }
  return headroom;
}

std::string megabytes(uint64_t bytes) {
  if (bytes == kUnknown) return "unknown";
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB";
}

}  // namespace tt::util
