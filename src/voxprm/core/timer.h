#pragma once
#include <chrono>
#include <stop_token>
#include <utility>

namespace voxprm {

/// Wall-clock stopwatch (steady clock), seconds as double.
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void reset() { start_ = Clock::now(); }
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

/// A point in time after which work should stop, or earlier when `stop` is requested (Ctrl-C
/// in the Python module: the caller requests it from another thread). A non-positive budget is
/// already expired. Work that checks expired() between its steps stops within one step of
/// either; stopped() tells the two apart afterwards.
class Deadline {
 public:
  explicit Deadline(double seconds_from_now, std::stop_token stop = {})
      : end_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(seconds_from_now))),
        stop_(std::move(stop)) {}
  [[nodiscard]] bool expired() const { return stopped() || Clock::now() >= end_; }
  /// Whether the stop was requested (the time may also have run out).
  [[nodiscard]] bool stopped() const { return stop_.stop_requested(); }
  [[nodiscard]] double remaining() const {
    if (stopped()) return 0.0;
    return std::chrono::duration<double>(end_ - Clock::now()).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point end_;
  std::stop_token stop_;
};

}  // namespace voxprm
