// ParallelFor: every index once whatever the thread count, and a body's exception reaches the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "common/threads.h"

namespace colmapx {
namespace {

TEST(ParallelFor, RunsEveryIndexOnce) {
  for (const int num_threads : {1, 2, 4, -1}) {
    std::vector<std::atomic<int>> runs(1000);
    ParallelFor(runs.size(), num_threads, [&](size_t k) { ++runs[k]; });
    for (size_t k = 0; k < runs.size(); ++k) ASSERT_EQ(runs[k], 1) << "index " << k << ", " << num_threads;
  }
  ParallelFor(0, 2, [](size_t) { FAIL() << "no index to run"; });
}

TEST(ParallelFor, RethrowsTheFirstFailure) {
  for (const int num_threads : {1, 2}) {
    std::atomic<int> runs{0};
    EXPECT_THROW(ParallelFor(1000, num_threads,
                             [&](size_t k) {
                               ++runs;
                               if (k == 10) throw std::runtime_error("index 10");
                             }),
                 std::runtime_error);
    EXPECT_LT(runs, 1000) << "the loop stops after a failure";
  }
}

}  // namespace
}  // namespace colmapx
