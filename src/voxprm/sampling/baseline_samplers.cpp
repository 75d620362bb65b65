#include "voxprm/sampling/baseline_samplers.h"

#include <cmath>
#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm {

Pose gaussianPose(const Se3Space& space, const Pose& near, double stddev, Rng& rng) {
  return gaussianPose(space.bounds(), near, stddev, rng);
}

Pose gaussianPose(const Aabb& b, const Pose& near, double stddev, Rng& rng) {
  Pose x;
  for (int i = 0; i < 3; ++i)
    x.p[i] = std::clamp(near.p[i] + stddev * rng.normal(), b.min[i], b.max[i]);
  // SO3StateSampler::sampleGaussian: the tangent components are scaled so that the expected
  // quaternion distance to `near` is about stddev.
  const double rot_dev = 2.0 * stddev / std::sqrt(3.0);
  const Vec3 w(rot_dev * rng.normal(), rot_dev * rng.normal(), rot_dev * rng.normal());
  const double theta = w.norm();
  if (theta < std::numeric_limits<double>::epsilon()) {
    x.q = near.q;
    return x;
  }
  const double s = std::sin(theta / 2) / theta;
  const Quat dq(std::cos(theta / 2), s * w.x(), s * w.y(), s * w.z());
  x.q = (near.q * dq).normalized();
  return x;
}

GaussianSampler::GaussianSampler(const CollisionChecker& checker, unsigned attempts)
    : checker_(checker),
      attempts_(attempts),
      stddev_(kGaussianStdDevFraction * checker.space().maxExtent()) {
  VOXPRM_DEMAND(attempts > 0, "a sampler needs at least one attempt");
}

bool GaussianSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  for (unsigned i = 0; i < attempts_; ++i) {
    const Pose a = UniformSampler::uniformPose(checker_.space(), rng);
    const Pose b = gaussianPose(checker_.space(), a, stddev_, rng);
    stats_.attempts += 2;
    stats_.validity_checks += 2;
    const bool va = checker_.isValid(a), vb = checker_.isValid(b);
    if (va != vb) {
      out = va ? a : b;
      ++stats_.successes;
      return true;
    }
  }
  return false;
}

BridgeSampler::BridgeSampler(const CollisionChecker& checker, unsigned attempts)
    : checker_(checker),
      attempts_(attempts),
      stddev_(kGaussianStdDevFraction * checker.space().maxExtent()) {
  VOXPRM_DEMAND(attempts > 0, "a sampler needs at least one attempt");
}

bool BridgeSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  const auto valid = [this](const Pose& x) {
    ++stats_.validity_checks;
    return checker_.isValid(x);
  };
  for (unsigned i = 0; i < attempts_; ++i) {
    ++stats_.attempts;
    if (bridgeTest(checker_.space().bounds(), stddev_, rng, valid, out)) {
      ++stats_.successes;
      return true;
    }
  }
  return false;
}

ObstacleBasedSampler::ObstacleBasedSampler(const CollisionChecker& checker, unsigned attempts)
    : checker_(checker), attempts_(attempts) {
  VOXPRM_DEMAND(attempts > 0, "a sampler needs at least one attempt");
}

bool ObstacleBasedSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  const Se3Space& space = checker_.space();
  Pose invalid;
  bool found = false;
  for (unsigned i = 0; i < attempts_ && !found; ++i) {
    invalid = UniformSampler::uniformPose(space, rng);
    ++stats_.attempts;
    ++stats_.validity_checks;
    found = !checker_.isValid(invalid);
  }
  if (!found) return false;
  Pose valid;
  found = false;
  for (unsigned i = 0; i < attempts_ && !found; ++i) {
    valid = UniformSampler::uniformPose(space, rng);
    ++stats_.attempts;
    ++stats_.validity_checks;
    found = checker_.isValid(valid);
  }
  if (!found) return false;
  // The last valid state on the way from `valid` towards `invalid` (OMPL's checkMotion with
  // lastValid); t = 0 gives `valid` itself.
  const double t = checker_.firstInvalidFraction(valid, invalid);
  out = space.interpolate(valid, invalid, t);
  ++stats_.successes;
  return true;
}

MaxClearanceSampler::MaxClearanceSampler(const CollisionChecker& checker, unsigned improve_attempts,
                                         unsigned attempts)
    : checker_(checker), improve_attempts_(improve_attempts), attempts_(attempts) {
  VOXPRM_DEMAND(attempts > 0, "a sampler needs at least one attempt");
}

bool MaxClearanceSampler::uniformValid(Rng& rng, Pose& out) {
  for (unsigned i = 0; i < attempts_; ++i) {
    out = UniformSampler::uniformPose(checker_.space(), rng);
    ++stats_.attempts;
    ++stats_.validity_checks;
    if (checker_.isValid(out)) return true;
  }
  return false;
}

bool MaxClearanceSampler::sample(Rng& rng, Pose& out) {
  ++stats_.calls;
  if (!uniformValid(rng, out)) return false;
  double best = checker_.clearance(out);
  Pose candidate;
  for (unsigned i = 0; i < improve_attempts_; ++i) {
    if (!uniformValid(rng, candidate)) continue;
    const double d = checker_.clearance(candidate);
    if (d > best) {
      best = d;
      out = candidate;
    }
  }
  ++stats_.successes;
  return true;
}

}  // namespace voxprm
