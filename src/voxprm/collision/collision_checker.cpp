// The motion algorithm the checkers share (OMPL 1.5's DiscreteMotionValidator, with skipping of
// the states a proof covers); see collision_checker.h for the method and why its answer is
// "all n states valid".
#include "voxprm/collision/collision_checker.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "voxprm/core/error.h"

namespace voxprm {

namespace {

/// A FIFO of bisection ranges that keeps its storage between calls on the same thread.
std::vector<std::pair<unsigned, unsigned>>& bisectionQueue() {
  thread_local std::vector<std::pair<unsigned, unsigned>> queue;
  return queue;
}

/// The interior states a reach covers on each side of its state, of a motion of n segments.
unsigned stepsWithin(double reach, unsigned n) {
  // States i with |i - j| / n < reach are covered by state j's proof (reach is already a hair
  // short of the true bound).
  if (!(reach > 0)) return 0;
  const double steps = reach * n;
  return steps >= n ? n : static_cast<unsigned>(std::ceil(steps)) - 1;
}

}  // namespace

const char* describe(Validity v) {
  switch (v) {
    case Validity::kValid:
      return "valid";
    case Validity::kOutOfBounds:
      return "out of bounds";
    case Validity::kInContact:
      return "in contact";
  }
  return "unknown validity";
}

unsigned segmentCount(const Se3Space& space, const Pose& a, const Pose& b, double segment_scale) {
  VOXPRM_DEMAND(segment_scale > 0 && std::isfinite(segment_scale),
                "motion segment scale must be positive and finite");
  if (segment_scale == 1.0) return space.validSegmentCount(a, b);
  const double nt = std::ceil((a.p - b.p).norm() / (space.translationSegment() * segment_scale));
  const double nr =
      std::ceil(rotationDistance(a.q, b.q) / (space.rotationSegment() * segment_scale));
  const double n = std::max({nt, nr, 1.0});
  VOXPRM_DEMAND(n < 1e9, "motion needs more than 1e9 segments (non-finite pose?)");
  return static_cast<unsigned>(n);
}

Validity DiscreteChecker::classify(const Pose& x) const {
  double reach = 0;
  return classifyAt(x, nullptr, reach);
}

Validity DiscreteChecker::classifyAt(const Pose& x, const Rate* rate, double& reach) const {
  counts_.add(Count::kStateChecks);
  if (const auto v = verdictAt(x, rate, reach)) return *v;
  return contactAt(x) ? Validity::kInContact : Validity::kValid;
}

std::optional<bool> DiscreteChecker::settle(const Pose& x) const {
  counts_.add(Count::kStateChecks);
  double reach = 0;
  const auto v = verdictAt(x, nullptr, reach);
  if (!v) return std::nullopt;
  return *v == Validity::kValid;
}

bool DiscreteChecker::checkMotion(const Pose& a, const Pose& b, double segment_scale) const {
  return motion(a, b, segment_scale, false);
}

bool DiscreteChecker::checkEdge(const Pose& a, const Pose& b) const {
  return motion(a, b, 1.0, true);
}

bool DiscreteChecker::motion(const Pose& a, const Pose& b, double segment_scale,
                             bool b_valid) const {
  counts_.add(Count::kMotionChecks);
  // a is valid (the validator's precondition) and the bounds are a box, so a certified segment
  // with b in bounds is valid whole.
  if (motionCertified(a, b)) {
    counts_.add(Count::kCertifiedMotions);
    return true;
  }
  const Se3Space& sp = space();
  // The motion's rate per unit fraction: slerp turns through the rotation angle
  // 2 acos|q_a . q_b| uniformly (rotationDistance is 0 exactly when slerp falls back to the end
  // rotation for every fraction). Skipped states lie on the segment between two in-bounds
  // positions, so inside the bounds' box.
  const Rate rate{(b.p - a.p).norm(), 2.0 * rotationDistance(a.q, b.q)};
  const bool proofs = hasProofs();
  double reach = 0;
  if (!b_valid) {
    if (classifyAt(b, &rate, reach) != Validity::kValid) return false;
  } else if (!sp.satisfiesBounds(b)) {
    return false;  // not the valid pose the caller promised; the bounds test costs nothing
  } else if (proofs) {
    reach = validReach(b, rate);
  }
  const unsigned n = voxprm::segmentCount(sp, a, b, segment_scale);
  if (n < 2) return true;
  // Interior states 1..n-1 not covered by b's proof (from n down) or by a's (from 0 up; a's
  // pose as the interpolation gives it, so that it is the one its neighbours turn from).
  const unsigned by_b = stepsWithin(reach, n);
  unsigned first = 1;
  const unsigned last = by_b >= n - 1 ? 0 : n - 1 - by_b;
  if (proofs && first <= last) first += stepsWithin(validReach(sp.interpolate(a, b, 0.0), rate), n);
  if (first > last) {
    counts_.add(Count::kSkippedStates, n - 1);
    return true;
  }
  std::uint64_t checked = 0;
  auto& queue = bisectionQueue();
  queue.clear();
  queue.emplace_back(first, last);
  // Every range pushed is non-empty and ranges never overlap, so at most n - 1 are pushed.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    const unsigned mid = (lo + hi) / 2;
    ++checked;
    if (classifyAt(sp.interpolate(a, b, static_cast<double>(mid) / n), &rate, reach) !=
        Validity::kValid)
      return false;
    const unsigned k = stepsWithin(reach, n);
    if (mid > lo + k) queue.emplace_back(lo, mid - k - 1);
    if (hi > mid + k) queue.emplace_back(mid + k + 1, hi);
  }
  counts_.add(Count::kSkippedStates, n - 1 - checked);
  return true;
}

MotionFault DiscreteChecker::firstInvalid(const Pose& a, const Pose& b,
                                          double segment_scale) const {
  counts_.add(Count::kMotionChecks);
  const Se3Space& sp = space();
  const unsigned n = voxprm::segmentCount(sp, a, b, segment_scale);
  MotionFault fault;
  fault.segments = n;
  for (unsigned i = 1; i <= n; ++i) {
    const Pose x = i == n ? b : sp.interpolate(a, b, static_cast<double>(i) / n);
    const Validity v = classify(x);
    if (v != Validity::kValid) {
      fault.valid = false;
      fault.index = i;
      fault.t = static_cast<double>(i) / n;
      fault.pose = x;
      fault.reason = v;
      return fault;
    }
  }
  return fault;
}

}  // namespace voxprm
