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
/// in the Python module: the caller requests it from another thread). A non-positive (or NaN)
/// budget is already expired; a budget past the clock's range (1e308 s, +inf) never expires.
/// Work that checks expired() between its steps stops within one step of either; stopped()
/// tells the two apart afterwards.
class Deadline {
 public:
  explicit Deadline(double seconds_from_now, std::stop_token stop = {})
      : end_(endAfter(seconds_from_now)), stop_(std::move(stop)) {}
  [[nodiscard]] bool expired() const { return stopped() || Clock::now() >= end_; }
  /// Whether the stop was requested (the time may also have run out).
  [[nodiscard]] bool stopped() const { return stop_.stop_requested(); }
  [[nodiscard]] double remaining() const {
    if (stopped()) return 0.0;
    return std::chrono::duration<double>(end_ - Clock::now()).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  /// now + seconds, saturated at the clock's last time point instead of overflowing.
  static Clock::time_point endAfter(double seconds) {
    const Clock::time_point now = Clock::now();
    if (!(seconds > 0.0)) return now;
    const double ticks =
        std::chrono::duration<double, Clock::period>(std::chrono::duration<double>(seconds))
            .count();
    // A double below the room's double is below the room itself (the room rounds by less than
    // one step between doubles), so the conversion below cannot overflow.
    if (!(ticks < static_cast<double>((Clock::time_point::max() - now).count())))
      return Clock::time_point::max();
    return now + Clock::duration(static_cast<Clock::rep>(ticks));
  }
  Clock::time_point end_;
  std::stop_token stop_;
};

}  // namespace voxprm
