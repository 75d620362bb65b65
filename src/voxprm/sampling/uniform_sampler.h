#pragma once
#include "voxprm/sampling/state_sampler.h"

namespace voxprm {

/// OMPL's UniformValidStateSampler: a uniform position in the space's bounds and a uniform
/// rotation (Shoemake), repeated until the checker accepts one or the attempts run out.
class UniformSampler final : public StateSampler {
 public:
  /// @param checker validity oracle; must outlive the sampler
  /// @param attempts candidates per sample() call (OMPL: 100). @pre attempts > 0
  explicit UniformSampler(const CollisionChecker& checker,
                          unsigned attempts = kDefaultSampleAttempts);

  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return "uniform"; }

  /// One uniform pose in the bounds, valid or not (OMPL's StateSampler::sampleUniform).
  [[nodiscard]] static Pose uniformPose(const Se3Space& space, Rng& rng) {
    Pose x;
    x.p = rng.inBox(space.bounds());
    x.q = rng.rotation();
    return x;
  }

 private:
  const CollisionChecker& checker_;
  unsigned attempts_;
};

}  // namespace voxprm
