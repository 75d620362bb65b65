#pragma once
// A collision checker that answers from a voxel distance field's proofs where it can and asks
// another checker (its base, usually a MeshChecker) only where it cannot: a decorator, built
// once the sampler's map exists and handed to the planner, so that no certificate is ever
// installed into a checker that is in use.
//
// Answers equal the base's: a certified pose is one the base accepts, a triangle verdict is
// FCL's own test on the pairs FCL would reach, and a certified motion has every state free
// (clearance_certifier.h proves each). Only the counts differ: fewer exact tests. The bounds
// are tested here (the space is the base's); the base's inContact is the exact test, and its
// own settle is not consulted. Counters are this checker's plus its base's, so that a plan's
// totals include the set-up checks made on the base before it was wrapped.
#include <memory>

#include "voxprm/collision/clearance_certifier.h"
#include "voxprm/collision/collision_checker.h"

namespace voxprm {

class CertifiedChecker final : public DiscreteChecker {
 public:
  /// @param base the exact checker; must outlive this one
  /// @param certifier proofs from the distance field over base.space()'s bounds
  /// @pre certifier != nullptr (else InternalError)
  CertifiedChecker(const CollisionChecker& base,
                   std::shared_ptr<const ClearanceCertifier> certifier);

  [[nodiscard]] const Se3Space& space() const override { return base_.space(); }
  [[nodiscard]] bool inContact(const Pose& x) const override { return base_.inContact(x); }
  [[nodiscard]] double clearance(const Pose& x) const override { return base_.clearance(x); }
  [[nodiscard]] double robotRmsRadius() const override { return base_.robotRmsRadius(); }
  [[nodiscard]] CheckCounters counters() const override {
    return counts_.snapshot() + base_.counters();
  }
  /// b in bounds and every reference point of the segment clear by more than the robot's
  /// radius (ClearanceCertifier::certifiesMotion). Counts nothing.
  [[nodiscard]] bool motionCertified(const Pose& a, const Pose& b) const override {
    return base_.space().satisfiesBounds(b) && certifier_->certifiesMotion(a.p, b.p);
  }

  [[nodiscard]] const CollisionChecker& base() const { return base_; }
  [[nodiscard]] const ClearanceCertifier& certifier() const { return *certifier_; }

 private:
  std::optional<Validity> verdictAt(const Pose& x, const Rate* rate, double& reach) const override;
  bool contactAt(const Pose& x) const override { return base_.inContact(x); }
  double validReach(const Pose& x, const Rate& rate) const override;
  bool hasProofs() const override { return true; }

  const CollisionChecker& base_;
  std::shared_ptr<const ClearanceCertifier> certifier_;
};

}  // namespace voxprm
