// Parallel loops over independent work items (maneuvers, files) with TBB, with
// the thread count passed in as a value. Results must be written per index and
// combined afterwards in index order: that keeps every figure identical
// whatever the thread count.
//   std::vector<double> cost(n);
//   ParallelFor(n, options.num_threads, [&](int k) { cost[k] = CostOf(k); });
//   double total = std::accumulate(cost.begin(), cost.end(), 0.0);  // fixed order
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace aeroid {

// 0 (or negative) means every hardware thread.
int ResolveThreadCount(int requested);

template <typename Body>
void ParallelFor(int n, int num_threads, Body&& body) {
  if (n <= 0) return;
  const int threads = ResolveThreadCount(num_threads);
  if (threads == 1 || n == 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, n, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int i = r.begin(); i < r.end(); ++i) body(i);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace aeroid
