// parallelChunks visits every index exactly once, whatever the chunk and thread counts, and
// passes each body a thread index below the thread count; exceptions reach the caller.
#include "voxprm/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>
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

// When threads cannot be started, their shares run on the calling thread: every share once, the
// started threads joined (else the program would terminate), a work item's exception still
// reaching the caller.
TEST(OnThreads, RunsTheSharesOfThreadsThatFailToStart) {
  int calls = 0;
  auto flaky = [&calls](auto&& f) {
    if (calls++ % 2 == 1)
      throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
    return std::thread(std::forward<decltype(f)>(f));
  };
  std::vector<std::atomic<int>> runs(5);
  detail::onThreadsWith(
      5, [&](unsigned t) { ++runs[t]; }, flaky);
  for (unsigned t = 0; t < 5; ++t) EXPECT_EQ(runs[t].load(), 1) << "share " << t;
  EXPECT_EQ(calls, 4);
  EXPECT_THROW(detail::onThreadsWith(
                   3,
                   [](unsigned t) {
                     if (t == 2) throw std::runtime_error("share 2");
                   },
                   flaky),
               std::runtime_error);
}

}  // namespace
}  // namespace voxprm
