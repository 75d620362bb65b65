#include "voxprm/planning/planner.h"

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/planning/portfolio.h"
#include "voxprm/planning/prm.h"
#include "voxprm/planning/rrt_connect.h"

namespace voxprm {

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInvalidStart:
      return "invalid start";
    case PlanStatus::kInvalidGoal:
      return "invalid goal";
  }
  return "unknown";
}

std::vector<std::string> plannerNames() {
  return {"prm", "lazyprm", "prmstar", "rrtconnect", "portfolio"};
}

std::vector<std::string> roadmapPlannerNames() { return {"prm", "lazyprm", "prmstar"}; }

void validatePlannerConfig(const PlannerConfig& config) {
  requireThreadCount("planner threads", config.threads);
  requireAtLeast("planner batch size", config.batch_size, 1);
  // validNeighborRotationWeight's rule, with the shared message.
  requireNonNegative("planner neighbour rotation weight", config.neighbor_rotation_weight);
  requireInHalfOpenInterval("planner re-validation scale", config.revalidate_scale, 0.0, 1.0);
  requireZeroOrAtLeast("planner cycle stretch", config.cycle_stretch, 1.0);
}

std::unique_ptr<Planner> makePlanner(std::string_view name, PlanningContext context,
                                     const PlannerConfig& config) {
  validatePlannerConfig(config);
  VOXPRM_DEMAND(context.checker != nullptr, "a planner needs a collision checker");
  VOXPRM_DEMAND(context.sampler != nullptr, "a planner needs a sampler allocator");
  requireKnown("planner", name, plannerNames());
  if (name == "rrtconnect") return std::make_unique<RrtConnect>(std::move(context), config);
  if (name == "portfolio") return std::make_unique<Portfolio>(std::move(context), config);
  PrmVariant variant = PrmVariant::kPrm;
  if (name == "prm") {
    variant = PrmVariant::kPrm;
  } else if (name == "lazyprm") {
    variant = PrmVariant::kLazyPrm;
  } else if (name == "prmstar") {
    variant = PrmVariant::kPrmStar;
  }
  return std::make_unique<Prm>(variant, std::move(context), config);
}

}  // namespace voxprm
