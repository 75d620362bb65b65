#pragma once
// The collision-checking plug points, split as OMPL splits them: a state-validity checker
// (OMPL's StateValidityChecker) and a motion validator (OMPL's MotionValidator), and the
// CollisionChecker a planner is handed, which is both over one state space.
//
// Implementations (each in its own file):
//  - MeshChecker (mesh_checker.h): FCL on the robot's and the world's triangle meshes, with
//    OMPL.app's semantics. The checker of set-up: start and goal checks, sampler preparation.
//  - CertifiedChecker (certified_checker.h): a decorator over another checker that answers
//    what the voxel distance field proves (ClearanceCertifier) without asking it, with the same
//    answers. Built once a sampler's map exists and handed to the planner.
//  - tests/support/fake_checker.h: a small fake checker (a ball among boxes), for tests of the
//    contract itself (tests/collision/checker_contract_test.cpp) and of planning on any checker.
// DiscreteChecker below holds the motion algorithm they share (OMPL's DiscreteMotionValidator).
//
// Thread safety: every const member function of these interfaces may be called from several
// threads at once; counters are atomic. Nothing is installed into a live checker: a checker's
// behaviour is fixed at construction.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>

#include "voxprm/collision/check_counters.h"
#include "voxprm/core/se3.h"

namespace voxprm {

/// Why a pose is invalid.
enum class Validity { kValid, kOutOfBounds, kInContact };

/// "valid", "out of bounds" or "in contact" (for messages).
[[nodiscard]] const char* describe(Validity v);

/// The first invalid state of a motion a -> b, scanning the states i/n (i = 1..n) in order.
struct MotionFault {
  bool valid{true};      ///< no state of the motion is invalid
  unsigned segments{1};  ///< n, the motion's segment count at the scale used
  unsigned index{0};     ///< i of the first invalid state (0 when valid)
  double t{1.0};         ///< i / n, the fraction along the motion (1 when valid)
  Pose pose;             ///< the first invalid state (identity when valid)
  Validity reason{Validity::kValid};
};

/// The motion's segment count at `segment_scale`: space.validSegmentCount(a, b) at scale 1,
/// else max over components of ceil(d_i / (segment_scale * lvs_i)), at least 1.
/// @pre segment_scale > 0 and finite, and the count below 1e9 (else InternalError)
[[nodiscard]] unsigned segmentCount(const Se3Space& space, const Pose& a, const Pose& b,
                                    double segment_scale = 1.0);

/// Whether a pose is valid: in the space's bounds and not in contact.
class StateValidityChecker {
 public:
  virtual ~StateValidityChecker() = default;

  /// The state space (bounds, metric, motion resolution).
  [[nodiscard]] virtual const Se3Space& space() const = 0;
  /// In bounds and not in contact, with the reason when not. Counts one state check.
  [[nodiscard]] virtual Validity classify(const Pose& x) const = 0;
  [[nodiscard]] bool isValid(const Pose& x) const { return classify(x) == Validity::kValid; }
  /// classify's answer (as "valid") when it can be had without the exact contact test (the
  /// bounds, a certificate); nullopt when only inContact can tell. Counts one state check
  /// either way, so that a caller which settles some poses cheaply and tests the rest with
  /// inContact counts what isValid would.
  [[nodiscard]] virtual std::optional<bool> settle(const Pose& x) const = 0;
  /// The exact contact test alone (no bounds check). Counts one FCL call (or its equivalent).
  [[nodiscard]] virtual bool inContact(const Pose& x) const = 0;
  /// Distance between the posed robot and the world (0 or less in contact), as OMPL.app's
  /// FCLStateValidityChecker::clearance. Counts one FCL call.
  [[nodiscard]] virtual double clearance(const Pose& x) const = 0;
  /// surfaceRmsRadius of the robot (geometry/robot_radii.h): how far its surface moves in
  /// root mean square per radian turned, over sqrt(2/3). 0 when the checker has no robot mesh.
  [[nodiscard]] virtual double robotRmsRadius() const = 0;
  /// Everything counted so far, summed over threads (a decorator's include its base's).
  [[nodiscard]] virtual CheckCounters counters() const = 0;
};

/// Whether a straight motion (OMPL's interpolation) is valid at the space's resolution.
class MotionValidator {
 public:
  virtual ~MotionValidator() = default;

