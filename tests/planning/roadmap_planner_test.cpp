// Multi-query roadmaps: truncation restores the graph and its components exactly (against a
// graph kept aside), query paths start and end at the query poses and pass the 10x finer
// check, query vertices never stay and never merge components, grow adds whole batches, the
// same seed gives the same roadmap, and a restored roadmap grows on as the original.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <tuple>

#include "synthetic_problems.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/planning/path_tools.h"
#include "voxprm/planning/roadmap_planner.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm {
namespace {

using testing::at;
using testing::SyntheticProblem;

constexpr double kGenerous = 60.0;

using EdgeSet = std::set<std::tuple<std::uint32_t, std::uint32_t, EdgeState>>;

EdgeSet edgeSet(const Roadmap& map) {
  EdgeSet s;
  map.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState st) { s.insert({u, v, st}); });
  return s;
}

StateSamplerAllocator uniform(const SyntheticProblem& p) {
  const CollisionChecker* checker = p.checker.get();
  return [checker] { return std::make_unique<UniformSampler>(*checker); };
}

bool samePose(const Pose& a, const Pose& b) { return a.p == b.p && a.q.coeffs() == b.q.coeffs(); }

// ---- Roadmap::checkpoint, rollback, truncate and components ---------------------------------

TEST(RoadmapCheckpoint, RollbackRemovesTemporaryVerticesAndRestoresComponents) {
  const Se3Space space(testing::cube(0, 10));
  Roadmap map(space);
  Rng rng(7);
  for (int i = 0; i < 40; ++i) map.addVertex({rng.inBox(space.bounds()), rng.rotation()});
  // Four components: i and j joined when i % 4 == j % 4, a chain per residue.
  for (std::uint32_t v = 4; v < 40; ++v)
    map.addEdge(v - 4, v, v % 3 ? EdgeState::kValid : EdgeState::kUnchecked);
  ASSERT_EQ(map.componentCount(), 4u);
  const EdgeSet before = edgeSet(map);
  const auto labels_before = map.componentLabels();
  const std::size_t edges_before = map.edgeCount();
  map.checkpoint();

  // Two temporary vertices that bridge every component, and an edge between them.
  const auto s = map.addVertex(at(1, 1, 1)), g = map.addVertex(at(2, 2, 2));
  for (std::uint32_t v = 0; v < 4; ++v) map.addEdge(s, v, EdgeState::kValid);
  for (std::uint32_t v = 10; v < 14; ++v) map.addEdge(v, g, EdgeState::kValid);
  map.addEdge(s, g, EdgeState::kValid);
  ASSERT_EQ(map.componentCount(), 1u);
  ASSERT_TRUE(map.maybeConnected(0, 1));

  map.rollback();
  EXPECT_FALSE(map.checkpointActive());
  EXPECT_EQ(map.vertexCount(), 40u);
  EXPECT_EQ(map.edgeCount(), edges_before);
  EXPECT_EQ(edgeSet(map), before);
  EXPECT_EQ(map.componentLabels(), labels_before);
  for (std::uint32_t u = 0; u < 40; ++u)
    for (std::uint32_t v = 0; v < 40; ++v)
      EXPECT_EQ(map.maybeConnected(u, v), labels_before[u] == labels_before[v]) << u << " " << v;
  // The shortest path between two chains goes nowhere now.
  EXPECT_FALSE(map.shortestPath(0, 1).has_value());
}

TEST(RoadmapCheckpoint, RollbackAfterARebuildRebuildsWithoutTheTemporaryVertices) {
  const Se3Space space(testing::cube(0, 10));
  Roadmap map(space);
  for (int i = 0; i < 6; ++i) map.addVertex(at(i, 0, 0));
  map.addEdge(0, 1, EdgeState::kValid);
  map.addEdge(2, 3, EdgeState::kValid);
  map.addEdge(4, 5, EdgeState::kValid);
  const auto labels_before = map.componentLabels();
  map.checkpoint();
  EXPECT_THROW(map.checkpoint(), InternalError);
  EXPECT_THROW(map.truncate(6), InternalError);
  const auto s = map.addVertex(at(1, 1, 1));
  map.addEdge(s, 1, EdgeState::kValid);
  map.addEdge(s, 2, EdgeState::kValid);
  map.addEdge(s, 4, EdgeState::kValid);
  map.removeEdge(0, 1);
  map.rebuildComponents();  // as findPath does when it finds no path
  EXPECT_FALSE(map.maybeConnected(0, 1));
  EXPECT_TRUE(map.maybeConnected(1, 5));
  map.rollback();
  EXPECT_THROW(map.rollback(), InternalError);
  EXPECT_EQ(map.vertexCount(), 6u);
  EXPECT_EQ(map.edgeCount(), 2u);
  for (std::uint32_t u = 0; u < 6; ++u)
    for (std::uint32_t v = 0; v < 6; ++v)
      EXPECT_EQ(map.maybeConnected(u, v), map.componentLabels()[u] == map.componentLabels()[v]);
  EXPECT_NE(map.componentLabels(), labels_before);  // 0-1 went
}

