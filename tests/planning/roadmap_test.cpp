#include "voxprm/planning/roadmap.h"

#include <gtest/gtest.h>

#include <limits>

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
