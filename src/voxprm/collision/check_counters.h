#pragma once
// What a collision checker has counted: a plain, copyable snapshot of its atomic counters.
// Checkers count as they go (thread-safe); callers take a snapshot before and after a piece of
// work and subtract, instead of resetting a checker that other work may share.
#include <cstdint>

namespace voxprm {

struct CheckCounters {
  /// Pose validity queries (isValid, classify, settle, and those made inside motion checks).
  std::uint64_t state_checks{0};
  /// FCL narrow-phase calls (collide and distance).
  std::uint64_t fcl_calls{0};
  /// Motion checks (checkMotion, checkEdge, firstInvalid).
  std::uint64_t motion_checks{0};
  /// States the distance-field certificate found free without FCL.
  std::uint64_t certified_states{0};
  /// Motions the certificate proved free whole.
  std::uint64_t certified_motions{0};
  /// States settled by the certificate's triangle verdicts (free or in contact) without FCL.
  std::uint64_t triangle_checks{0};
  /// Interior states of motions not checked because a certified neighbour's margin covers them.
  std::uint64_t skipped_states{0};

  /// Applies `f(name, member pointer)` to every field in a fixed order: the one table that
  /// output writers (JSON, CSV, Python) iterate, so that each count has one name everywhere.
  template <class F>
  static constexpr void forEachField(F&& f) {
    f("state_checks", &CheckCounters::state_checks);
    f("fcl_calls", &CheckCounters::fcl_calls);
    f("motion_checks", &CheckCounters::motion_checks);
    f("certified_states", &CheckCounters::certified_states);
    f("certified_motions", &CheckCounters::certified_motions);
    f("triangle_checks", &CheckCounters::triangle_checks);
    f("skipped_states", &CheckCounters::skipped_states);
  }

  CheckCounters& operator+=(const CheckCounters& o) {
    forEachField([&](const char*, std::uint64_t CheckCounters::*m) { this->*m += o.*m; });
    return *this;
  }
  CheckCounters& operator-=(const CheckCounters& o) {
    forEachField([&](const char*, std::uint64_t CheckCounters::*m) { this->*m -= o.*m; });
    return *this;
  }
  [[nodiscard]] friend CheckCounters operator+(CheckCounters a, const CheckCounters& b) {
    return a += b;
  }
  [[nodiscard]] friend CheckCounters operator-(CheckCounters a, const CheckCounters& b) {
    return a -= b;
  }
  [[nodiscard]] friend bool operator==(const CheckCounters&, const CheckCounters&) = default;
};

}  // namespace voxprm
