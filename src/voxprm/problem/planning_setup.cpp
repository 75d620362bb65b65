#include "voxprm/problem/planning_setup.h"

#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/core/timer.h"

namespace voxprm {
namespace {

constexpr double kDefaultTimeLimitS = 60.0;

void checkOptions(const SetupOptions& o) {
  if (o.threads == 0) throw InputError("threads: must be at least 1, got 0");
  if (o.resolution != 0 && (o.resolution < 2 || o.resolution > 2048))
    throw InputError("resolution: must be in 2..2048, got " + std::to_string(o.resolution));
  if (o.relaxation != -1 && (o.relaxation < 0 || o.relaxation > 26))
    throw InputError("relaxation: must be in 0..26, got " + std::to_string(o.relaxation));
}

}  // namespace

PlanningSetup::PlanningSetup(const Problem& problem, const SetupOptions& options)
    : problem_(problem) {
  checkOptions(options);
  const Stopwatch watch;
  checker_ =
      std::make_unique<CollisionChecker>(problem.robot, problem.world, Se3Space(problem.bounds));
  const std::string where = problem.cfg_path.empty() ? problem.name : problem.cfg_path.string();
  for (const auto& [which, pose] :
       {std::pair{"start", problem.start}, std::pair{"goal", problem.goal}}) {
    const Validity v = checker_->classify(pose);
    if (v != Validity::kValid)
      throw InputError(
          where + ": " + which + " pose is invalid: " +
          (v == Validity::kOutOfBounds ? "out of bounds" : "in contact with the world"));
  }
  // Start and goal are free: they seed the voxel samplers' solid fill.
  const SamplerContext context{*checker_,
                               problem.robot,
                               problem.world,
                               options.threads,
                               {problem.start.p, problem.goal.p},
                               options.resolution,
                               options.relaxation};
  prepared_ = prepareSampler(options.sampler, context);
  // A voxel sampler's certificate answers some checks without FCL (same answers).
  checker_->setCertifier(prepared_.certifier);
  preprocess_s_ = watch.seconds();
}

PlanningContext PlanningSetup::planningContext() const {
  return PlanningContext{checker_.get(), problem_.start, problem_.goal, prepared_.allocator,
                         preprocess_s_};
}

double defaultTimeLimitSeconds(const Problem& problem) {
  return problem.time_limit_s > 0.0 ? problem.time_limit_s : kDefaultTimeLimitS;
}

}  // namespace voxprm
