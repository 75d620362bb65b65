// Multi-query roadmaps: the PRM's learning phase run once (RoadmapBuilder::addBatch without a
// start or goal), then the query phase of Kavraki, Svestka, Latombe, Overmars, "Probabilistic
// roadmaps for path planning in high-dimensional configuration spaces", IEEE T-RA 1996: connect
// the start and the goal to the roadmap, search the graph, smooth the path.
//
// Query. Start s and goal g are checked, appended as vertices n and n + 1 (the neighbour index
// is not touched: their k nearest are searched among the roadmap's vertices only), and each
// tries its k nearest (k as a new vertex would get) in order of distance with checked motions,
// whatever the variant, skipping those already in its component (one edge per component is
// all connectivity needs: Kavraki et al.'s strategy); s and g are first tried against each
// other when g is among s's k nearest. When union-find
// says they may be connected, RoadmapBuilder::findPath runs A*, checks LazyPRM edges, shortcuts
// and re-validates at the fine resolution (removing edges that fail). Then the roadmap is
// rolled back to n vertices and the union-find as it was before the query (Roadmap::checkpoint
// records what the query changed), so the temporary edges cannot merge components. If findPath
// removed roadmap edges, the components are made exact again (Roadmap::refreshComponents: a
// rebuild only when a removal may have split one). With grow, a disconnected query
// adds one batch and reconnects s and g (a new vertex may be among their nearest), until connected
// or the deadline.
//
// Correctness: a reported path passed findPath's fine re-validation; its end vertices are s
// and g, whose poses are the query's, so it starts and ends exactly there. The union-find
// never reports "not connected" for connected vertices, so the early exit is exact; a restored
// state (taken before the query, or rebuilt) is as exact as before. Truncation leaves the
// roadmap's vertices all sampler draws, so samplesDrawn() still resumes the sample streams.
//
// Landmarks: before a query, prepareQueries() computes the roadmap's landmark distances
// (Roadmap::computeLandmarks: setLandmarks() of them per component) when it has none or more
// than kLandmarksStaleAfter vertices were added since (grown batches; the search ignores them
// beyond that). They make the graph search explore about what the path needs rather than a
// share of the roadmap (docs/benchmarks.md, "Query latency"); they cost count + 1 Dijkstra
// passes over the roadmap, once per load.
//
// Cost per query: 2 k-NN searches (sub-linear), at most 2k + 1 motion checks (about one per
// component met among the k nearest when the motions are free), the union-find changes undone,
// and findPath (bidirectional A*: what it explores, not O(V) - see roadmap.cpp).
#include "voxprm/planning/roadmap_planner.h"

#include <algorithm>

#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/planning/path_tools.h"

namespace voxprm {

std::string_view toString(QueryStatus status) {
  switch (status) {
    case QueryStatus::kSolved:
      return "solved";
    case QueryStatus::kDisconnected:
      return "disconnected";
    case QueryStatus::kTimeout:
      return "timeout";
    case QueryStatus::kInvalidStart:
      return "invalid start";
    case QueryStatus::kInvalidGoal:
      return "invalid goal";
  }
  return "unknown";
}

PrmVariant prmVariant(std::string_view name) {
  requireKnown("planner", name, roadmapPlannerNames());
  if (name == "lazyprm") return PrmVariant::kLazyPrm;
  if (name == "prmstar") return PrmVariant::kPrmStar;
  return PrmVariant::kPrm;
}

std::string_view prmVariantName(PrmVariant variant) {
  switch (variant) {
    case PrmVariant::kPrm:
      return "prm";
    case PrmVariant::kLazyPrm:
      return "lazyprm";
    case PrmVariant::kPrmStar:
      return "prmstar";
  }
  return "prm";
}

namespace {
const PlannerConfig& validated(const PlannerConfig& config) {
  validatePlannerConfig(config);
  return config;
}

/// The checker's and samplers' counters and the clock at a call's start; addTo adds the call's
/// share to its PlanStats at the end, with the roadmap's size then.
class CallCounters {
 public:
  explicit CallCounters(const RoadmapBuilder& builder)
      : builder_(builder),
        checks0_(builder.checker().counters()),
        sampler0_(builder.samplerTotals()) {}

  void addTo(PlanStats& stats) const {
    stats.checks += builder_.checker().counters() - checks0_;
    SamplerStats sampler = builder_.samplerTotals();
    sampler -= sampler0_;
    stats.sampler += sampler;
    stats.roadmap_vertices = builder_.roadmap().vertexCount();
    stats.roadmap_edges = builder_.roadmap().edgeCount();
    stats.solve_s += watch_.seconds();
  }

