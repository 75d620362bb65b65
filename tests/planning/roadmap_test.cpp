#include "voxprm/planning/roadmap.h"
#include "roadmap_oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

TEST(Roadmap, AStarFindsTheShortestPathOfABellmanFordOracle) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    Roadmap map(space);
    constexpr int n = 60;
    for (int i = 0; i < n; ++i) map.addVertex(Pose{rng.inBox(space.bounds()), rng.rotation()});
    struct E {
      std::uint32_t u, v;
    };
    std::vector<E> edges;
    for (int i = 0; i < 150; ++i) {
      const auto u = static_cast<std::uint32_t>(rng.below(n));
      const auto v = static_cast<std::uint32_t>(rng.below(n));
      if (u == v) continue;
      map.addEdge(u, v, EdgeState::kValid);
      edges.push_back({u, v});
    }
    // Bellman-Ford from vertex 0.
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    dist[0] = 0;
    for (int it = 0; it < n; ++it)
      for (const auto& e : edges) {
        const double w = space.distance(map.pose(e.u), map.pose(e.v));
        dist[e.v] = std::min(dist[e.v], dist[e.u] + w);
        dist[e.u] = std::min(dist[e.u], dist[e.v] + w);
      }
    for (std::uint32_t target = 1; target < n; ++target) {
      const auto path = map.shortestPath(0, target);
      ASSERT_EQ(path.has_value(), std::isfinite(dist[target]));
      EXPECT_EQ(map.maybeConnected(0, target), path.has_value());
      if (!path) continue;
      ASSERT_EQ(path->front(), 0u);
      ASSERT_EQ(path->back(), target);
      double length = 0;
      for (std::size_t i = 1; i < path->size(); ++i) {
        EXPECT_NO_THROW((void)map.edgeState((*path)[i - 1], (*path)[i]));
        length += space.distance(map.pose((*path)[i - 1]), map.pose((*path)[i]));
      }
      EXPECT_NEAR(length, dist[target], 1e-9);
    }
  }
}

// ---- shortest paths against a Dijkstra oracle -----------------------------------------------

/// Checks shortestPath(from, to) for every `to` against the oracle: found exactly when
/// reachable, a chain of edges from `from` to `to`, as long as the oracle's distance.
void expectShortestPaths(Roadmap& map, std::uint32_t from, const char* what) {
  const std::vector<double> d = test::oracleDistances(map, from);
  for (std::uint32_t to = 0; to < map.vertexCount(); ++to) {
    const auto path = map.shortestPath(from, to);
    ASSERT_EQ(path.has_value(), std::isfinite(d[to])) << what << ": " << from << " -> " << to;
    if (!path) continue;
    ASSERT_EQ(path->front(), from);
    ASSERT_EQ(path->back(), to);
    double length = 0;
    for (std::size_t i = 1; i < path->size(); ++i) {
      ASSERT_NO_THROW((void)map.edgeState((*path)[i - 1], (*path)[i])) << what;
      length += map.weight((*path)[i - 1], (*path)[i]);
    }
    EXPECT_NEAR(length, d[to], 1e-9 * (1 + d[to])) << what << ": " << from << " -> " << to;
  }
}

/// A roadmap-like graph: poses in a box, each joined to `k` nearest earlier ones with
/// probability `p` (so that several components form), and a few random long edges.
void randomRoadmap(Roadmap& map, Rng& rng, int n, int k, double p, int long_edges) {
  const Aabb box{Vec3::Zero(), Vec3::Constant(10)};
  for (int i = 0; i < n; ++i) {
    const auto v = map.addVertex(Pose{rng.inBox(box), rng.rotation()});
    std::vector<std::pair<double, std::uint32_t>> near;
    for (std::uint32_t u = 0; u < v; ++u) near.emplace_back(map.weight(u, v), u);
    std::sort(near.begin(), near.end());
    for (int j = 0; j < k && j < static_cast<int>(near.size()); ++j)
      if (rng.uniform01() < p) map.addEdge(near[j].second, v, EdgeState::kValid);
  }
  for (int i = 0; i < long_edges; ++i) {
    const auto u = static_cast<std::uint32_t>(rng.below(map.vertexCount()));
    const auto v = static_cast<std::uint32_t>(rng.below(map.vertexCount()));
    if (u != v) map.addEdge(u, v, EdgeState::kUnchecked);
  }
}

TEST(RoadmapSearch, BidirectionalAStarMatchesDijkstraOnRandomRoadmaps) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Rng rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    Roadmap map(space);
    randomRoadmap(map, rng, 150, 3, trial % 2 ? 0.5 : 0.9, trial % 3);
    for (int q = 0; q < 3; ++q)
      expectShortestPaths(map, static_cast<std::uint32_t>(rng.below(150)), "no landmarks");
    EXPECT_EQ(map.shortestPath(7, 7), std::vector<std::uint32_t>{7});
  }
}

