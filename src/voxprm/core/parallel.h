#pragma once
// Static-partition parallel loops on std::thread. Work is split into contiguous blocks by thread
// index, so results that depend on the partition are deterministic for a given thread count.
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace voxprm {

/// Threads to use when the user asked for `requested` (0 = all hardware threads).
inline unsigned resolveThreads(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : hw;
}

/// Calls body(begin, end, thread_index) on `threads` contiguous blocks of [0, n).
/// Exceptions thrown by a block are rethrown (the first one) after all threads joined.
template <class Body>
void parallelBlocks(std::size_t n, unsigned threads, Body&& body) {
  if (threads <= 1 || n < 2) {
    body(std::size_t{0}, n, 0u);
    return;
  }
  if (threads > n) threads = static_cast<unsigned>(n);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  pool.reserve(threads - 1);
  auto run = [&](unsigned t) {
    const std::size_t b = n * t / threads, e = n * (t + 1) / threads;
    try {
      body(b, e, t);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace voxprm
