#pragma once
// Parallel loops on std::thread. parallelBlocks: a static partition into contiguous blocks by
// thread index, so results that depend on the partition are deterministic for a given thread
// count. parallelChunks: chunks handed to threads as they free up, for uneven work whose
// per-index results do not depend on the thread.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace voxprm {

/// Threads to use when the user asked for `requested` (0 = all hardware threads).
inline unsigned resolveThreads(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : hw;
}

namespace detail {
/// Runs work(t) for t = 1..threads-1 on threads made by spawn(callable) (a std::thread) and
/// work(0) on this one, joins them all, then rethrows the first exception a work item threw.
/// work catches nothing itself. A thread that cannot be started (spawn throws
/// std::system_error) has its share run here afterwards: no work is lost, and the started
/// threads are still joined (a joinable std::thread destroyed by the unwinding would terminate
/// the program). No work item may wait for another.
template <class Work, class Spawn>
void onThreadsWith(unsigned threads, Work&& work, Spawn&& spawn) {
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](unsigned t) {
    try {
      work(t);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  std::vector<unsigned> here;
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.push_back(spawn([&run, t] { run(t); }));
    } catch (const std::system_error&) {
      here.push_back(t);
    }
  }
  run(0);
  for (const unsigned t : here) run(t);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// onThreadsWith on std::thread.
template <class Work>
void onThreads(unsigned threads, Work&& work) {
  onThreadsWith(threads, work, [](auto&& f) { return std::thread(std::forward<decltype(f)>(f)); });
}
}  // namespace detail

/// Calls body(begin, end, thread_index) on `threads` contiguous blocks of [0, n).
/// Exceptions thrown by a block are rethrown (the first one) after all threads joined.
template <class Body>
void parallelBlocks(std::size_t n, unsigned threads, Body&& body) {
  if (threads <= 1 || n < 2) {
    body(std::size_t{0}, n, 0u);
    return;
  }
  if (threads > n) threads = static_cast<unsigned>(n);
  detail::onThreads(threads, [&](unsigned t) { body(n * t / threads, n * (t + 1) / threads, t); });
}

/// Calls body(begin, end, thread_index) on chunks of at most `chunk` (>= 1; 0 counts as 1)
/// indices of [0, n), handed to `threads` threads as they become free, or once on [0, n) when
/// one thread or one chunk suffices (dynamic scheduling: uneven work, such as collision
/// checks near and far from obstacles, does not leave a thread idle). Which thread runs which
/// chunk varies from run to run, so use it only where each index's result is its own (written
/// to its own slot) and thread_index only selects per-thread scratch. The first exception is
/// rethrown after all threads joined; chunks not yet started when it was thrown are skipped.
template <class Body>
void parallelChunks(std::size_t n, unsigned threads, std::size_t chunk, Body&& body) {
  chunk = std::max<std::size_t>(chunk, 1);
  if (threads <= 1 || n <= chunk) {
    body(std::size_t{0}, n, 0u);
    return;
  }
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, (n + chunk - 1) / chunk));
  std::atomic<std::size_t> next{0};
  detail::onThreads(threads, [&](unsigned t) {
    try {
      for (;;) {
        const std::size_t b = next.fetch_add(chunk, std::memory_order_relaxed);
        if (b >= n) return;
        body(b, std::min(n, b + chunk), t);
      }
    } catch (...) {
      next.store(n, std::memory_order_relaxed);  // the others stop at their next chunk
      throw;
    }
  });
}

}  // namespace voxprm