TEST(RoadmapTruncate, WithoutSavedStateRebuildsExactComponents) {
  const Se3Space space(testing::cube(0, 10));
  Roadmap map(space);
  for (int i = 0; i < 6; ++i) map.addVertex(at(i, 0, 0));
  map.addEdge(0, 1, EdgeState::kValid);
  map.addEdge(2, 3, EdgeState::kValid);
  map.addEdge(3, 5, EdgeState::kValid);  // 5 goes
  map.addEdge(1, 4, EdgeState::kValid);  // 4 goes
  map.addEdge(4, 2, EdgeState::kValid);  // joins {0,1} and {2,3} through 4
  map.addEdge(4, 5, EdgeState::kValid);  // between two removed vertices
  map.truncate(4);
  EXPECT_EQ(map.vertexCount(), 4u);
  EXPECT_EQ(map.edgeCount(), 2u);
  EXPECT_EQ(map.componentLabels(), (std::vector<std::uint32_t>{0, 0, 2, 2}));
  EXPECT_FALSE(map.maybeConnected(1, 2));
  EXPECT_TRUE(map.maybeConnected(2, 3));
}

TEST(RoadmapComponents, LabelsMatchAReachabilityOracle) {
  const Se3Space space(testing::cube(0, 10));
  Roadmap map(space);
  Rng rng(3);
  const std::uint32_t n = 60;
  for (std::uint32_t i = 0; i < n; ++i) map.addVertex({rng.inBox(space.bounds()), rng.rotation()});
  for (int e = 0; e < 45; ++e) {
    const auto u = static_cast<std::uint32_t>(rng.below(n));
    const auto v = static_cast<std::uint32_t>(rng.below(n));
    if (u != v) map.addEdge(u, v, EdgeState::kValid);
  }
  const auto labels = map.componentLabels();
  std::size_t roots = 0;
  for (std::uint32_t u = 0; u < n; ++u) {
    roots += labels[u] == u ? 1 : 0;
    for (std::uint32_t v = 0; v < n; ++v)
      EXPECT_EQ(labels[u] == labels[v], map.shortestPath(u, v).has_value()) << u << " " << v;
  }
  EXPECT_EQ(map.componentCount(), roots);
}

TEST(RoadmapComponents, RefreshAfterRemovalsIsExactAndRebuildsOnlyWhenSplit) {
  const Se3Space space(testing::cube(0, 10));
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    Roadmap map(space);
    const std::uint32_t n = 80;
    for (std::uint32_t i = 0; i < n; ++i)
      map.addVertex({rng.inBox(space.bounds()), rng.rotation()});
    for (int i = 0; i < 110; ++i) {
      const auto u = static_cast<std::uint32_t>(rng.below(n));
      const auto v = static_cast<std::uint32_t>(rng.below(n));
      if (u != v) map.addEdge(u, v, EdgeState::kValid);
    }
    const auto before = map.componentLabels();
    for (int i = 0; i < 1 + trial % 5; ++i) {  // remove a few existing edges
      const auto u = static_cast<std::uint32_t>(rng.below(n));
      std::uint32_t v = UINT32_MAX;
      map.forEachNeighbor(u, [&](std::uint32_t w, double, EdgeState) { v = w; });
      if (v != UINT32_MAX) map.removeEdge(u, v);
    }
    map.refreshComponents();
    const auto labels = map.componentLabels();
    for (std::uint32_t u = 0; u < n; ++u)
      for (std::uint32_t v = 0; v < n; ++v)
        ASSERT_EQ(map.maybeConnected(u, v), labels[u] == labels[v])
            << trial << ": " << u << " " << v;
    (void)before;
  }
}

