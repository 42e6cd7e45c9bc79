// The BVH build's parallelism (src/backends/thesis internals): loops over ranges, reductions in
// chunk order, two-way forks, and arrays left unset for them to fill.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

#ifndef TT_TSAN
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#endif

#include "backends/thesis/bvh_build.h"

namespace tt::bvh {

constexpr uint32_t kGrain = 1u << 14;  // spheres per task of a parallel loop

// The build's parallelism, as render/parallel.h does it: TBB, and in the ThreadSanitizer build
// (TT_TSAN; Debian's libtbb is not built with TSan) std::thread for the top forks and plain loops
// otherwise. Every result is the same on any thread count: loops write disjoint ranges, and
// reductions are min/max and integer sums.
template <class Fn>
void parallelRange(uint32_t begin, uint32_t end, Fn fn) {
#ifdef TT_TSAN
  fn(begin, end);
#else
  tbb::parallel_for(tbb::blocked_range<uint32_t>(begin, end, kGrain),
                    [&](const tbb::blocked_range<uint32_t>& r) { fn(r.begin(), r.end()); });
#endif
}

// fn(i) for i in [0, n), each on any thread.
template <class Fn>
void parallelEach(uint32_t n, Fn fn) {
#ifdef TT_TSAN
  for (uint32_t i = 0; i < n; ++i) fn(i);
#else
  tbb::parallel_for(uint32_t(0), n, fn);
#endif
}

// fn(i0, i1, acc) over chunks of kGrain from `init`, the chunks' results merged in chunk order:
// the same result on any thread count even where merging is not associative (signed zeros and
// NaNs under min/max).
template <class T, class Fn, class Merge>
T reduceChunks(uint32_t begin, uint32_t end, const T& init, Fn fn, Merge merge) {
  const uint32_t chunks = (end - begin + kGrain - 1) / kGrain;
  std::vector<T> part(chunks, init);
  parallelEach(chunks, [&](uint32_t c) {
    fn(begin + c * kGrain, std::min(end, begin + (c + 1) * kGrain), part[c]);
  });
  T acc = init;
  for (const T& p : part) merge(acc, p);
  return acc;
}

// a() and b() at once; `depth` (of the node that forks) bounds the threads of the TSan build.
template <class A, class B>
void fork(int depth, A a, B b) {
#ifdef TT_TSAN
  if (depth < 3) {
    std::thread t(a);
    b();
    t.join();
    return;
  }
  a();
  b();
#else
  (void)depth;
  tbb::task_group tg;
  tg.run(a);
  b();
  tg.wait();
#endif
}

// The build's big arrays are Arrays of n records left unset (each is written in parallel before it
// is read). Their pages are faulted in up front, half on each of two threads, with
// MADV_POPULATE_WRITE (Linux 5.14; an older kernel refuses it and the pages fault on first write
// as before): a quarter of the 1M-sphere build was the kernel taking one fault per 4 KB page
// (perf), and bench --scale's build went 267-282 -> 253-270 ms at 1e6, 26 -> 23-25 ms at 1e5
// (cube layout, 3 alternating rounds, AMD EPYC znver3). (Transparent huge pages, as Embree's
// allocator advises them, made the 1M build 5-10% faster in most runs but up to 6x slower in some
// on this virtual machine, the kernel clearing fresh 2 MB pages: dropped.)
inline void populate(const void* data, size_t bytes) {
  constexpr uintptr_t kPage = 4096;  // the whole pages inside [data, data + bytes)
  const uintptr_t b = (reinterpret_cast<uintptr_t>(data) + kPage - 1) & ~(kPage - 1);
  const uintptr_t e = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kPage - 1);
  if (e <= b + 64 * kPage) return;  // small arrays: not worth a fork
  const uintptr_t mid = (b + (e - b) / 2) & ~(kPage - 1);
  fork(
      0, [=] { madvise(reinterpret_cast<void*>(b), mid - b, MADV_POPULATE_WRITE); },
      [=] { madvise(reinterpret_cast<void*>(mid), e - mid, MADV_POPULATE_WRITE); });
}

template <class T>
Array<T> unsetArray(size_t n) {
  static_assert(std::is_trivially_default_constructible_v<T>);
  Array<T> a;
  a.resize(n);
  populate(a.data(), n * sizeof(T));
  return a;
}

}  // namespace tt::bvh
