#pragma once
// OMPL 1.5's valid-state samplers, re-implemented on voxprm's sampler interface so that our
// planner can be compared across samplers with everything else equal. Each follows the OMPL
// source named in its comment, with OMPL's defaults: 100 attempts per call and a Gaussian
// standard deviation of 0.1 x the space's maximum extent (magic::STD_DEV_AS_SPACE_EXTENT_FRACTION).
#include <optional>

#include "voxprm/core/se3.h"
#include "voxprm/sampling/state_sampler.h"

namespace voxprm {

/// Fraction of the space's maximum extent used as the Gaussian standard deviation (OMPL).
inline constexpr double kGaussianStdDevFraction = 0.1;

/// OMPL's CompoundStateSampler::sampleGaussian on SE(3): each coordinate N(near, sd) clamped to
/// the bounds; the rotation is `near` times a random tangent rotation whose components are
/// N(0, 2 sd / sqrt(3)) (SO3StateSampler::sampleGaussian).
[[nodiscard]] Pose gaussianPose(const Se3Space& space, const Pose& near, double stddev, Rng& rng);
/// The same within position bounds `bounds`.
[[nodiscard]] Pose gaussianPose(const Aabb& bounds, const Pose& near, double stddev, Rng& rng);

/// A bridge test's midpoint of a and its neighbour b (Se3Space::interpolate(b, a, 0.5)).
[[nodiscard]] inline Pose bridgeMidpoint(const Pose& a, const Pose& b) {
  return Pose{b.p + (a.p - b.p) * 0.5, slerp(b.q, a.q, 0.5)};
}

/// The rest of a bridge test (Hsu et al. 2003) from its first pose a: when a is invalid, a
/// Gaussian neighbour b in `bounds` (gaussianPose); when that is invalid too, their midpoint
/// (bridgeMidpoint). @return true, with out = the midpoint, when `valid`
/// accepts it.
template <class Valid>
bool bridgeFrom(const Pose& a, const Aabb& bounds, double stddev, Rng& rng, Valid&& valid,
                Pose& out) {
  if (valid(a)) return false;
  const Pose b = gaussianPose(bounds, a, stddev, rng);
  if (valid(b)) return false;
  out = bridgeMidpoint(a, b);
  return valid(out);
}

/// bridgeFrom's test with the cheap verdicts first: the neighbour b and the midpoint m are drawn
/// at once, `settle` (the bounds and the certifier: true valid, false invalid, nullopt when
/// only FCL can tell) is asked about a, b and m, and `by_fcl` (valid by FCL) only about those
/// it left open (the midpoint first), once none of the three has failed cheaply. The test is the
/// same conjunction (a and b invalid, m valid), so the samples it accepts have bridgeFrom's
/// distribution; only the draws differ (b is drawn even when a is valid) and the FCL calls are
/// fewer: a bridge test fails at a free first pose five times in six, and the certifier settles
/// many of the second poses and midpoints that reject it without one.
template <class Settle, class ByFcl>
bool lazyBridgeFrom(const Pose& a, const Aabb& bounds, double stddev, Rng& rng, Settle&& settle,
                    ByFcl&& by_fcl, Pose& out) {
  const Pose b = gaussianPose(bounds, a, stddev, rng);
  const std::optional<bool> sa = settle(a);
  if (sa == true) return false;
  const std::optional<bool> sb = settle(b);
  if (sb == true) return false;
  const Pose m = bridgeMidpoint(a, b);
  const std::optional<bool> sm = settle(m);
  if (sm == false) return false;
  // FCL on the midpoint first: it rejects the most per call (the orders compared:
  // docs/benchmarks.md, "Lazy bridge tests").
  if (!sm && !by_fcl(m)) return false;
  if (!sa && by_fcl(a)) return false;
  if (!sb && by_fcl(b)) return false;
  out = m;
  return true;
}

/// One bridge test from a uniform pose in `bounds` (bridgeFrom): BridgeSampler's, as OMPL's. The
/// voxel samplers' mixture runs lazyBridgeFrom from VoxelGuide::bridgeStart instead.
template <class Valid>
bool bridgeTest(const Aabb& bounds, double stddev, Rng& rng, Valid&& valid, Pose& out) {
  Pose a;
  a.p = rng.inBox(bounds);  // position drawn first, as UniformSampler::uniformPose
  a.q = rng.rotation();
  return bridgeFrom(a, bounds, stddev, rng, valid, out);
}

/// Boor, Overmars, van der Stappen, "The Gaussian sampling strategy for probabilistic roadmap
/// planners", ICRA 1999 (OMPL GaussianValidStateSampler): a uniform pose and a Gaussian
/// neighbour; when exactly one is valid, that one is the sample.
class GaussianSampler final : public StateSampler {
 public:
  explicit GaussianSampler(const CollisionChecker& checker,
                           unsigned attempts = kDefaultSampleAttempts);
  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return "gaussian"; }

 private:
  const CollisionChecker& checker_;
  unsigned attempts_;
  double stddev_;
};

/// Hsu, Jiang, Reif, Sun, "The bridge test for sampling narrow passages with probabilistic
/// roadmap planners", ICRA 2003 (OMPL BridgeTestValidStateSampler): an invalid uniform pose and
/// an invalid Gaussian neighbour whose midpoint is valid.
class BridgeSampler final : public StateSampler {
 public:
  explicit BridgeSampler(const CollisionChecker& checker,
                         unsigned attempts = kDefaultSampleAttempts);
  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return "bridge"; }

 private:
  const CollisionChecker& checker_;
  unsigned attempts_;
  double stddev_;
};

/// Amato, Bayazit, Dale, Jones, Vallejo, "OBPRM: an obstacle-based PRM for 3D workspaces", WAFR
/// 1998 (OMPL ObstacleBasedValidStateSampler): an invalid uniform pose, a valid uniform pose, and
/// the last valid state on the motion from the valid one towards the invalid one.
class ObstacleBasedSampler final : public StateSampler {
 public:
  explicit ObstacleBasedSampler(const CollisionChecker& checker,
                                unsigned attempts = kDefaultSampleAttempts);
  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return "obstacle"; }

 private:
  const CollisionChecker& checker_;
  unsigned attempts_;
};

/// OMPL's MaximizeClearanceValidStateSampler: a valid uniform sample, then `improve_attempts`
/// more, keeping the one with the largest clearance (FCL distance to the world).
class MaxClearanceSampler final : public StateSampler {
 public:
  explicit MaxClearanceSampler(const CollisionChecker& checker, unsigned improve_attempts = 3,
                               unsigned attempts = kDefaultSampleAttempts);
  [[nodiscard]] bool sample(Rng& rng, Pose& out) override;
  [[nodiscard]] std::string_view name() const override { return "maxclear"; }

 private:
  bool uniformValid(Rng& rng, Pose& out);
  const CollisionChecker& checker_;
  unsigned improve_attempts_;
  unsigned attempts_;
};

}  // namespace voxprm
