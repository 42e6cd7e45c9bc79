// One parallel loop for the render threads: fn(i) for every i in [0, count) on `threads`
// threads (0: all cores), with TBB; in the ThreadSanitizer build (TT_TSAN, preset tsan) on
// std::thread with one atomic counter instead, because Debian's libtbb is not built with TSan: its
// scheduler's hand-offs are invisible to TSan and every task would be reported. What TSan checks
// is the same either way: the work of fn on several threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#ifndef TT_TSAN
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace tt {

template <class Fn>
void parallelFor(int threads, int count, Fn fn) {
#ifdef TT_TSAN
  const int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < count; i = next++) fn(i);
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
#else
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, count), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) fn(i);
    });
  });
#endif
}

}  // namespace tt
