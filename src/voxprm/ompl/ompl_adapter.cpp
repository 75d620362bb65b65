#include "voxprm/ompl/ompl_adapter.h"
#include "voxprm/core/names.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/GaussianValidStateSampler.h>
#include <ompl/base/samplers/MaximizeClearanceValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <mutex>

#include "voxprm/core/error.h"
#include "voxprm/core/timer.h"

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

namespace voxprm {

Pose poseFromOmpl(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const auto& r = s->rotation();
  return Pose{Vec3(s->getX(), s->getY(), s->getZ()), Quat(r.w, r.x, r.y, r.z)};
}

void poseToOmpl(const Pose& x, ob::State* state) {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(x.p.x(), x.p.y(), x.p.z());
  auto& r = s->rotation();
  r.x = x.q.x();
  r.y = x.q.y();
  r.z = x.q.z();
  r.w = x.q.w();
}

std::shared_ptr<ob::SE3StateSpace> makeOmplSe3Space(const Aabb& bounds) {
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds b(3);
  for (int i = 0; i < 3; ++i) {
    b.setLow(i, bounds.min[i]);
    b.setHigh(i, bounds.max[i]);
  }
  space->setBounds(b);
  return space;
}

namespace {
Aabb boundsOf(const ob::SpaceInformation* si) {
  const auto* se3 = si->getStateSpace()->as<ob::SE3StateSpace>();
  const auto& b = se3->getBounds();
  Aabb box;
  for (int i = 0; i < 3; ++i) {
    box.min[i] = b.low[i];
    box.max[i] = b.high[i];
  }
  return box;
}
}  // namespace

OmplVoxelSampler::OmplVoxelSampler(const ob::SpaceInformation* si,
                                   std::shared_ptr<const VoxelGuide> guide, std::uint64_t seed)
    : ob::ValidStateSampler(si),
      guide_(std::move(guide)),
      rng_(seed),
      bounds_(boundsOf(si)),
      uniform_(si->allocStateSampler()) {
  VOXPRM_DEMAND(guide_ != nullptr, "OmplVoxelSampler needs a guide");
  name_ = "voxprm_voxel";
}

bool OmplVoxelSampler::valid(const Pose& x, ob::State* state) {
  if (guide_->surelyInContact(x.p)) return false;
  poseToOmpl(x, state);
  return si_->isValid(state);
}

bool OmplVoxelSampler::sample(ob::State* state) {
  // voxprm's stream (not OMPL's global RNG), so a seed gives the same states.
  Pose x;
  // OMPL's planners do not say how far a run is, so the bridge share stays at its start.
  if (!guide_->drawValid(
          rng_, bounds_, attempts_, guide_->bridgeShare(0),
          [&](const Pose& p) { return valid(p, state); },
          // OMPL's checker has no cheap verdicts: every verdict is its own, in the bridge test's
          // order a, b, m with its early exits (by_fcl is then never asked).
          [&](const Pose& p) { return std::optional<bool>(valid(p, state)); },
          [&](const Pose& p) { return valid(p, state); }, x))
    return false;
  // The accepted pose, not the last one checked: a Gaussian pair checks both and may keep the
  // first.
  poseToOmpl(x, state);
  return true;
}

bool OmplVoxelSampler::sampleNear(ob::State* state, const ob::State* near, double distance) {
  for (unsigned i = 0; i < attempts_; ++i) {
    uniform_->sampleUniformNear(state, near, distance);
    if (si_->isValid(state)) return true;
  }
  return false;
}

ob::ValidStateSamplerAllocator omplVoxelSamplerAllocator(std::shared_ptr<const VoxelGuide> guide,
                                                         std::uint64_t seed) {
  auto counter = std::make_shared<std::atomic<std::uint64_t>>(0);
  const Rng root(seed);
  return [guide, counter, root](const ob::SpaceInformation* si) -> ob::ValidStateSamplerPtr {
    const std::uint64_t n = counter->fetch_add(1);
    return std::make_shared<OmplVoxelSampler>(si, guide, root.fork(n).next());
  };
}

const std::vector<std::string>& omplSamplerNames() {
  static const std::vector<std::string> names = {"uniform", "gaussian", "obstacle",
                                                 "bridge",  "maxclear", "voxel"};
  return names;
}

namespace {

class CheckerAdapter : public ob::StateValidityChecker {
 public:
  CheckerAdapter(const ob::SpaceInformationPtr& si, const CollisionChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override {
    return checker_.isValid(poseFromOmpl(state));
  }
  double clearance(const ob::State* state) const override {
    return checker_.clearance(poseFromOmpl(state));
  }

 private:
  const CollisionChecker& checker_;
};

/// About 31 years: OMPL's time points (system_clock, nanoseconds since 1970, 64 bits) reach 2262.
constexpr double kOmplLongestLimitS = 1e9;

void seedOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    ::ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed & 0xffffffffu));
  });
}

