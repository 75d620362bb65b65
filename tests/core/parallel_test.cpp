// parallelChunks visits every index exactly once, whatever the chunk and thread counts, and
// passes each body a thread index below the thread count; exceptions reach the caller.
#include "voxprm/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace voxprm {
namespace {

TEST(ParallelChunks, VisitsEveryIndexOnce) {
  for (std::size_t n : {0u, 1u, 2u, 7u, 16u, 17u, 1000u})
    for (std::size_t chunk : {0u, 1u, 3u, 16u, 5000u})
      for (unsigned threads : {1u, 2u, 3u, 8u}) {
        std::vector<std::atomic<int>> hits(n);
        std::atomic<bool> bad_thread{false}, bad_range{false};
        parallelChunks(n, threads, chunk, [&](std::size_t b, std::size_t e, unsigned t) {
          if (t >= threads) bad_thread = true;
          // One call over everything when a single thread suffices, else chunks.
          const bool whole =
              b == 0 && e == n && (threads == 1 || n <= std::max<std::size_t>(chunk, 1));
          if (!whole && (b >= e || e > n || e - b > std::max<std::size_t>(chunk, 1)))
            bad_range = true;
          for (std::size_t i = b; i < e; ++i) ++hits[i];
        });
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(hits[i].load(), 1) << "n " << n << " chunk " << chunk << " threads " << threads;
        EXPECT_FALSE(bad_thread);
        EXPECT_FALSE(bad_range);
      }
}

TEST(ParallelChunks, RethrowsAnExceptionFromABody) {
  EXPECT_THROW(parallelChunks(100, 2, 4,
                              [](std::size_t b, std::size_t, unsigned) {
                                if (b == 40) throw std::runtime_error("chunk 40");
                              }),
               std::runtime_error);
}

}  // namespace
}  // namespace voxprm
