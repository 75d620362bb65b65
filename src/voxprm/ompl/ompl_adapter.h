#pragma once
// voxprm inside OMPL 1.5: the voxel-guided sampler as an ompl::base::ValidStateSampler (for
// SpaceInformation::setValidStateSamplerAllocator, so OMPL's planners, and MoveIt through OMPL,
// can use it), state conversions, and a harness that runs OMPL's PRM on a voxprm problem with
// voxprm's FCL checker (the baseline of the head-to-head benchmark).
//
// Only this layer includes OMPL headers.
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/sampling/voxel_sampler.h"

namespace voxprm {

/// Reads a state of ompl::base::SE3StateSpace.
[[nodiscard]] Pose poseFromOmpl(const ::ompl::base::State* state);
/// Writes a state of ompl::base::SE3StateSpace.
void poseToOmpl(const Pose& x, ::ompl::base::State* state);
/// OMPL's SE(3) space over `bounds` (weights 1 and 1, as OMPL.app).
[[nodiscard]] std::shared_ptr<::ompl::base::SE3StateSpace> makeOmplSe3Space(const Aabb& bounds);

/// The voxel-guided sampler for OMPL. Candidates come from the shared VoxelGuide; validity is
/// OMPL's (SpaceInformation::isValid, i.e. the user's StateValidityChecker), so it works with
/// any checker. Randomness comes from a voxprm::Rng seeded explicitly.
class OmplVoxelSampler : public ::ompl::base::ValidStateSampler {
 public:
  /// @pre si's state space is an SE3StateSpace (or derived); guide built over its bounds
  OmplVoxelSampler(const ::ompl::base::SpaceInformation* si,
                   std::shared_ptr<const VoxelGuide> guide, std::uint64_t seed);
  bool sample(::ompl::base::State* state) override;
  /// A valid state within `distance` of `near` (Gaussian candidates, OMPL's attempt budget).
  bool sampleNear(::ompl::base::State* state, const ::ompl::base::State* near,
                  double distance) override;

 private:
  bool valid(const Pose& x, ::ompl::base::State* state);
  std::shared_ptr<const VoxelGuide> guide_;
  Rng rng_;
  Aabb bounds_;
  ::ompl::base::StateSamplerPtr uniform_;
};

/// An allocator for SpaceInformation::setValidStateSamplerAllocator. Each allocated sampler
/// gets the stream seed.fork(n) for the n-th allocation, so runs are reproducible.
[[nodiscard]] ::ompl::base::ValidStateSamplerAllocator omplVoxelSamplerAllocator(
    std::shared_ptr<const VoxelGuide> guide, std::uint64_t seed);

/// OMPL's samplers by the names voxprm's CLI uses: uniform, gaussian, obstacle, bridge,
/// maxclear, and (ours inside OMPL) voxel.
[[nodiscard]] const std::vector<std::string>& omplSamplerNames();

/// Outcome of one OMPL PRM run.
struct OmplRun {
  bool solved{false};
  double time_s{0};  ///< wall time of setup + solve (+ the guide's build time, when used)
  std::uint64_t collision_checks{0};
  std::size_t roadmap_vertices{0};
  std::size_t roadmap_edges{0};
  std::vector<Pose> path;
  double path_length{0};
};

/// Runs ompl::geometric::PRM (k = 10 nearest, its defaults) from start to goal with the given
/// OMPL sampler, validity from `checker` (voxprm's FCL checker), OMPL's discrete motion validator
/// at the checker's segment fraction, until solved or `time_limit_s` (past 1e9 s, which OMPL's
/// clock arithmetic would overflow, no limit).
/// OMPL's random numbers: ompl::RNG::setSeed(seed mod 2^32) (OMPL's seeds are 32 bits; it makes
/// 0 a 1) is applied once per process, with the first call's seed (OMPL allows no more), so a
/// sequence of runs in one process is reproducible as a whole. The voxel sampler takes all 64
/// bits (omplVoxelSamplerAllocator).
/// @param guide the voxel guide for sampler "voxel" (ignored otherwise)
/// @throws InputError for an unknown sampler name (listing the valid ones)
[[nodiscard]] OmplRun runOmplPrm(const CollisionChecker& checker, const Pose& start,
                                 const Pose& goal, std::string_view sampler, double time_limit_s,
                                 std::uint64_t seed,
                                 std::shared_ptr<const VoxelGuide> guide = nullptr);

}  // namespace voxprm
