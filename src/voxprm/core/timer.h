#pragma once
#include <chrono>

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

/// A point in time after which work should stop. A non-positive (or NaN) budget is already
/// expired; a budget past the clock's range (1e308 s, +inf) never expires.
class Deadline {
 public:
  explicit Deadline(double seconds_from_now) : end_(endAfter(seconds_from_now)) {}
  [[nodiscard]] bool expired() const { return Clock::now() >= end_; }
  [[nodiscard]] double remaining() const {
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
};

}  // namespace voxprm
