#include "voxprm/planning/planner.h"

#include <sstream>
#include "voxprm/core/names.h"

#include "voxprm/core/error.h"
#include "voxprm/planning/prm.h"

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

std::vector<std::string> plannerNames() { return {"prm", "lazyprm", "prmstar"}; }

void validatePlannerConfig(const PlannerConfig& config) {
  if (config.threads == 0) throw InputError("planner threads must be at least 1, got 0");
  if (config.batch_size == 0) throw InputError("planner batch size must be at least 1, got 0");
  if (!validNeighborRotationWeight(config.neighbor_rotation_weight)) {
    std::ostringstream m;
    m << "planner neighbour rotation weight must be finite and at least 0, got "
      << config.neighbor_rotation_weight;
    throw InputError(m.str());
  }
  if (!(config.revalidate_scale > 0.0 && config.revalidate_scale <= 1.0))
    throw InputError("planner re-validation scale must be in (0, 1], got " +
                     std::to_string(config.revalidate_scale));
}

std::unique_ptr<Planner> makePlanner(std::string_view name, PlanningContext context,
                                     const PlannerConfig& config) {
  validatePlannerConfig(config);
  VOXPRM_DEMAND(context.checker != nullptr, "a planner needs a collision checker");
  VOXPRM_DEMAND(context.sampler != nullptr, "a planner needs a sampler allocator");
  requireKnown("planner", name, plannerNames());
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