TEST(RoadmapSearch, LandmarkBoundsKeepPathsShortestAsVerticesComeAndEdgesGo) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Rng rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    Roadmap map(space);
    randomRoadmap(map, rng, 150, 3, trial % 2 ? 0.45 : 0.9, 2);
    map.computeLandmarks(1 + trial % 4);
    ASSERT_EQ(map.landmarkCoverage(), 150u);
    for (int q = 0; q < 2; ++q)
      expectShortestPaths(map, static_cast<std::uint32_t>(rng.below(150)), "landmarks");
    // Edges removed: the distances computed before stay lower bounds.
    for (int i = 0; i < 30; ++i) {
      const auto u = static_cast<std::uint32_t>(rng.below(150));
      std::uint32_t v = UINT32_MAX;
      map.forEachNeighbor(u, [&](std::uint32_t w, double, EdgeState) { v = w; });
      if (v != UINT32_MAX) map.removeEdge(u, v);
    }
    ASSERT_GT(map.landmarkCount(), 0u);
    expectShortestPaths(map, static_cast<std::uint32_t>(rng.below(150)), "edges removed");
    // Temporary vertices (a query's start and goal, a grown batch) joined to old ones across
    // and within components, and to each other: shortcuts the landmarks know nothing of.
    map.checkpoint();
    for (int i = 0; i < 6; ++i) {
      const auto x = map.addVertex(Pose{rng.inBox(space.bounds()), rng.rotation()});
      for (int j = 0; j < 3; ++j)
        map.addEdge(x, static_cast<std::uint32_t>(rng.below(x)), EdgeState::kValid);
    }
    ASSERT_GT(map.landmarkCount(), 0u);
    for (const std::uint32_t from : {150u, 155u, static_cast<std::uint32_t>(rng.below(150))})
      expectShortestPaths(map, from, "temporary vertices");
    map.rollback();
    ASSERT_EQ(map.landmarkCoverage(), 150u);
    expectShortestPaths(map, static_cast<std::uint32_t>(rng.below(150)), "rolled back");
    // An edge between two old vertices could shorten their distances: the landmarks go.
    map.addEdge(0, 149, EdgeState::kValid);
    EXPECT_EQ(map.landmarkCount(), 0u);
    expectShortestPaths(map, 0, "landmarks dropped");
  }
}

TEST(RoadmapSearch, LandmarkDistancesAreGraphDistancesFromAVertexOfEachComponent) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Rng rng(13);
  Roadmap map(space);
  randomRoadmap(map, rng, 120, 2, 0.6, 0);
  constexpr unsigned kCount = 3;
  map.computeLandmarks(kCount);
  const auto labels = map.componentLabels();
  for (unsigned l = 0; l < kCount; ++l) {
    // The landmark of each component is the vertex at distance 0 (the farthest-first pick).
    std::vector<std::uint32_t> landmark(120, UINT32_MAX);
    for (std::uint32_t v = 0; v < 120; ++v)
      if (map.landmarkDistance(v, l) == 0.0 && landmark[labels[v]] == UINT32_MAX)
        landmark[labels[v]] = v;
    for (std::uint32_t c = 0; c < 120; ++c) {
      if (labels[c] != c) continue;
      ASSERT_NE(landmark[c], UINT32_MAX) << "component " << c << " landmark " << l;
      const auto d = test::oracleDistances(map, landmark[c]);
      for (std::uint32_t v = 0; v < 120; ++v) {
        if (labels[v] != c) continue;
        EXPECT_NEAR(map.landmarkDistance(v, l), d[v], 1e-9) << v;
      }
    }
  }
}

// A stored roadmap's edges are distinct, so they are added without the look for an existing
// one: a vertex of 200,000 edges (a star, as a hand-made file may hold) loads in linear time
// and reads back as addEdge would have built it.
TEST(Roadmap, DistinctEdgesOfAStarAreAddedWithoutTheDuplicateLook) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Roadmap a(space), b(space);
  Rng rng(3);
  constexpr std::uint32_t kLeaves = 200000;
  for (std::uint32_t v = 0; v <= kLeaves; ++v) {
    const Pose x{rng.inBox(Aabb{Vec3::Zero(), Vec3::Constant(10)}), rng.rotation()};
    (void)a.addVertex(x);
    (void)b.addVertex(x);
  }
  for (std::uint32_t v = 1; v <= kLeaves; ++v) a.addNewEdge(0, v, EdgeState::kValid);
  for (std::uint32_t v = 1; v <= 1000; ++v) b.addEdge(0, v, EdgeState::kValid);
  EXPECT_EQ(a.edgeCount(), kLeaves);
  EXPECT_EQ(a.componentCount(), 1U);
  EXPECT_TRUE(a.maybeConnected(1, kLeaves));
  for (std::uint32_t v = 1; v <= 1000; ++v) ASSERT_EQ(a.edgeState(0, v), b.edgeState(0, v)) << v;
}

TEST(Roadmap, RemovingEdgesAndRebuildingComponents) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Constant(10)});
  Roadmap map(space);
  for (int i = 0; i < 4; ++i) map.addVertex(Pose{Vec3(i, 0, 0), Quat::Identity()});
  map.addEdge(0, 1, EdgeState::kUnchecked);
  map.addEdge(1, 2, EdgeState::kUnchecked);
  map.addEdge(2, 1, EdgeState::kUnchecked);  // duplicate: ignored
  EXPECT_EQ(map.edgeCount(), 2u);
  EXPECT_TRUE(map.maybeConnected(0, 2));
  EXPECT_FALSE(map.maybeConnected(0, 3));
  map.setEdgeState(1, 2, EdgeState::kValid);
  EXPECT_EQ(map.edgeState(2, 1), EdgeState::kValid);
  EXPECT_EQ(map.edgeState(0, 1), EdgeState::kUnchecked);
  map.removeEdge(1, 2);
  EXPECT_EQ(map.edgeCount(), 1u);
  EXPECT_FALSE(map.shortestPath(0, 2).has_value());
  EXPECT_TRUE(map.maybeConnected(0, 2));  // conservative until rebuilt
  map.rebuildComponents();
  EXPECT_FALSE(map.maybeConnected(0, 2));
  EXPECT_TRUE(map.maybeConnected(0, 1));
}

}  // namespace
}  // namespace voxprm
