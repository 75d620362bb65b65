#pragma once
// Helpers of the planner tests: a planning context with uniform sampling on a synthetic
// problem, and exact path equality.
#include <memory>
#include <vector>

#include "synthetic_problems.h"
#include "voxprm/planning/planner.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm::testing {

/// `p`'s checker, start and goal, with uniform valid-state sampling.
inline PlanningContext uniformContext(const SyntheticProblem& p) {
  const CollisionChecker* checker = p.checker.get();
  return {checker, p.start, p.goal,
          [checker] { return std::make_unique<UniformSampler>(*checker); }};
}

/// The same states, bit for bit.
inline bool samePath(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].p != b[i].p || a[i].q.coeffs() != b[i].q.coeffs()) return false;
  return true;
}

}  // namespace voxprm::testing
