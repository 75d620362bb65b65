#include "voxprm/problem/planning_setup.h"

#include <sstream>
#include <utility>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/timer.h"

namespace voxprm {
namespace {

constexpr double kDefaultTimeLimitS = 60.0;

}  // namespace

void requireVoxelSettings(int resolution, int relaxation) {
  if (resolution != 0) requireInRange("resolution", resolution, kResolutionRange);
  if (relaxation != -1) requireInRange("relaxation", relaxation, kRelaxationRange);
}

void requireValidStartGoal(const Problem& problem, const CollisionChecker& checker) {
  const std::string where = problem.cfg_path.empty() ? problem.name : problem.cfg_path.string();
  for (const auto& [which, pose] :
       {std::pair{"start", problem.start}, std::pair{"goal", problem.goal}}) {
    const Validity v = checker.classify(pose);
    if (v != Validity::kValid) {
      // Which pose, where, and with what: "start pose (x, y, z = 1, 2, 3) is in contact with the
      // world mesh 'env.dae'".
      std::ostringstream m;
      m << where << ": " << which << " pose (x, y, z = " << pose.p.x() << ", " << pose.p.y() << ", "
        << pose.p.z() << ") is "
        << (v == Validity::kOutOfBounds ? "outside the position bounds"
            : problem.world_path.empty()
                ? std::string("in contact with the world")
                : "in contact with the world mesh '" + problem.world_path.string() + "'");
      throw InputError(m.str());
    }
  }
}

PlanningSetup::PlanningSetup(const Problem& problem, const SetupOptions& options)
    : problem_(problem) {
  requireThreadCount("threads", options.threads);
  requireVoxelSettings(options.resolution, options.relaxation);
  const Stopwatch watch;
  mesh_ = std::make_unique<MeshChecker>(problem.robot, problem.world, Se3Space(problem.bounds));
  requireValidStartGoal(problem, *mesh_);
  // Start and goal are free: they seed the voxel samplers' solid fill.
  const SamplerContext context{*mesh_,
                               problem.robot,
                               problem.world,
                               options.threads,
                               {problem.start.p, problem.goal.p},
                               options.resolution,
                               options.relaxation};
  prepared_ = prepareSampler(options.sampler, context);
  // A voxel sampler's certificate answers some checks without FCL (same answers).
  bound_.emplace(prepared_, *mesh_);
  preprocess_s_ = watch.seconds();
}

PlanningContext PlanningSetup::planningContext() const {
  return PlanningContext{&bound_->checker(), problem_.start, problem_.goal, bound_->allocator(),
                         preprocess_s_};
}

double defaultTimeLimitSeconds(const Problem& problem) {
  return problem.time_limit_s > 0.0 ? problem.time_limit_s : kDefaultTimeLimitS;
}

}  // namespace voxprm
