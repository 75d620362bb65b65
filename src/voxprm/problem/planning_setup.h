#pragma once
// A problem wired for planning: its state space, the FCL checker of set-up, the prepared
// sampler, and the checker the planner gets (the FCL checker, wrapped in a CertifiedChecker
// when the sampler's voxel map certifies). One place for what `voxprm plan` and the Python
// module do between loading a problem and making a planner.
#include <memory>
#include <optional>
#include <string>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/se3.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm {

/// How to prepare a problem for planning.
struct SetupOptions {
  /// A samplerNames() entry; a voxel sampler's may carry settings ("voxel:uniform=0.3").
  std::string sampler{"voxel"};
  /// Threads of the sampler's preparation (the voxel map), 1..maxThreads() (core/checks.h).
  unsigned threads{2};
  /// Voxel samplers: grid cells along the bounds' longest axis, 2..2048 (0 = the sampler's own).
  int resolution{0};
  /// Voxel samplers: medial relaxation factor, 0..26 (-1 = the sampler's own).
  int relaxation{-1};
};

/// @throws InputError "resolution: must be in 2..2048, got N" / "relaxation: must be in 0..26,
///         got K" unless the value is in range or the sampler's default (0, -1).
void requireVoxelSettings(int resolution, int relaxation);

/// @throws InputError "<cfg>: start pose (x, y, z = 1, 2, 3) is in contact with the world mesh
///         'env.dae'" (or "is outside the position bounds") when the problem's start or goal is
///         not valid for `checker`.
void requireValidStartGoal(const Problem& problem, const CollisionChecker& checker);

/// The checker and sampler of one problem, ready for makePlanner. Not copyable or movable:
/// the sampler refers to the checker.
class PlanningSetup {
 public:
  /// Builds the FCL checker, checks start and goal with it (so that a bad cfg fails before the
  /// voxel map is built), prepares the sampler and binds it to the planner's checker.
  /// @param problem must outlive the setup (the samplers refer to its meshes)
  /// @throws InputError "threads: must be in 1..16 (8 x the 2 hardware threads), got 0" (the
  ///         bound is core/checks.h's maxThreads()), "resolution: must be in 2..2048, got <n>",
  ///         "relaxation: must be in 0..26, got <n>", the sampler registry's "unknown
  ///         sampler '<name>' (valid: ...)" or bad-setting message, or "<cfg>: start pose is
  ///         invalid: out of bounds" / "... in contact with the world" (same for the goal;
  ///         <cfg> is the problem's cfg path, or its name when built in code).
  PlanningSetup(const Problem& problem, const SetupOptions& options);
  PlanningSetup(const PlanningSetup&) = delete;
  PlanningSetup& operator=(const PlanningSetup&) = delete;

  [[nodiscard]] const Problem& problem() const { return problem_; }
  /// The planner's checker: meshChecker(), certified by the sampler's map when it has one. Its
  /// counters include the set-up's checks.
  [[nodiscard]] const CollisionChecker& checker() const { return bound_->checker(); }
  /// The FCL checker alone (start and goal checks; re-checks that must be FCL's).
  [[nodiscard]] const MeshChecker& meshChecker() const { return *mesh_; }
  [[nodiscard]] const PreparedSampler& sampler() const { return prepared_; }
  /// Wall time (s) of the checker's construction, the start/goal check and the sampler's
  /// preparation.
  [[nodiscard]] double preprocessSeconds() const { return preprocess_s_; }
  /// What makePlanner needs: this checker, the problem's start and goal, the sampler.
  [[nodiscard]] PlanningContext planningContext() const;

 private:
  const Problem& problem_;
  std::unique_ptr<MeshChecker> mesh_;
  PreparedSampler prepared_;
  std::optional<BoundSampler> bound_;
  double preprocess_s_{0.0};
};

/// Seconds a run gets when the caller gives no limit: the cfg's [benchmark] time_limit when
/// positive, else 60.
[[nodiscard]] double defaultTimeLimitSeconds(const Problem& problem);

}  // namespace voxprm
