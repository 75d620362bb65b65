#include "voxprm/ompl/ompl_adapter.h"
#include "voxprm/core/names.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/GaussianValidStateSampler.h>
#include <ompl/base/samplers/MaximizeClearanceValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <mutex>

#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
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

/// One planner of omplPlannerNames: its name, whether it optimizes, and its constructor.
struct PlannerEntry {
  const char* name;
  bool optimizes;
  ob::PlannerPtr (*make)(const ob::SpaceInformationPtr&);
};

template <class P>
ob::PlannerPtr makeOf(const ob::SpaceInformationPtr& si) {
  return std::make_shared<P>(si);
}

// Feasibility planners first, then the optimizing ones; each OMPL class with its defaults.
constexpr std::array kPlanners = {
    PlannerEntry{"rrt", false, makeOf<og::RRT>},
    PlannerEntry{"rrtconnect", false, makeOf<og::RRTConnect>},
    PlannerEntry{"lazyrrt", false, makeOf<og::LazyRRT>},
    PlannerEntry{"trrt", false, makeOf<og::TRRT>},
    PlannerEntry{"bitrrt", false, makeOf<og::BiTRRT>},
    PlannerEntry{"rlrt", false, makeOf<og::RLRT>},
    PlannerEntry{"birlrt", false, makeOf<og::BiRLRT>},
    PlannerEntry{"est", false, makeOf<og::EST>},
    PlannerEntry{"biest", false, makeOf<og::BiEST>},
    PlannerEntry{"projest", false, makeOf<og::ProjEST>},
    PlannerEntry{"sbl", false, makeOf<og::SBL>},
    PlannerEntry{"kpiece", false, makeOf<og::KPIECE1>},
    PlannerEntry{"bkpiece", false, makeOf<og::BKPIECE1>},
    PlannerEntry{"lbkpiece", false, makeOf<og::LBKPIECE1>},
    PlannerEntry{"stride", false, makeOf<og::STRIDE>},
    PlannerEntry{"pdst", false, makeOf<og::PDST>},
    PlannerEntry{"prm", false, makeOf<og::PRM>},
    PlannerEntry{"lazyprm", false, makeOf<og::LazyPRM>},
    PlannerEntry{"rrtstar", true, makeOf<og::RRTstar>},
    PlannerEntry{"rrtsharp", true, makeOf<og::RRTsharp>},
    PlannerEntry{"rrtxstatic", true, makeOf<og::RRTXstatic>},
    PlannerEntry{"prmstar", true, makeOf<og::PRMstar>},
    PlannerEntry{"lazyprmstar", true, makeOf<og::LazyPRMstar>},
    PlannerEntry{"fmt", true, makeOf<og::FMT>},
    PlannerEntry{"bfmt", true, makeOf<og::BFMT>},
    PlannerEntry{"bitstar", true, makeOf<og::BITstar>},
    PlannerEntry{"abitstar", true, makeOf<og::ABITstar>},
    PlannerEntry{"aitstar", true, makeOf<og::AITstar>},
    PlannerEntry{"sst", true, makeOf<og::SST>},
};

const PlannerEntry& plannerEntry(std::string_view name) {
  for (const PlannerEntry& e : kPlanners)
    if (name == e.name) return e;
  requireKnown("OMPL planner", name, omplPlannerNames());
  VOXPRM_DEMAND(false, "requireKnown accepted an OMPL planner without an entry");
}

std::vector<Pose> posesOf(const og::PathGeometric& path) {
  std::vector<Pose> poses;
  poses.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    poses.push_back(poseFromOmpl(path.getState(i)));
  return poses;
}

}  // namespace

const std::vector<std::string>& omplPlannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const PlannerEntry& e : kPlanners) v.emplace_back(e.name);
    return v;
  }();
  return names;
}

bool omplPlannerOptimizes(std::string_view name) { return plannerEntry(name).optimizes; }

namespace {

/// A planner with its SpaceInformation and problem definition, set up as a run sets them up.
struct OmplSetup {
  std::shared_ptr<ob::SE3StateSpace> space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  ob::PlannerPtr planner;
};

OmplSetup setUpOmpl(const CollisionChecker& checker, const Pose& start, const Pose& goal,
                    const PlannerEntry& entry, const ob::ValidStateSamplerAllocator& allocator) {
  OmplSetup o;
  o.space = makeOmplSe3Space(checker.space().bounds());
  o.si = std::make_shared<ob::SpaceInformation>(o.space);
  o.si->setStateValidityChecker(std::make_shared<CheckerAdapter>(o.si, checker));
  o.si->setStateValidityCheckingResolution(checker.space().segmentFraction());
  if (allocator) o.si->setValidStateSamplerAllocator(allocator);
  o.si->setup();

  ob::ScopedState<ob::SE3StateSpace> s(o.space), g(o.space);
  poseToOmpl(start, s.get());
  poseToOmpl(goal, g.get());
  o.pdef = std::make_shared<ob::ProblemDefinition>(o.si);
  o.pdef->setStartAndGoalStates(s, g);
  if (entry.optimizes) {
    // Any path satisfies the objective: the planner returns its first one.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(o.si);
    objective->setCostThreshold(objective->infiniteCost());
    o.pdef->setOptimizationObjective(objective);
  }
  o.planner = entry.make(o.si);
  o.planner->setProblemDefinition(o.pdef);
  o.planner->setup();
  return o;
}

std::string statusName(ob::PlannerStatus::StatusType status) {
  switch (status) {
    case ob::PlannerStatus::EXACT_SOLUTION:
      return "solved";
    case ob::PlannerStatus::TIMEOUT:
      return "timeout";
    case ob::PlannerStatus::APPROXIMATE_SOLUTION:
      return "approximate solution";
    case ob::PlannerStatus::INVALID_START:
      return "invalid start";
    case ob::PlannerStatus::INVALID_GOAL:
      return "invalid goal";
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE:
      return "unrecognized goal type";
    case ob::PlannerStatus::CRASH:
      return "crash";
    case ob::PlannerStatus::ABORT:
      return "abort";
    default:
      return "unknown";
  }
}

}  // namespace

