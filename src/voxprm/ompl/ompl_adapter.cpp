#include "voxprm/ompl/ompl_adapter.h"
#include "voxprm/core/names.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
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
#include <stdexcept>
#include <stop_token>
#include <thread>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/timer.h"
#include "voxprm/sampling/uniform_sampler.h"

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

// ---- OmplVoxelPrm ----

/// The SpaceInformation as a voxprm checker: its StateValidityChecker for states, its
/// MotionValidator for motions (a finer scale adds the interior states at that scale).
class OmplVoxelPrm::SiChecker final : public CollisionChecker {
 public:
  SiChecker(const ob::SpaceInformation* si, const Se3Space& space) : si_(si), space_(space) {}
  [[nodiscard]] const Se3Space& space() const override { return space_; }
  [[nodiscard]] Validity classify(const Pose& x) const override {
    counts_.add(Count::kStateChecks);
    ob::ScopedState<> s(si_->getStateSpace());
    poseToOmpl(x, s.get());
    if (!si_->satisfiesBounds(s.get())) return Validity::kOutOfBounds;
    counts_.add(Count::kFclCalls);
    return si_->isValid(s.get()) ? Validity::kValid : Validity::kInContact;
  }
  [[nodiscard]] std::optional<bool> settle(const Pose& x) const override {
    counts_.add(Count::kStateChecks);
    if (!space_.bounds().contains(x.p)) return false;
    return std::nullopt;
  }
  [[nodiscard]] bool inContact(const Pose& x) const override {
    counts_.add(Count::kFclCalls);
    ob::ScopedState<> s(si_->getStateSpace());
    poseToOmpl(x, s.get());
    return !si_->isValid(s.get());
  }
  [[nodiscard]] double clearance(const Pose& x) const override {
    counts_.add(Count::kFclCalls);
    ob::ScopedState<> s(si_->getStateSpace());
    poseToOmpl(x, s.get());
    return si_->getStateValidityChecker()->clearance(s.get());
  }
  [[nodiscard]] double robotRmsRadius() const override { return 0.0; }
  [[nodiscard]] CheckCounters counters() const override { return counts_.snapshot(); }
  [[nodiscard]] bool checkMotion(const Pose& a, const Pose& b,
                                 double segment_scale = 1.0) const override {
    counts_.add(Count::kMotionChecks);
    ob::ScopedState<> sa(si_->getStateSpace()), sb(si_->getStateSpace());
    poseToOmpl(a, sa.get());
    poseToOmpl(b, sb.get());
    if (!si_->checkMotion(sa.get(), sb.get())) return false;
    if (segment_scale >= 1.0) return true;
    const unsigned n = segmentCount(a, b, segment_scale);
    for (unsigned i = 1; i < n; ++i)
      if (inContactOrOut(space_.interpolate(a, b, static_cast<double>(i) / n))) return false;
    return true;
  }
  [[nodiscard]] bool checkEdge(const Pose& a, const Pose& b) const override {
    return checkMotion(a, b);
  }
  [[nodiscard]] bool motionCertified(const Pose&, const Pose&) const override { return false; }
  [[nodiscard]] MotionFault firstInvalid(const Pose& a, const Pose& b,
                                         double segment_scale = 1.0) const override {
    counts_.add(Count::kMotionChecks);
    MotionFault f;
    f.segments = segmentCount(a, b, segment_scale);
    for (unsigned i = 1; i <= f.segments; ++i) {
      const Pose x = space_.interpolate(a, b, static_cast<double>(i) / f.segments);
      const Validity v = classify(x);
      if (v != Validity::kValid) {
        f.valid = false;
        f.index = i;
        f.t = static_cast<double>(i) / f.segments;
        f.pose = x;
        f.reason = v;
        break;
      }
    }
    return f;
  }

 private:
  bool inContactOrOut(const Pose& x) const { return classify(x) != Validity::kValid; }
  const ob::SpaceInformation* si_;
  Se3Space space_;
  mutable AtomicCheckCounters counts_;
};

namespace {

/// The SpaceInformation's valid-state sampler (whatever allocator the user installed) as a
/// voxprm sampler. It draws with OMPL's random numbers, not the Rng it is handed.
class SiSampler final : public StateSampler {
 public:
  SiSampler(ob::ValidStateSamplerPtr sampler, const ob::SpaceInformation* si)
      : sampler_(std::move(sampler)), state_(si->getStateSpace()) {}
  bool sample(Rng& /*rng*/, Pose& out) override {
    ++stats_.calls;
    if (!sampler_->sample(state_.get())) return false;
    ++stats_.successes;
    out = poseFromOmpl(state_.get());
    return true;
  }
  [[nodiscard]] std::string_view name() const override { return "ompl"; }

