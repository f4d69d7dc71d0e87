// ParallelFor visits every index once, whatever the thread count.
#include "core/parallel.h"

#include <atomic>
#include <vector>

#include <gtest/gtest.h>

namespace aeroid {
namespace {

TEST(ParallelFor, VisitsEveryIndexExactlyOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 4, 0}) {
    std::vector<std::atomic<int>> hits(1000);
    ParallelFor(1000, threads, [&](int i) { hits[i]++; });
    for (int i = 0; i < 1000; ++i)
      ASSERT_EQ(hits[i].load(), 1) << "index " << i << " threads " << threads;
  }
}

TEST(ResolveThreadCount, TakesZeroAsAllHardwareThreads) {
  EXPECT_GE(ResolveThreadCount(0), 1);
  EXPECT_EQ(ResolveThreadCount(3), 3);
}

}  // namespace
}  // namespace aeroid