std::map<std::string, std::string> omplPlannerSettings(const CollisionChecker& checker,
                                                       const Pose& start, const Pose& goal,
                                                       std::string_view planner,
                                                       std::uint64_t seed) {
  const PlannerEntry& entry = plannerEntry(planner);
  seedOmplOnce(seed);
  const OmplSetup o = setUpOmpl(checker, start, goal, entry, {});
  std::map<std::string, std::string> settings;
  o.planner->params().getParams(settings);
  o.si->params().getParams(settings);
  settings["name"] = o.planner->getName();
  return settings;
}

OmplRun runOmplPlanner(const CollisionChecker& checker, const Pose& start, const Pose& goal,
                       std::string_view planner, std::string_view sampler, double time_limit_s,
                       std::uint64_t seed, std::shared_ptr<const VoxelGuide> guide, bool simplify) {
  const PlannerEntry& entry = plannerEntry(planner);
  const bool takes_sampler = planner == "prm" || planner == "prmstar";
  if (!sampler.empty() && !takes_sampler)
    throw InputError("OMPL planner '" + std::string(planner) +
                     "' draws its own states: a valid-state sampler ('" + std::string(sampler) +
                     "') applies to prm and prmstar only");
  seedOmplOnce(seed);
  ob::ValidStateSamplerAllocator allocator;
  if (!sampler.empty()) allocator = omplAllocator(sampler, guide, seed);
  const CheckCounters checks0 = checker.counters();
  Stopwatch watch;

  const OmplSetup o = setUpOmpl(checker, start, goal, entry, allocator);
  const ob::PlannerPtr& p = o.planner;
  const ob::SpaceInformationPtr& si = o.si;
  const ob::ProblemDefinitionPtr& pdef = o.pdef;
  // OMPL adds the limit to system_clock's nanoseconds through a (long) cast, which overflows (an
  // instant timeout) long before 1e308 s: a limit past kOmplLongestLimitS is no limit, as a
  // voxprm Deadline's past the clock's range.
  const ob::PlannerStatus status =
      p->solve(time_limit_s >= kOmplLongestLimitS
                   ? ob::plannerNonTerminatingCondition()
                   : ob::timedPlannerTerminationCondition(std::max(0.0, time_limit_s)));

  OmplRun run;
  run.solve_s = watch.seconds();
  run.time_s = run.solve_s + (sampler == "voxel" && guide ? guide->buildSeconds() : 0.0);
  run.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  run.status = statusName(status);
  run.rss_bytes = currentRssBytes();  // the planner's graph still held, as OMPL's Benchmark
  run.checks = checker.counters() - checks0;
  run.collision_checks = run.checks.state_checks;
  if (const auto* prm = dynamic_cast<const og::PRM*>(p.get())) {
    run.roadmap_vertices = prm->milestoneCount();
    run.roadmap_edges = prm->edgeCount();
  } else {
    ob::PlannerData data(si);
    p->getPlannerData(data);
    run.roadmap_vertices = data.numVertices();
    run.roadmap_edges = data.numEdges();
  }
  if (!run.solved) return run;
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  run.path = posesOf(*path);
  run.path_length = path->length();
  if (simplify) {
    og::PathGeometric copy(*path);
    const CheckCounters checks1 = checker.counters();
    Stopwatch simplify_watch;
    og::PathSimplifier simplifier(si, pdef->getGoal(), pdef->getOptimizationObjective());
    run.simplify_ok = simplifier.simplifyMax(copy);
    run.simplify_s = simplify_watch.seconds();
    run.simplify_checks = checker.counters() - checks1;
    run.simplified = true;
    run.simplified_path = posesOf(copy);
    run.simplified_length = copy.length();
  }
  return run;
}

OmplRun runOmplPrm(const CollisionChecker& checker, const Pose& start, const Pose& goal,
                   std::string_view sampler, double time_limit_s, std::uint64_t seed,
                   std::shared_ptr<const VoxelGuide> guide) {
  return runOmplPlanner(checker, start, goal, "prm", sampler, time_limit_s, seed, std::move(guide));
}

}  // namespace voxprm