 private:
  const RoadmapBuilder& builder_;
  CheckCounters checks0_;
  SamplerStats sampler0_;
  Stopwatch watch_;
};
}  // namespace

RoadmapPlanner::RoadmapPlanner(PrmVariant variant, const CollisionChecker& checker,
                               const StateSamplerAllocator& sampler, const PlannerConfig& config)
    : builder_(variant, checker, sampler, validated(config)) {}

std::size_t RoadmapPlanner::growTo(std::uint64_t target_samples, const Deadline& deadline,
                                   PlanStats& stats) {
  const CallCounters call(builder_);
  std::size_t added = 0;
  while (builder_.samplesDrawn() < target_samples && builder_.addBatch(deadline, stats)) ++added;
  call.addTo(stats);
  return added;
}

std::size_t RoadmapPlanner::growFor(const Deadline& deadline, PlanStats& stats) {
  const CallCounters call(builder_);
  std::size_t added = 0;
  while (!deadline.expired() && builder_.addBatch(deadline, stats)) ++added;
  call.addTo(stats);
  return added;
}

std::pair<std::size_t, std::size_t> RoadmapPlanner::connect(const Pose& start, const Pose& goal,
                                                            QueryStats& stats) {
  Stopwatch watch;
  Roadmap& map = builder_.roadmap();
  const Se3NearestNeighbors& nn = builder_.neighbors();
  const std::size_t k = builder_.neighborCount(map.vertexCount());
  const std::vector<Neighbor> near_start = nn.nearest(start, k);
  const std::vector<Neighbor> near_goal = nn.nearest(goal, k);
  const std::uint32_t s = map.addVertex(start);
  const std::uint32_t g = map.addVertex(goal);
  const CollisionChecker& checker = builder_.checker();
  std::size_t start_edges = 0, goal_edges = 0, checks = 0;
  // One edge per component is all a query needs (Kavraki et al.'s connection strategy): a
  // neighbour already in the query vertex's component is skipped, the next one of a component
  // is tried only when the motion to the previous failed. Serial, in (distance, index) order,
  // so the edges do not depend on threads.
  auto tryEdge = [&](std::uint32_t q, std::uint32_t other) {
    if (map.maybeConnected(q, other)) return;
    ++checks;
    // Both ends are valid: the query poses were classified before, the others are vertices.
    if (!checker.checkEdge(map.pose(q), map.pose(other))) return;
    map.addEdge(q, other, EdgeState::kValid);
    if (q == s) ++start_edges;
    if (q == g || other == g) ++goal_edges;
  };
  const double d_sg = builder_.neighborSpace().distance(start, goal);
  if (near_start.size() < k || d_sg <= near_start.back().distance) tryEdge(s, g);
  for (const auto& n : near_start) tryEdge(s, n.index);
  for (const auto& n : near_goal) tryEdge(g, n.index);
  stats.connection_checks += checks;
  stats.connect_s += watch.seconds();
  return {start_edges, goal_edges};
}

QueryResult RoadmapPlanner::query(const Pose& start, const Pose& goal, const Deadline& deadline,
                                  bool grow) {
  const Stopwatch total;
  const CallCounters call(builder_);
  QueryResult result;
  QueryStats& st = result.stats;
  auto finish = [&](QueryStatus status) {
    result.status = status;
    if (status != QueryStatus::kSolved) result.path.clear();
    st.path_length = pathLength(builder_.checker().space(), result.path);
    call.addTo(st.search);
    st.search.path_length = st.path_length;
    st.search.path_states = result.path.size();
    st.total_s = total.seconds();
    return std::move(result);
  };

  const CollisionChecker& checker = builder_.checker();
  {
    const Stopwatch watch;
    const Validity vs = checker.classify(start);
    const Validity vg = vs == Validity::kValid ? checker.classify(goal) : Validity::kValid;
    st.validate_s = watch.seconds();
    auto why = [](Validity v) {
      return std::string(v == Validity::kOutOfBounds ? "out of bounds"
                                                     : "in contact with the world");
    };
    if (vs != Validity::kValid) {
      result.message = "start pose is invalid: " + why(vs);
      return finish(QueryStatus::kInvalidStart);
    }
    if (vg != Validity::kValid) {
      result.message = "goal pose is invalid: " + why(vg);
      return finish(QueryStatus::kInvalidGoal);
    }
  }

  Roadmap& map = builder_.roadmap();
  // Once a query: batches it grows are searched with the landmarks while few (and with the
  // SE(3) bound beyond), not recomputed every few batches.
  prepareQueries();
  for (;;) {
    if (deadline.expired()) return finish(QueryStatus::kTimeout);
    const std::size_t n = map.vertexCount();
    const std::size_t edges_before = map.edgeCount();
    map.checkpoint();
    const auto [se, ge] = connect(start, goal, st);
    st.start_edges = se;
    st.goal_edges = ge;
    const auto s = static_cast<std::uint32_t>(n), g = static_cast<std::uint32_t>(n + 1);
    auto outcome = RoadmapBuilder::QueryOutcome::kDisconnected;
    if (map.maybeConnected(s, g)) {
      const Stopwatch watch;
      outcome = builder_.findPath(s, g, deadline, st.search, result.path);
      st.search_s += watch.seconds();
    }
    map.rollback();
    if (map.edgeCount() != edges_before) map.refreshComponents();  // findPath removed edges
    if (outcome == RoadmapBuilder::QueryOutcome::kFound) return finish(QueryStatus::kSolved);
    if (outcome == RoadmapBuilder::QueryOutcome::kAborted) return finish(QueryStatus::kTimeout);
    if (!grow) return finish(QueryStatus::kDisconnected);
    const Stopwatch watch;
    const bool added = builder_.addBatch(deadline, st.search);
    st.grow_s += watch.seconds();
    if (!added) return finish(QueryStatus::kTimeout);
    ++st.batches_added;
  }
}

void RoadmapPlanner::restore(std::span<const Pose> poses, std::span<const RoadmapEdge> edges,
                             std::uint64_t samples_drawn, std::uint64_t queries_run) {
  builder_.clear();
  for (const Pose& x : poses) builder_.addVertex(x);
  Roadmap& map = builder_.roadmap();
  // Distinct edges are added without a look for each in its vertex's list (quadratic in a
  // vertex's degree); distinctness is checked once, by sorting.
  std::vector<std::uint64_t> keys;
  keys.reserve(edges.size());
  for (const RoadmapEdge& e : edges) {
    VOXPRM_DEMAND(e.u < e.v && e.v < poses.size(), "stored roadmap edge out of range");
    keys.push_back(std::uint64_t{e.u} << 32 | e.v);
  }
  std::sort(keys.begin(), keys.end());
  VOXPRM_DEMAND(std::adjacent_find(keys.begin(), keys.end()) == keys.end(),
                "stored roadmap edge repeated");
  for (const RoadmapEdge& e : edges) map.addNewEdge(e.u, e.v, e.state);
  builder_.setSamplesDrawn(samples_drawn);
  builder_.setQueriesRun(queries_run);
}

void RoadmapPlanner::prepareQueries() {
  Roadmap& map = builder_.roadmap();
  if (landmarks_ == 0) {
    if (map.landmarkCount() > 0) map.computeLandmarks(0);
    return;
  }
  if (map.landmarkCount() == landmarks_ &&
      map.vertexCount() - map.landmarkCoverage() <= kLandmarksStaleAfter)
    return;
  map.computeLandmarks(landmarks_);
}

bool RoadmapPlanner::adoptLandmarks(unsigned count, std::vector<double> dist) {
  if (!builder_.roadmap().setLandmarks(count, std::move(dist))) return false;
  landmarks_ = count;
  return true;
}

void RoadmapPlanner::completeLandmarks() {
  const Roadmap& map = builder_.roadmap();
  if (landmarks_ == 0 ||
      (map.landmarkCount() == landmarks_ && map.landmarkCoverage() == map.vertexCount()))
    return;
  builder_.roadmap().computeLandmarks(landmarks_);
}

void RoadmapPlanner::setLandmarks(unsigned count) {
  landmarks_ = count;
  if (count == 0) builder_.roadmap().computeLandmarks(0);
}

std::vector<RoadmapEdge> RoadmapPlanner::edges() const {
  std::vector<RoadmapEdge> out;
  out.reserve(roadmap().edgeCount());
  roadmap().forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState state) {
    out.push_back({u, v, state});
  });
  return out;
}

std::size_t RoadmapPlanner::componentCount() const { return roadmap().componentCount(); }

}  // namespace voxprm
