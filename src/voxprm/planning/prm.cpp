// PRM, PRM* and LazyPRM for one start/goal query: the start and goal join the roadmap as
// OMPL adds them, then RoadmapBuilder (roadmap_builder.cpp: papers, algorithm, determinism)
// grows it batch by batch, and after each batch the query runs when union-find says start and
// goal may be connected.
#include "voxprm/planning/prm.h"

#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/planning/path_tools.h"

namespace voxprm {

namespace {
std::string invalidMessage(const char* which, Validity v) {
  return std::string(which) + " pose is invalid: " +
         (v == Validity::kOutOfBounds ? "out of bounds" : "in contact with the world");
}
}  // namespace

Prm::Prm(PrmVariant variant, PlanningContext context, const PlannerConfig& config)
    : context_(std::move(context)),
      builder_(variant, *context_.checker, context_.sampler, config) {}

Prm::~Prm() = default;

std::string_view Prm::name() const {
  switch (builder_.variant()) {
    case PrmVariant::kPrm:
      return "prm";
    case PrmVariant::kPrmStar:
      return "prmstar";
    case PrmVariant::kLazyPrm:
      return "lazyprm";
  }
  return "prm";
}

void Prm::clear() {
  builder_.clear();
  started_ = false;
}

void Prm::connectStartGoal() {
  // As OMPL adds start and goal as milestones: the goal's only possible neighbour is the start.
  Roadmap& roadmap = builder_.roadmap();
  builder_.addVertex(context_.start);
  builder_.addVertex(context_.goal);
  if (builder_.variant() == PrmVariant::kLazyPrm)
    roadmap.addEdge(0, 1, EdgeState::kUnchecked);
  else if (builder_.checker().checkEdge(context_.start, context_.goal))  // both checked valid
    roadmap.addEdge(0, 1, EdgeState::kValid);
  started_ = true;
}

PlanResult Prm::solve(const Deadline& deadline) {
  return solve(deadline, std::numeric_limits<std::uint64_t>::max());
}

PlanResult Prm::solve(const Deadline& deadline, std::uint64_t max_batches) {
  Stopwatch watch;
  const CollisionChecker& checker = builder_.checker();
  const CheckCounters checks0 = checker.counters();
  PlanResult result;
  result.stats.preprocess_s = context_.preprocess_s;
  const SamplerStats sampler0 = builder_.samplerTotals();
  auto finish = [&](PlanStatus status) {
    result.status = status;
    PlanStats& s = result.stats;
    s.checks = checker.counters() - checks0;
    s.sampler = builder_.samplerTotals();
    s.sampler -= sampler0;
    s.roadmap_vertices = builder_.roadmap().vertexCount();
    s.roadmap_edges = builder_.roadmap().edgeCount();
    s.path_states = result.path.size();
    s.path_length = pathLength(checker.space(), result.path);
    s.solve_s = watch.seconds();
    return std::move(result);
  };

  if (!started_) {
    if (const Validity v = checker.classify(context_.start); v != Validity::kValid) {
      result.message = invalidMessage("start", v);
      return finish(PlanStatus::kInvalidStart);
    }
    if (const Validity v = checker.classify(context_.goal); v != Validity::kValid) {
      result.message = invalidMessage("goal", v);
      return finish(PlanStatus::kInvalidGoal);
    }
  }
  if (deadline.expired()) return finish(PlanStatus::kTimeout);
  if (!started_) connectStartGoal();

  auto tryQuery = [&] {
    if (!builder_.roadmap().maybeConnected(0, 1))
      return RoadmapBuilder::QueryOutcome::kDisconnected;
    Stopwatch querying;
    const auto outcome = builder_.findPath(0, 1, deadline, result.stats, result.path);
    result.stats.query_s += querying.seconds();
    return outcome;
  };
  for (std::uint64_t grown = 0;; ++grown) {
    const auto outcome = tryQuery();
    if (outcome == RoadmapBuilder::QueryOutcome::kFound) return finish(PlanStatus::kSolved);
    if (outcome == RoadmapBuilder::QueryOutcome::kAborted || deadline.expired()) break;
    if (grown == max_batches || !builder_.grow(deadline, result.stats)) break;
  }
  return finish(PlanStatus::kTimeout);
}

}  // namespace voxprm