 private:
  ob::ValidStateSamplerPtr sampler_;
  ob::ScopedState<> state_;
};

constexpr unsigned kDefaultThreadsWithMeshes = 2;

}  // namespace

OmplVoxelPrm::OmplVoxelPrm(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "VoxelPRM"), sampler_("uniform") {
  specs_.approximateSolutions = false;
  specs_.multithreaded = true;
  specs_.optimizingPaths = false;
  // Every goal reaches solve(), which names the types it takes (GoalState, GoalStates).
  specs_.recognizedGoal = ob::GOAL_ANY;
  declareParams();
  addPlannerProgressProperty("voxel map build time REAL",
                             [this] { return std::to_string(map_s_); });
}

OmplVoxelPrm::OmplVoxelPrm(const ob::SpaceInformationPtr& si, TriangleMesh world,
                           TriangleMesh robot)
    : OmplVoxelPrm(si) {
  meshes_ = std::make_unique<const Meshes>(Meshes{std::move(world), std::move(robot)});
  sampler_ = "voxel";
}

OmplVoxelPrm::~OmplVoxelPrm() { freeDataStates(); }

void OmplVoxelPrm::declareParams() {
  params_.declareParam<unsigned long>(
      "seed", [this](unsigned long v) { setSeed(v); },
      [this] { return static_cast<unsigned long>(getSeed()); });
  params_.declareParam<unsigned>(
      "threads", [this](unsigned v) { setThreads(v); }, [this] { return getThreads(); });
  params_.declareParam<std::string>(
      "variant", [this](const std::string& v) { setVariant(v); }, [this] { return getVariant(); });
  params_.declareParam<std::string>(
      "sampler", [this](const std::string& v) { setSampler(v); }, [this] { return getSampler(); });
  params_.declareParam<int>(
      "resolution", [this](int v) { setResolution(v); }, [this] { return getResolution(); });
  params_.declareParam<int>(
      "relaxation", [this](int v) { setRelaxation(v); }, [this] { return getRelaxation(); });
  params_["threads"].setRangeSuggestion("0:1:" + std::to_string(maxThreads()));
  params_["variant"].setRangeSuggestion("prm,lazyprm,prmstar");
  params_["resolution"].setRangeSuggestion("0:1:2048");
  params_["relaxation"].setRangeSuggestion("-1:1:26");
}

void OmplVoxelPrm::setSeed(std::uint64_t seed) {
  config_.seed = seed;
  roadmap_.reset();
}

void OmplVoxelPrm::setThreads(unsigned threads) {
  if (threads != 0) {
    try {
      requireThreadCount("threads", threads);
    } catch (const InputError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  threads_ = threads;
  roadmap_.reset();
}

void OmplVoxelPrm::setVariant(const std::string& name) {
  try {
    variant_ = prmVariant(name);
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());
  }
  roadmap_.reset();
}

std::string OmplVoxelPrm::getVariant() const { return std::string(prmVariantName(variant_)); }

void OmplVoxelPrm::setSampler(const std::string& name) {
  if (name == sampler_) return;
  sampler_ = name;
  invalidate();
}

void OmplVoxelPrm::setResolution(int cells) {
  try {
    if (cells != 0) requireInRange("resolution", cells, kResolutionRange);
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());
  }
  if (cells == resolution_) return;
  resolution_ = cells;
  invalidate();
}

void OmplVoxelPrm::setRelaxation(int relaxation) {
  try {
    if (relaxation != -1) requireInRange("relaxation", relaxation, kRelaxationRange);
  } catch (const InputError& e) {
    throw std::invalid_argument(e.what());
  }
  if (relaxation == relaxation_) return;
  relaxation_ = relaxation;
  invalidate();
}

void OmplVoxelPrm::invalidate() {
  roadmap_.reset();
  allocator_ = {};
  checker_ = nullptr;
  bound_.reset();
  prepared_ = {};
  base_checker_.reset();
  space_.reset();
  map_s_ = 0.0;
  setup_ = false;
}

unsigned OmplVoxelPrm::threadCount() const {
  if (threads_ != 0) return threads_;
  return meshes_ ? kDefaultThreadsWithMeshes : 1;
}

void OmplVoxelPrm::setup() {
  ob::Planner::setup();
  if (space_) return;  // built, and no setting changed since
  try {
    build();
  } catch (...) {
    invalidate();  // not set up: the next setup() tries again
    throw;
  }
}

