// How much memory this process may still take: for refusing a hopeless size before allocating,
// and for naming the numbers when an allocation fails.
#pragma once

#include <cstdint>
#include <string>

namespace tt::util {

// Bytes this process may still allocate: the lower of its address-space limit (ulimit -v) less
// what it maps now, and the machine's MemAvailable. UINT64_MAX when neither is known.
uint64_t memoryHeadroom();

// "1234 MB" (rounded up), "unknown" for UINT64_MAX.
std::string megabytes(uint64_t bytes);

}  // namespace tt::util
