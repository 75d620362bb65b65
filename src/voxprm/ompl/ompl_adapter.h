#pragma once
// voxprm inside OMPL 1.5: the voxel-guided sampler as an ompl::base::ValidStateSampler (for
// SpaceInformation::setValidStateSamplerAllocator, so OMPL's planners, and MoveIt through OMPL,
// can use it), state conversions, and a harness that runs OMPL's PRM (with each OMPL sampler) or
// any of OMPL's single-query geometric planners on a voxprm problem with voxprm's FCL checker
// (the baselines of the head-to-head benchmark).
//
// Only this layer includes OMPL headers.
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/collision/check_counters.h"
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

/// OMPL 1.5's geometric planners that voxprm runs (`voxprm bench --ompl-planners`), by the
/// names of its CLI, in the order --help lists them: every single-threaded geometric planner that
/// solves a single start/goal query on the SpaceInformation alone and returns its first path.
/// Feasibility planners: rrt, rrtconnect, lazyrrt, trrt, bitrrt, rlrt, birlrt, est, biest,
/// projest, sbl, kpiece, bkpiece, lbkpiece, stride, pdst, prm, lazyprm; and the asymptotically
/// optimal ones, run to their first path (omplPlannerOptimizes): rrtstar, rrtsharp, rrtxstatic,
/// prmstar, lazyprmstar, fmt, bfmt, bitstar, abitstar, aitstar, sst. Left out: LBTRRT and
/// LazyLBTRRT, which keep growing to the time limit whatever the objective, and SPARS and
/// SPARStwo, which keep building their spanner (measured on Easy: all four returned at the
/// limit); the multi-threaded pRRT, pSBL, CForest and AnytimePathShortening; InformedRRT* and
/// SORRT*, which are RRT* until the first path; and the planners that need more than a
/// SpaceInformation (TSRRT a task space, VFRRT a vector field, XXL a decomposition, QRRT a space
/// hierarchy, Lightning and Thunder an experience database).
[[nodiscard]] const std::vector<std::string>& omplPlannerNames();

/// Whether the named planner optimizes path length (it would run to the time limit): it is then
/// handed OMPL's path-length objective with an infinite cost threshold, so that its first path
/// satisfies it and it returns that path. Its own settings stay OMPL's defaults.
/// @pre name is one of omplPlannerNames()
[[nodiscard]] bool omplPlannerOptimizes(std::string_view name);

/// Outcome of one OMPL run.
struct OmplRun {
  bool solved{false};
  /// OMPL's PlannerStatus: "solved" (an exact solution), "timeout", "approximate solution",
  /// "invalid start", "invalid goal", "unrecognized goal type", "crash", "abort" or "unknown".
  std::string status{"unknown"};
  /// The process's resident set size (VmRSS) right after the solve, the planner's graph still
  /// held (OMPL's Benchmark measures its "memory" there); 0 when unknown.
  std::uint64_t rss_bytes{0};
  /// Wall time of the set-up (SpaceInformation, problem definition, planner) and the solve, to
  /// the first path (+ the guide's build time, when the voxel sampler was used); not the
  /// simplification's.
  double time_s{0};
  /// Wall time of the set-up and solve alone (time_s without the guide's build).
  double solve_s{0};
  std::uint64_t collision_checks{0};  ///< state checks of the set-up and solve
  CheckCounters checks;               ///< the checker's counters over the set-up and solve
  /// The planner's graph at the end (PRM: its milestones; tree planners: the trees' states).
  std::size_t roadmap_vertices{0};
  std::size_t roadmap_edges{0};
  std::vector<Pose> path;  ///< as the planner returned it
  double path_length{0};   ///< OMPL's PathGeometric::length of it
  /// og::PathSimplifier::simplifyMax of a copy of `path` (only with `simplify` and solved).
  bool simplified{false};
  bool simplify_ok{false};        ///< simplifyMax's own verdict (its checkAndRepair succeeded)
  double simplify_s{0};           ///< wall time of the simplifier's construction and simplifyMax
  CheckCounters simplify_checks;  ///< the checker's counters over the simplification
  std::vector<Pose> simplified_path;
  double simplified_length{0};
};

/// Runs an OMPL geometric planner (omplPlannerNames, OMPL's default settings) from start to goal
/// with validity from `checker` (voxprm's FCL checker), OMPL's discrete motion validator at the
/// checker's segment fraction, until solved or `time_limit_s` (past 1e9 s, which OMPL's clock
/// arithmetic would overflow, no limit). Only an exact solution counts as solved.
/// `sampler` is the valid-state sampler of "prm" and "prmstar" (omplSamplerNames; empty =
/// OMPL's default, uniform); the other planners draw states their own way and take none.
/// With `simplify`, a solved path is then simplified as OMPL's SimpleSetup does
/// (og::PathSimplifier over the problem's goal and objective, simplifyMax), timed apart.
/// OMPL's random numbers: as runOmplPrm.
/// @param guide the voxel guide for sampler "voxel" (ignored otherwise)
/// @throws InputError for an unknown planner or sampler name (listing the valid ones), or a
///         sampler given to a planner that takes none
[[nodiscard]] OmplRun runOmplPlanner(const CollisionChecker& checker, const Pose& start,
                                     const Pose& goal, std::string_view planner,
                                     std::string_view sampler, double time_limit_s,
                                     std::uint64_t seed,
                                     std::shared_ptr<const VoxelGuide> guide = nullptr,
                                     bool simplify = false);

/// The named planner's settings as OMPL's Benchmark logs them (its "common properties"): the
/// planner's ParamSet and the SpaceInformation's, after the set-up of a run on this problem
/// (OMPL's defaults; some, as a tree planner's range, come from the space), and "name", OMPL's
/// name of the planner ("RRTConnect"). Seeds OMPL as a run does (runOmplPrm), constructing a
/// planner draws from OMPL's seed stream: call it after the runs whose random numbers matter.
/// @pre planner is one of omplPlannerNames()
[[nodiscard]] std::map<std::string, std::string> omplPlannerSettings(
    const CollisionChecker& checker, const Pose& start, const Pose& goal, std::string_view planner,
    std::uint64_t seed);

/// Runs ompl::geometric::PRM (k = 10 nearest, its defaults) from start to goal with the given
/// OMPL sampler, validity from `checker` (voxprm's FCL checker), OMPL's discrete motion validator
/// at the checker's segment fraction, until solved or `time_limit_s` (past 1e9 s, which OMPL's
/// clock arithmetic would overflow, no limit): runOmplPlanner with planner "prm", no
/// simplification.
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