void OmplVoxelPrm::build() {
  const auto* se3 = dynamic_cast<const ob::SE3StateSpace*>(si_->getStateSpace().get());
  if (se3 == nullptr)
    throw ::ompl::Exception(getName(), "the state space must be an SE3StateSpace");
  space_ = std::make_unique<Se3Space>(
      boundsOf(si_.get()), Se3Weights{se3->getSubspaceWeight(0), se3->getSubspaceWeight(1)},
      se3->getLongestValidSegmentFraction());
  if (meshes_) {
    const Stopwatch watch;
    auto mesh = std::make_unique<MeshChecker>(meshes_->robot, meshes_->world, *space_);
    // The problem's start and goal positions are free: they seed the voxel map's solid fill.
    std::vector<Vec3> free_seeds;
    if (pdef_) {
      for (unsigned i = 0; i < pdef_->getStartStateCount(); ++i)
        free_seeds.push_back(poseFromOmpl(pdef_->getStartState(i)).p);
      const ob::Goal* goal = pdef_->getGoal().get();
      if (const auto* gs = dynamic_cast<const ob::GoalStates*>(goal))
        for (std::size_t i = 0; i < gs->getStateCount(); ++i)
          free_seeds.push_back(poseFromOmpl(gs->getState(static_cast<unsigned>(i))).p);
      else if (const auto* g = dynamic_cast<const ob::GoalState*>(goal))
        free_seeds.push_back(poseFromOmpl(g->getState()).p);
    }
    const SamplerContext context{*mesh,      meshes_->robot, meshes_->world, threadCount(),
                                 free_seeds, resolution_,    relaxation_};
    prepared_ = prepareSampler(sampler_, context);
    bound_ = std::make_unique<BoundSampler>(prepared_, *mesh);
    base_checker_ = std::move(mesh);
    checker_ = &bound_->checker();
    allocator_ = bound_->allocator();
    map_s_ = watch.seconds();
    OMPL_INFORM(
        "%s: sampler '%s': voxel map and checker built in %.3f s (%zu candidate voxels); this "
        "set-up time is not part of solve()",
        getName().c_str(), sampler_.c_str(), map_s_, prepared_.candidate_voxels);
  } else {
    if (sampler_ != "uniform" && sampler_ != "ompl")
      throw InputError("VoxelPRM without meshes: sampler must be uniform or ompl, got '" +
                       sampler_ + "'");
    base_checker_ = std::make_unique<SiChecker>(si_.get(), *space_);
    checker_ = base_checker_.get();
    if (sampler_ == "uniform") {
      const CollisionChecker* checker = checker_;
      allocator_ = [checker] { return std::make_unique<UniformSampler>(*checker); };
    } else {
      auto lock = std::make_shared<std::mutex>();
      allocator_ = [si = si_, lock]() -> std::unique_ptr<StateSampler> {
        const std::lock_guard guard(*lock);
        return std::make_unique<SiSampler>(si->allocValidStateSampler(), si.get());
      };
    }
    OMPL_WARN(
        "%s: no world or robot mesh, so no voxel map: planning with the SpaceInformation's "
        "validity checker and motion validator, sampler '%s' (no voxel guidance)",
        getName().c_str(), sampler_.c_str());
  }
}

void OmplVoxelPrm::makeRoadmap() {
  PlannerConfig config = config_;
  config.threads = threadCount();
  roadmap_ = std::make_unique<RoadmapPlanner>(variant_, *checker_, allocator_, config);
}

void OmplVoxelPrm::clear() {
  ob::Planner::clear();
  if (roadmap_) roadmap_->clear();
  freeDataStates();
}

void OmplVoxelPrm::freeDataStates() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

std::size_t OmplVoxelPrm::roadmapVertexCount() const {
  return roadmap_ ? roadmap_->roadmap().vertexCount() : 0;
}

std::size_t OmplVoxelPrm::roadmapEdgeCount() const {
  return roadmap_ ? roadmap_->roadmap().edgeCount() : 0;
}