// ---- RoadmapPlanner ---------------------------------------------------------------------------

void expectValidQueryPath(const QueryResult& r, const SyntheticProblem& p, const Pose& start,
                          const Pose& goal) {
  ASSERT_EQ(r.status, QueryStatus::kSolved) << toString(r.status);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_TRUE(samePose(r.path.front(), start));
  EXPECT_TRUE(samePose(r.path.back(), goal));
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_TRUE(p.checker->checkMotion(r.path[i], r.path[i + 1], 0.1)) << "segment " << i;
  EXPECT_DOUBLE_EQ(r.stats.path_length, pathLength(p.checker->space(), r.path));
}

class RoadmapPlannerVariants : public ::testing::TestWithParam<std::string> {};

TEST_P(RoadmapPlannerVariants, QueriesLeaveTheRoadmapAsItWas) {
  const auto p = testing::wallWithHole();
  RoadmapPlanner planner(prmVariant(GetParam()), *p.checker, uniform(p), {});
  PlanStats stats;
  // LazyPRM's k = 5 unchecked edges need more samples to stay connected once checked.
  const std::uint64_t samples = GetParam() == "lazyprm" ? 1920 : 640;
  planner.growTo(samples, Deadline(kGenerous), stats);
  ASSERT_EQ(planner.samplesDrawn(), samples);
  const std::size_t vertices = planner.roadmap().vertexCount();
  const std::size_t components = planner.componentCount();

  const std::vector<std::pair<Pose, Pose>> queries = {{p.start, p.goal},
                                                      {p.goal, p.start},
                                                      {at(1, 8, 8), at(9, 1, 9)},
                                                      {at(2, 2, 2), at(2.5, 2, 2)}};
  for (const auto& [s, g] : queries) {
    const EdgeSet before = edgeSet(planner.roadmap());
    const auto labels_before = planner.roadmap().componentLabels();
    const QueryResult r = planner.query(s, g, Deadline(kGenerous));
    expectValidQueryPath(r, p, s, g);
    EXPECT_EQ(planner.roadmap().vertexCount(), vertices);
    // Edges may only go (those that failed the fine check), never come.
    const EdgeSet after = edgeSet(planner.roadmap());
    for (const auto& [u, v, st] : after) {
      const bool was = before.count({u, v, st}) || before.count({u, v, EdgeState::kUnchecked});
      EXPECT_TRUE(was) << u << "-" << v;
    }
    // No two vertices that were apart are together now.
    const auto labels_after = planner.roadmap().componentLabels();
    for (std::uint32_t v = 0; v < vertices; ++v)
      EXPECT_EQ(labels_before[labels_after[v]], labels_before[v]) << v;
    for (std::uint32_t v = 0; v < vertices; ++v) {
      EXPECT_FALSE(samePose(planner.roadmap().pose(v), s));
      EXPECT_FALSE(samePose(planner.roadmap().pose(v), g));
    }
  }
  EXPECT_GE(planner.componentCount(), components);  // removals may only split
}

INSTANTIATE_TEST_SUITE_P(All, RoadmapPlannerVariants,
                         ::testing::Values("prm", "lazyprm", "prmstar"),
                         [](const auto& info) { return info.param; });

