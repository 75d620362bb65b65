#pragma once
// voxprm inside OMPL 1.5: the voxel-guided sampler as an ompl::base::ValidStateSampler (for
// SpaceInformation::setValidStateSamplerAllocator, so OMPL's planners, and MoveIt through OMPL,
// can use it), state conversions, and a harness that runs OMPL's PRM (with each OMPL sampler) or
// any of OMPL's single-query geometric planners on a voxprm problem with voxprm's FCL checker
// (the baselines of the head-to-head benchmark); and voxprm's own PRM as an ompl::base::Planner
// (OmplVoxelPrm), for OMPL's Benchmark, SimpleSetup and MoveIt.
//
// Only this layer includes OMPL headers.
#include <ompl/base/Planner.h>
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
#include "voxprm/geometry/mesh.h"
#include "voxprm/planning/roadmap_planner.h"
#include "voxprm/sampling/sampler_registry.h"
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

/// voxprm's PRM as an OMPL geometric planner (OMPL name "VoxelPRM"), on a SpaceInformation whose
/// state space is an SE3StateSpace (or derived).
///
/// With the world and robot meshes, setup() builds what `voxprm plan` builds: the FCL checker on
/// the meshes, the voxel map of the sampler (voxel-guided by default) and the checker certified
/// by it; solve() plans with them, so validity is voxprm's FCL checker on the meshes. The
/// SpaceInformation's validity checker should agree with it: it checks the start states, and
/// it and the motion validator check every state and motion of the path found; a path they
/// reject is not returned (ABORT, with an OMPL_ERROR naming the first state or motion), since
/// the meshes are then not what the SpaceInformation checks.
/// Without meshes (a validity checker is all there is, as in MoveIt), it plans with the
/// SpaceInformation's StateValidityChecker and MotionValidator and samples uniformly (sampler
/// "uniform", voxprm's random streams) or with the SpaceInformation's valid-state sampler
/// (sampler "ompl": whatever allocator the user installed, OMPL's uniform one otherwise); it says
/// so in OMPL's log.
///
/// Goals: a GoalState or GoalStates (each of its states). Any other goal type is refused with
/// UNRECOGNIZED_GOAL_TYPE and an OMPL_ERROR naming it. The roadmap is multi-query: a second
/// solve() starts from the roadmap the first left; clear() empties it and restarts the random
/// streams. The returned path (an exact solution, PathGeometric) runs from a start state to a
/// goal state, exactly those states, each motion re-checked 10 times finer than the space's
/// resolution. solve() never returns an approximate solution: TIMEOUT when the termination
/// condition comes first.
///
/// Parameters (declareParam, so ParamSet::setParam and OMPL's Benchmark see them): seed, threads
/// (0 = 2 with meshes, 1 without, since a user's validity checker need not be thread-safe),
/// variant (prm, lazyprm, prmstar), sampler (a voxprm sampler name, e.g. voxel, medial,
/// "voxel:uniform=0.3"; without meshes uniform or ompl), resolution (voxel cells along the
/// longest axis, 0 = the sampler's own) and relaxation (-1 = the sampler's own). Changing one
/// after setup() takes effect at the next setup(), which rebuilds the map.
///
/// The voxel map is built in setup(), which OMPL's Benchmark and SimpleSetup call outside the
/// solve's timing: its wall time is voxelMapSeconds(), the progress property "voxel map build
/// time REAL" and an OMPL_INFORM line, so that it can be added to the solve time.
class OmplVoxelPrm : public ::ompl::base::Planner {
 public:
  /// Without meshes: OMPL's validity checker and motion validator.
  explicit OmplVoxelPrm(const ::ompl::base::SpaceInformationPtr& si);
  /// With the world mesh (world frame) and the robot mesh (robot frame: a state places it).
  OmplVoxelPrm(const ::ompl::base::SpaceInformationPtr& si, TriangleMesh world, TriangleMesh robot);
  ~OmplVoxelPrm() override;

  using ::ompl::base::Planner::solve;  // solve(seconds)
  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  /// The roadmap's vertices and (both directions of) its edges; lazyprm's unchecked edges
  /// included. The states stay owned by the planner until clear() or its destruction.
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  /// Wall time (s) of the last setup()'s map build (the checker, the sampler's voxel map); 0
  /// without meshes.
  [[nodiscard]] double voxelMapSeconds() const { return map_s_; }
  [[nodiscard]] bool hasMeshes() const { return meshes_ != nullptr; }
  /// The roadmap (empty before the first solve).
  [[nodiscard]] std::size_t roadmapVertexCount() const;
  [[nodiscard]] std::size_t roadmapEdgeCount() const;

  void setSeed(std::uint64_t seed);
  [[nodiscard]] std::uint64_t getSeed() const { return config_.seed; }
  /// @throws std::invalid_argument outside 0..maxThreads() (setParam then returns false)
  void setThreads(unsigned threads);
  [[nodiscard]] unsigned getThreads() const { return threads_; }
  /// @throws std::invalid_argument for a name other than prm, lazyprm, prmstar
  void setVariant(const std::string& name);
  [[nodiscard]] std::string getVariant() const;
  /// Checked at setup() (InputError for an unknown name or setting).
  void setSampler(const std::string& name);
  [[nodiscard]] const std::string& getSampler() const { return sampler_; }
  /// @throws std::invalid_argument outside 2..2048 and not 0
  void setResolution(int cells);
  [[nodiscard]] int getResolution() const { return resolution_; }
  /// @throws std::invalid_argument outside 0..26 and not -1
  void setRelaxation(int relaxation);
  [[nodiscard]] int getRelaxation() const { return relaxation_; }

 private:
  struct Meshes {
    TriangleMesh world;
    TriangleMesh robot;
  };
  class SiChecker;
  void declareParams();
  void invalidate();
  void build();
  [[nodiscard]] unsigned threadCount() const;
  void makeRoadmap();
  void freeDataStates() const;

  std::unique_ptr<const Meshes> meshes_;
  PlannerConfig config_;
  unsigned threads_{0};
  PrmVariant variant_{PrmVariant::kPrm};
  std::string sampler_;
  int resolution_{0};
  int relaxation_{-1};
  double map_s_{0.0};
  // Built by setup(), in this order (each refers to the ones before).
  std::unique_ptr<Se3Space> space_;
  std::unique_ptr<const CollisionChecker> base_checker_;
  PreparedSampler prepared_;
  std::unique_ptr<BoundSampler> bound_;
  const CollisionChecker* checker_{nullptr};  ///< the planner's: bound_'s, or base_checker_
  StateSamplerAllocator allocator_;
  std::unique_ptr<RoadmapPlanner> roadmap_;
  mutable std::vector<::ompl::base::State*> data_states_;
};

}  // namespace voxprm