ob::PlannerStatus OmplVoxelPrm::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();  // sets up when needed; throws without a problem definition or start
  const ob::Goal* goal = pdef_->getGoal().get();
  std::vector<Pose> goals;
  if (const auto* gs = dynamic_cast<const ob::GoalStates*>(goal)) {
    for (std::size_t i = 0; i < gs->getStateCount(); ++i)
      goals.push_back(poseFromOmpl(gs->getState(static_cast<unsigned>(i))));
  } else if (const auto* g = dynamic_cast<const ob::GoalState*>(goal)) {
    goals.push_back(poseFromOmpl(g->getState()));
  } else {
    OMPL_ERROR(
        "%s: unsupported goal type: only GoalState and GoalStates (a roadmap query needs goal "
        "states)",
        getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  if (goals.empty()) {
    OMPL_ERROR("%s: the goal has no states", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  std::vector<Pose> starts;
  pis_.restart();  // every start again, also on a second solve()
  while (const ob::State* s = pis_.nextStart()) starts.push_back(poseFromOmpl(s));
  if (starts.empty()) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  if (!roadmap_) makeRoadmap();

  // The termination condition as a voxprm Deadline: a watcher asks it every millisecond and
  // requests the stop.
  std::stop_source stop;
  std::jthread watcher([&ptc, &stop](const std::stop_token& done) {
    while (!done.stop_requested()) {
      if (ptc()) {
        stop.request_stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  const Deadline deadline(std::numeric_limits<double>::infinity(), stop.get_token());
  if (ptc()) stop.request_stop();

  QueryResult found;
  bool any_valid_start = false;
  if (starts.size() == 1 && goals.size() == 1) {
    found = roadmap_->query(starts[0], goals[0], deadline, /*grow=*/true);
  } else {
    // Every (start, goal) pair on the roadmap, then one more batch, until one connects.
    std::vector<std::pair<Pose, Pose>> pairs;
    for (const Pose& s : starts)
      for (const Pose& g : goals) pairs.emplace_back(s, g);
    while (!pairs.empty() && !found.solved() && !deadline.expired()) {
      for (std::size_t i = 0; i < pairs.size() && !found.solved();) {
        QueryResult r = roadmap_->query(pairs[i].first, pairs[i].second, deadline);
        if (r.status == QueryStatus::kInvalidStart || r.status == QueryStatus::kInvalidGoal) {
          any_valid_start |= r.status == QueryStatus::kInvalidGoal;  // the start was checked
          pairs.erase(pairs.begin() + static_cast<std::ptrdiff_t>(i));
          continue;
        }
        any_valid_start = true;
        if (r.solved()) found = std::move(r);
        ++i;
      }
      if (found.solved() || pairs.empty()) break;
      PlanStats stats;
      (void)roadmap_->growTo(roadmap_->samplesDrawn() + roadmap_->config().batch_size, deadline,
                             stats);
    }
    if (!found.solved() && pairs.empty())
      found.status = any_valid_start ? QueryStatus::kInvalidGoal : QueryStatus::kInvalidStart;
  }
  watcher.request_stop();

  switch (found.status) {
    case QueryStatus::kSolved:
      break;
    case QueryStatus::kInvalidStart:
      OMPL_ERROR("%s: %s", getName().c_str(),
                 found.message.empty() ? "no valid start" : found.message.c_str());
      return ob::PlannerStatus::INVALID_START;
    case QueryStatus::kInvalidGoal:
      OMPL_ERROR("%s: %s", getName().c_str(),
                 found.message.empty() ? "no valid goal" : found.message.c_str());
      return ob::PlannerStatus::INVALID_GOAL;
    default:
      OMPL_INFORM("%s: no path before the termination condition (%zu roadmap vertices)",
                  getName().c_str(), roadmapVertexCount());
      return ob::PlannerStatus::TIMEOUT;
  }
  auto path = std::make_shared<og::PathGeometric>(si_);
  ob::ScopedState<> state(si_->getStateSpace());
  for (const Pose& x : found.path) {
    poseToOmpl(x, state.get());
    path->append(state.get());
  }
  if (meshes_) {
    // voxprm's checker on the meshes accepted the path; an OMPL user's code trusts the
    // SpaceInformation's. Where they disagree, no path is better than one it rejects.
    const std::size_t n = path->getStateCount();
    for (std::size_t i = 0; i < n; ++i) {
      const bool state_ok = si_->isValid(path->getState(i));
      if (state_ok && (i + 1 == n || si_->checkMotion(path->getState(i), path->getState(i + 1))))
        continue;
      OMPL_ERROR(
          "%s: the SpaceInformation's %s rejects %s %zu of the %zu-state path that voxprm's "
          "checker on the world and robot meshes accepts: the meshes given to %s are not what "
          "the SpaceInformation checks; no path returned",
          getName().c_str(), state_ok ? "motion validator" : "validity checker",
          state_ok ? "motion" : "state", state_ok ? i + 1 : i, n, getName().c_str());
      return ob::PlannerStatus::ABORT;
    }
  }
  pdef_->addSolutionPath(path, false, 0.0, getName());
  OMPL_INFORM("%s: solved: %zu states, roadmap of %zu vertices and %zu edges", getName().c_str(),
              found.path.size(), roadmapVertexCount(), roadmapEdgeCount());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void OmplVoxelPrm::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!roadmap_) return;
  const Roadmap& r = roadmap_->roadmap();
  std::vector<unsigned> index(r.vertexCount());
  for (std::uint32_t v = 0; v < r.vertexCount(); ++v) {
    ob::State* s = si_->allocState();
    poseToOmpl(r.pose(v), s);
    data_states_.push_back(s);
    index[v] = data.addVertex(ob::PlannerDataVertex(s));
  }
  r.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState) {
    const ob::Cost cost(r.weight(u, v));
    data.addEdge(index[u], index[v], ob::PlannerDataEdge(), cost);
    data.addEdge(index[v], index[u], ob::PlannerDataEdge(), cost);
  });
}

}  // namespace voxprm