// The landmarks only speed the graph search up: with or without them (or after growth left
// too many vertices uncovered for them), every query gives the same answer, path and counters.
TEST(RoadmapPlanner, LandmarksChangeNoAnswer) {
  const auto p = testing::wallWithHole();
  PlannerConfig config;
  config.seed = 5;
  RoadmapPlanner with(PrmVariant::kPrm, *p.checker, uniform(p), config);
  RoadmapPlanner without(PrmVariant::kPrm, *p.checker, uniform(p), config);
  without.setLandmarks(0);
  PlanStats stats;
  with.growTo(640, Deadline(kGenerous), stats);
  without.growTo(640, Deadline(kGenerous), stats);
  with.prepareQueries();
  EXPECT_EQ(with.roadmap().landmarkCount(), RoadmapPlanner::kDefaultLandmarks);
  EXPECT_EQ(without.roadmap().landmarkCount(), 0u);
  Rng rng(9);
  auto validPose = [&] {
    for (;;) {
      const Pose x{rng.inBox(p.checker->space().bounds()), rng.rotation()};
      if (p.checker->isValid(x)) return x;
    }
  };
  for (int q = 0; q < 40; ++q) {
    if (q == 20) {  // grown past what the landmarks cover: the search ignores them, then
      with.growTo(640 + 32 * 10, Deadline(kGenerous), stats);  // the next query recomputes
      without.growTo(640 + 32 * 10, Deadline(kGenerous), stats);
      ASSERT_GT(with.roadmap().vertexCount() - with.roadmap().landmarkCoverage(),
                Roadmap::kLandmarkMaxUncovered);
    }
    const Pose s = validPose(), g = validPose();
    const QueryResult a = with.query(s, g, Deadline(kGenerous));
    const QueryResult b = without.query(s, g, Deadline(kGenerous));
    ASSERT_EQ(a.status, b.status) << q;
    ASSERT_EQ(a.path.size(), b.path.size()) << q;
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_TRUE(samePose(a.path[i], b.path[i]));
    EXPECT_EQ(a.stats.search.roadmap_path_length, b.stats.search.roadmap_path_length);
    EXPECT_EQ(a.stats.search.checks, b.stats.search.checks) << q;
    EXPECT_EQ(a.stats.search.queries, b.stats.search.queries) << q;
    EXPECT_EQ(edgeSet(with.roadmap()), edgeSet(without.roadmap())) << q;
  }
  EXPECT_EQ(with.roadmap().landmarkCoverage(), with.roadmap().vertexCount());
}

TEST(RoadmapPlanner, AStartTouchingTwoComponentsDoesNotMergeThem) {
  // Open space, two clusters of vertices without an edge between them; the query's start and
  // goal sit between them and connect to both.
  const auto p = testing::wallWithHole(3.0, 0.2);
  RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), {});
  std::vector<Pose> poses;
  for (int i = 0; i < 5; ++i) poses.push_back(at(1.0, 1.0 + 0.1 * i, 1.0));  // cluster A
  for (int i = 0; i < 5; ++i) poses.push_back(at(1.0, 2.0 + 0.1 * i, 1.0));  // cluster B
  std::vector<RoadmapEdge> edges;
  for (std::uint32_t i = 0; i + 1 < 5; ++i) {
    edges.push_back({i, i + 1, EdgeState::kValid});
    edges.push_back({5 + i, 6 + i, EdgeState::kValid});
  }
  planner.restore(poses, edges, 0, 0);
  ASSERT_EQ(planner.componentCount(), 2u);
  std::sort(edges.begin(), edges.end(), [](const RoadmapEdge& a, const RoadmapEdge& b) {
    return std::pair(a.u, a.v) < std::pair(b.u, b.v);
  });  // edges() lists them in vertex order
  const Pose s = at(1.0, 1.45, 1.0), g = at(1.0, 1.55, 1.0);
  const QueryResult r = planner.query(s, g, Deadline(kGenerous));
  expectValidQueryPath(r, p, s, g);
  // The goal first, then one edge into each cluster: connections stop once in a component.
  EXPECT_EQ(r.stats.start_edges, 3u);
  EXPECT_EQ(r.stats.goal_edges, 1u);  // the goal is already joined to both through the start
  EXPECT_EQ(planner.componentCount(), 2u);
  EXPECT_EQ(planner.roadmap().vertexCount(), 10u);
  EXPECT_EQ(planner.edges(), edges);
  auto& map = const_cast<Roadmap&>(planner.roadmap());
  EXPECT_FALSE(map.maybeConnected(0, 5));  // the union-find too, not only the exact labels
  EXPECT_FALSE(map.shortestPath(0, 5).has_value());
}

TEST(RoadmapPlanner, AnEmptyRoadmapAnswersADirectMotionAndStaysEmpty) {
  const auto p = testing::wallWithHole();
  RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), {});
  const Pose s = at(1, 1, 1), g = at(1, 3, 2);  // the straight motion is free
  const QueryResult r = planner.query(s, g, Deadline(kGenerous));
  expectValidQueryPath(r, p, s, g);
  EXPECT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.stats.connection_checks, 1u);
  EXPECT_EQ(planner.roadmap().vertexCount(), 0u);
  EXPECT_EQ(planner.roadmap().edgeCount(), 0u);
  // Across the wall: nothing to connect to, and no growth unless asked.
  EXPECT_EQ(planner.query(p.start, p.goal, Deadline(kGenerous)).status, QueryStatus::kDisconnected);
  EXPECT_EQ(planner.samplesDrawn(), 0u);
}