  /// OMPL's DiscreteMotionValidator::checkMotion: `a` is assumed valid; `b` is checked first,
  /// then the interior states at i/n (n = segmentCount) in bisection order, stopping at the
  /// first invalid one. `segment_scale` < 1 checks finer (0.1 = 10x finer). The answer is
  /// "all n states valid". Counts one motion check plus the state checks it makes.
  /// @pre segment_scale > 0 and finite (else InternalError)
  [[nodiscard]] virtual bool checkMotion(const Pose& a, const Pose& b,
                                         double segment_scale = 1.0) const = 0;
  /// checkMotion between two poses both known valid (roadmap vertices): `b` is not checked
  /// again (OMPL's validator checks it, at an FCL call when it is near a wall). Same answer
  /// as checkMotion whenever b is valid.
  [[nodiscard]] virtual bool checkEdge(const Pose& a, const Pose& b) const = 0;
  /// Whether the motion a -> b is proven free whole without checking its states (b in bounds;
  /// `a` assumed valid). Counts nothing; false for a checker without such proofs.
  [[nodiscard]] virtual bool motionCertified(const Pose& a, const Pose& b) const = 0;
  /// Scans the states i/n (i = 1..n) in order along the motion and reports the first invalid
  /// one with its reason. `a` is not checked. Counts one motion check and one state check per
  /// state visited.
  [[nodiscard]] virtual MotionFault firstInvalid(const Pose& a, const Pose& b,
                                                 double segment_scale = 1.0) const = 0;
  /// The largest valid fraction t in [0, 1] before the first invalid state in order along the
  /// motion (1 when the motion is valid), by firstInvalid.
  [[nodiscard]] double firstInvalidFraction(const Pose& a, const Pose& b,
                                            double segment_scale = 1.0) const {
    const MotionFault f = firstInvalid(a, b, segment_scale);
    return f.valid ? 1.0 : static_cast<double>(f.index - 1) / f.segments;
  }
};

/// What a planner, a sampler and a path check are handed: states and motions over one space.
class CollisionChecker : public StateValidityChecker, public MotionValidator {
 public:
  /// segmentCount(space(), a, b, segment_scale).
  [[nodiscard]] unsigned segmentCount(const Pose& a, const Pose& b,
                                      double segment_scale = 1.0) const {
    return voxprm::segmentCount(space(), a, b, segment_scale);
  }
};

/// The counts a checker keeps, in CheckCounters' field order.
enum class Count : unsigned {
  kStateChecks,
  kFclCalls,
  kMotionChecks,
  kCertifiedStates,
  kCertifiedMotions,
  kTriangleChecks,
  kSkippedStates,
};

/// A checker's counters as atomics (relaxed increments; snapshot() reads each field once).
class AtomicCheckCounters {
 public:
  void add(Count c, std::uint64_t n = 1) {
    counts_[static_cast<unsigned>(c)].fetch_add(n, std::memory_order_relaxed);
  }
  [[nodiscard]] CheckCounters snapshot() const {
    auto get = [&](Count c) { return counts_[static_cast<unsigned>(c)].load(); };
    return {get(Count::kStateChecks),      get(Count::kFclCalls),
            get(Count::kMotionChecks),     get(Count::kCertifiedStates),
            get(Count::kCertifiedMotions), get(Count::kTriangleChecks),
            get(Count::kSkippedStates)};
  }

 private:
  std::array<std::atomic<std::uint64_t>, 7> counts_{};
};

/// The motion algorithm every checker here shares, over two hooks: a cheap verdict (bounds and
/// proofs, verdictAt) and the exact contact test (contactAt).
///
/// Motions: OMPL 1.5's DiscreteMotionValidator::checkMotion. The end state is checked first;
/// then the n-1 interior states i/n, n = max over components of ceil(d_i / lvs_i), are visited
/// breadth-first over the bisection tree of [1, n-1] (mid = (first + last) / 2, then the left
/// and the right halves), stopping at the first invalid one. The answer equals "all n states
/// valid" (every index in [1, n-1] is visited exactly once); the order only decides how soon a
/// collision is found, and it is kept because check counts are compared with OMPL's. A state
/// whose verdict carries a proof along the motion (a reach, see verdictAt) also proves free the
/// states within it, and those are skipped, not checked: the answer is still "all n states
/// valid", with fewer checks (CheckCounters::skipped_states counts them). So is the stretch
/// from `a` that a's own proof covers.
class DiscreteChecker : public CollisionChecker {
 public:
  [[nodiscard]] Validity classify(const Pose& x) const final;
  [[nodiscard]] std::optional<bool> settle(const Pose& x) const final;
  [[nodiscard]] bool checkMotion(const Pose& a, const Pose& b,
                                 double segment_scale = 1.0) const final;
  [[nodiscard]] bool checkEdge(const Pose& a, const Pose& b) const final;
  [[nodiscard]] MotionFault firstInvalid(const Pose& a, const Pose& b,
                                         double segment_scale = 1.0) const final;

 protected:
  /// A motion's rate per unit fraction: metres moved and radians turned (rotation angle).
  struct Rate {
    double speed, turn;
  };
  /// The verdict without the exact test: kOutOfBounds outside the bounds, a settled answer,
  /// or nullopt when contactAt must decide. For a state on a motion at `rate` (null: a lone
  /// pose), `reach` is set to the fraction of the motion on each side that the verdict's proof
  /// also covers (0 without a proof). Counts what it settles (not the state check).
  [[nodiscard]] virtual std::optional<Validity> verdictAt(const Pose& x, const Rate* rate,
                                                          double& reach) const = 0;
  /// The exact contact test (counts its own call).
  [[nodiscard]] virtual bool contactAt(const Pose& x) const = 0;
  /// The reach of a pose known valid on a motion at `rate` (0 without a proof).
  [[nodiscard]] virtual double validReach(const Pose& x, const Rate& rate) const = 0;
  /// Whether this checker's verdicts carry reaches at all (else the motion skips asking).
  [[nodiscard]] virtual bool hasProofs() const = 0;

  mutable AtomicCheckCounters counts_;

 private:
  Validity classifyAt(const Pose& x, const Rate* rate, double& reach) const;
  bool motion(const Pose& a, const Pose& b, double segment_scale, bool b_valid) const;
};

}  // namespace voxprm
