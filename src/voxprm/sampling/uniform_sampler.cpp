#include "voxprm/sampling/uniform_sampler.h"

#include "voxprm/core/error.h"

namespace voxprm {

UniformSampler::UniformSampler(const CollisionChecker& checker, unsigned attempts)
    : checker_(checker), attempts_(attempts) {
  VOXPRM_DEMAND(attempts > 0, "a sampler needs at least one attempt");
}

bool UniformSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  for (unsigned i = 0; i < attempts_; ++i) {
    out = uniformPose(checker_.space(), rng);
    ++stats_.attempts;
    ++stats_.validity_checks;
    if (checker_.isValid(out)) {
      ++stats_.successes;
      return true;
    }
  }
  return false;
}

}  // namespace voxprm