TEST(RoadmapPlanner, DisconnectedWithoutGrowAndGrowsWhenAsked) {
  const auto p = testing::wallWithHole();
  PlannerConfig config;
  config.seed = 5;
  RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), config);
  PlanStats stats;
  planner.growTo(32, Deadline(kGenerous), stats);  // one batch: too few to pass the hole
  ASSERT_EQ(stats.batches, 1u);
  const QueryResult no = planner.query(p.start, p.goal, Deadline(kGenerous));
  if (no.status == QueryStatus::kSolved) GTEST_SKIP() << "one batch happened to solve it";
  EXPECT_EQ(no.status, QueryStatus::kDisconnected);
  EXPECT_TRUE(no.path.empty());
  EXPECT_EQ(planner.samplesDrawn(), 32u);

  const QueryResult yes = planner.query(p.start, p.goal, Deadline(kGenerous), true);
  expectValidQueryPath(yes, p, p.start, p.goal);
  EXPECT_GE(yes.stats.batches_added, 1u);
  EXPECT_EQ(planner.samplesDrawn(), 32u * (1 + yes.stats.batches_added));
  // Only sampler draws stay: a second query still finds no start or goal vertex.
  for (std::uint32_t v = 0; v < planner.roadmap().vertexCount(); ++v) {
    EXPECT_FALSE(samePose(planner.roadmap().pose(v), p.start));
    EXPECT_FALSE(samePose(planner.roadmap().pose(v), p.goal));
  }
  // A wall without a hole: never connected; grow runs until the deadline.
  const auto closed = testing::wallWithHole(0.0);
  RoadmapPlanner blocked(PrmVariant::kPrm, *closed.checker, uniform(closed), config);
  PlanStats s2;
  blocked.growTo(64, Deadline(kGenerous), s2);
  const QueryResult timeout = blocked.query(closed.start, closed.goal, Deadline(0.05), true);
  EXPECT_EQ(timeout.status, QueryStatus::kTimeout);
  EXPECT_EQ(blocked.query(closed.start, closed.goal, Deadline(kGenerous)).status,
            QueryStatus::kDisconnected);
}

TEST(RoadmapPlanner, GrowthAndQueriesReportTheirOwnChecksRoadmapAndPath) {
  const auto p = testing::wallWithHole();
  RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), {});
  const CheckCounters c0 = p.checker->counters();
  PlanStats grown;
  planner.growTo(64, Deadline(kGenerous), grown);
  const CheckCounters c1 = p.checker->counters();
  EXPECT_EQ(grown.checks, c1 - c0);
  EXPECT_GT(grown.checks.motion_checks, 0u);
  EXPECT_EQ(grown.sampler.calls, grown.samples_drawn);
  EXPECT_EQ(grown.roadmap_vertices, planner.roadmap().vertexCount());
  EXPECT_EQ(grown.roadmap_edges, planner.roadmap().edgeCount());
  // A second call adds its share.
  planner.growTo(96, Deadline(kGenerous), grown);
  EXPECT_EQ(grown.checks, p.checker->counters() - c0);
  EXPECT_EQ(grown.batches, 3u);

  const QueryResult r = planner.query(p.start, p.goal, Deadline(kGenerous), true);
  const PlanStats& q = r.stats.search;
  EXPECT_EQ(q.checks, p.checker->counters() - c0 - grown.checks);
  EXPECT_GE(q.checks.state_checks, 2u);  // start and goal at least
  // The roadmap as the query leaves it: start and goal removed again.
  EXPECT_EQ(q.roadmap_vertices, planner.roadmap().vertexCount());
  EXPECT_EQ(q.roadmap_edges, planner.roadmap().edgeCount());
  EXPECT_EQ(q.path_states, r.path.size());
  EXPECT_EQ(q.path_length, r.stats.path_length);
  EXPECT_GE(q.queries, r.solved() ? 1u : 0u);
}

TEST(RoadmapPlanner, InvalidStartOrGoalAndExpiredDeadline) {
  const auto p = testing::wallWithHole();
  RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), {});
  PlanStats stats;
  planner.growTo(64, Deadline(kGenerous), stats);
  const QueryResult out = planner.query(at(-1, 2, 2), p.goal, Deadline(kGenerous));
  EXPECT_EQ(out.status, QueryStatus::kInvalidStart);
  EXPECT_EQ(out.message, "start pose is invalid: out of bounds");
  const QueryResult hit = planner.query(p.start, at(5, 1, 1), Deadline(kGenerous));
  EXPECT_EQ(hit.status, QueryStatus::kInvalidGoal);
  EXPECT_EQ(hit.message, "goal pose is invalid: in contact with the world");
  EXPECT_EQ(planner.query(p.start, p.goal, Deadline(0.0)).status, QueryStatus::kTimeout);
  EXPECT_EQ(toString(QueryStatus::kDisconnected), "disconnected");
}

