#include "voxprm/collision/certified_checker.h"

#include <algorithm>
#include <utility>

#include "voxprm/core/error.h"

namespace voxprm {

CertifiedChecker::CertifiedChecker(const CollisionChecker& base,
                                   std::shared_ptr<const ClearanceCertifier> certifier)
    : base_(base), certifier_(std::move(certifier)) {
  VOXPRM_DEMAND(certifier_ != nullptr, "a certified checker needs a certifier");
}

std::optional<Validity> CertifiedChecker::verdictAt(const Pose& x, const Rate* rate,
                                                    double& reach) const {
  reach = 0;
  if (!base_.space().satisfiesBounds(x)) return Validity::kOutOfBounds;
  switch (rate == nullptr ? certifier_->decide(x)
                          : certifier_->decide(x, rate->speed, rate->turn, reach)) {
    case PoseVerdict::kCertified:
      counts_.add(Count::kCertifiedStates);
      return Validity::kValid;
    case PoseVerdict::kTrianglesFree:
      counts_.add(Count::kTriangleChecks);
      return Validity::kValid;
    case PoseVerdict::kTrianglesContact:
      counts_.add(Count::kTriangleChecks);
      return Validity::kInContact;
    case PoseVerdict::kUnknown:
      break;
  }
  return std::nullopt;
}

double CertifiedChecker::validReach(const Pose& x, const Rate& rate) const {
  return std::max(0.0, certifier_->certifiedReach(x, rate.speed, rate.turn));
}

}  // namespace voxprm