ob::ValidStateSamplerAllocator omplAllocator(std::string_view name,
                                             std::shared_ptr<const VoxelGuide> guide,
                                             std::uint64_t seed) {
  if (name == "uniform")
    return [](const ob::SpaceInformation* si) {
      return std::make_shared<ob::UniformValidStateSampler>(si);
    };
  if (name == "gaussian")
    return [](const ob::SpaceInformation* si) {
      return std::make_shared<ob::GaussianValidStateSampler>(si);
    };
  if (name == "obstacle")
    return [](const ob::SpaceInformation* si) {
      return std::make_shared<ob::ObstacleBasedValidStateSampler>(si);
    };
  if (name == "bridge")
    return [](const ob::SpaceInformation* si) {
      return std::make_shared<ob::BridgeTestValidStateSampler>(si);
    };
  if (name == "maxclear")
    return [](const ob::SpaceInformation* si) {
      return std::make_shared<ob::MaximizeClearanceValidStateSampler>(si);
    };
  if (name == "voxel") {
    VOXPRM_DEMAND(guide != nullptr, "OMPL run with the voxel sampler needs a guide");
    return omplVoxelSamplerAllocator(std::move(guide), seed);
  }
  requireKnown("OMPL sampler", name, omplSamplerNames());
  VOXPRM_DEMAND(false, "requireKnown accepted an OMPL sampler without an allocator");
}

}  // namespace

OmplRun runOmplPrm(const CollisionChecker& checker, const Pose& start, const Pose& goal,
                   std::string_view sampler, double time_limit_s, std::uint64_t seed,
                   std::shared_ptr<const VoxelGuide> guide) {
  seedOmplOnce(seed);
  const auto allocator = omplAllocator(sampler, guide, seed);
  const std::uint64_t checks0 = checker.counters().state_checks;
  Stopwatch watch;

  auto space = makeOmplSe3Space(checker.space().bounds());
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<CheckerAdapter>(si, checker));
  si->setStateValidityCheckingResolution(checker.space().segmentFraction());
  si->setValidStateSamplerAllocator(allocator);
  si->setup();

  ob::ScopedState<ob::SE3StateSpace> s(space), g(space);
  poseToOmpl(start, s.get());
  poseToOmpl(goal, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto prm = std::make_shared<og::PRM>(si);
  prm->setProblemDefinition(pdef);
  prm->setup();
  // OMPL adds the limit to system_clock's nanoseconds through a (long) cast, which overflows (an
  // instant timeout) long before 1e308 s: a limit past kOmplLongestLimitS is no limit, as a
  // voxprm Deadline's past the clock's range.
  const ob::PlannerStatus status =
      prm->solve(time_limit_s >= kOmplLongestLimitS
                     ? ob::plannerNonTerminatingCondition()
                     : ob::timedPlannerTerminationCondition(std::max(0.0, time_limit_s)));

  OmplRun run;
  run.time_s = watch.seconds() + (sampler == "voxel" && guide ? guide->buildSeconds() : 0.0);
  run.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  run.collision_checks = checker.counters().state_checks - checks0;
  run.roadmap_vertices = prm->milestoneCount();
  run.roadmap_edges = prm->edgeCount();
  if (run.solved) {
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i)
      run.path.push_back(poseFromOmpl(path->getState(i)));
    run.path_length = path->length();
  }
  return run;
}

}  // namespace voxprm