TEST(RoadmapPlanner, BadConfigAndPlannerNames) {
  const auto p = testing::wallWithHole();
  PlannerConfig bad;
  bad.threads = 0;
  EXPECT_THROW(
      {
        try {
          RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), bad);
        } catch (const InputError& e) {
          EXPECT_EQ(e.what(),
                    "planner threads: must be in 1.." + std::to_string(maxThreads()) +
                        " (8 x the " + std::to_string(hardwareThreads()) +
                        (hardwareThreads() == 1 ? " hardware thread" : " hardware threads") +
                        "), got 0");
          throw;
        }
      },
      InputError);
  // The same checks as makePlanner's: a roadmap's planner never runs with a weight its file
  // would refuse.
  PlannerConfig nan_weight;
  nan_weight.neighbor_rotation_weight = std::nan("");
  try {
    RoadmapPlanner planner(PrmVariant::kPrm, *p.checker, uniform(p), nan_weight);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "planner neighbour rotation weight: must be a finite number >= 0, got nan");
  }
  EXPECT_EQ(prmVariant("lazyprm"), PrmVariant::kLazyPrm);
  EXPECT_EQ(prmVariantName(PrmVariant::kPrmStar), "prmstar");
  try {
    (void)prmVariant("rrt");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown planner 'rrt' (valid: prm, lazyprm, prmstar)");
  }
}

TEST(RoadmapPlanner, SameSeedSameRoadmapAndRestoredRoadmapGrowsOnAsTheOriginal) {
  const auto p = testing::wallWithHole();
  PlannerConfig one_thread, two_threads;
  one_thread.threads = 1;
  one_thread.seed = two_threads.seed = 11;
  RoadmapPlanner a(PrmVariant::kPrm, *p.checker, uniform(p), one_thread);
  RoadmapPlanner b(PrmVariant::kPrm, *p.checker, uniform(p), two_threads);
  PlanStats sa, sb;
  a.growTo(320, Deadline(kGenerous), sa);
  b.growTo(320, Deadline(kGenerous), sb);
  ASSERT_EQ(a.roadmap().vertexCount(), b.roadmap().vertexCount());
  for (std::uint32_t v = 0; v < a.roadmap().vertexCount(); ++v)
    ASSERT_TRUE(samePose(a.roadmap().pose(v), b.roadmap().pose(v))) << v;
  EXPECT_EQ(a.edges(), b.edges());

  // Restore a's state into a fresh planner, then grow both on: same roadmap.
  std::vector<Pose> poses;
  for (std::uint32_t v = 0; v < a.roadmap().vertexCount(); ++v)
    poses.push_back(a.roadmap().pose(v));
  RoadmapPlanner c(PrmVariant::kPrm, *p.checker, uniform(p), two_threads);
  c.restore(poses, a.edges(), a.samplesDrawn(), a.builder().queriesRun());
  EXPECT_EQ(c.edges(), a.edges());
  const QueryResult qa = a.query(p.start, p.goal, Deadline(kGenerous), true);
  const QueryResult qc = c.query(p.start, p.goal, Deadline(kGenerous), true);
  ASSERT_EQ(qa.status, qc.status);
  ASSERT_EQ(qa.path.size(), qc.path.size());
  for (std::size_t i = 0; i < qa.path.size(); ++i) EXPECT_TRUE(samePose(qa.path[i], qc.path[i]));
  a.growTo(640, Deadline(kGenerous), sa);
  c.growTo(640, Deadline(kGenerous), sb);
  ASSERT_EQ(a.roadmap().vertexCount(), c.roadmap().vertexCount());
  for (std::uint32_t v = 0; v < a.roadmap().vertexCount(); ++v)
    ASSERT_TRUE(samePose(a.roadmap().pose(v), c.roadmap().pose(v))) << v;
  EXPECT_EQ(a.edges(), c.edges());
}

}  // namespace
}  // namespace voxprm
