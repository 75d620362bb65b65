// The roadmap builder's connection strategies and expansion step: per-component connection keeps
// exactly the connectivity of trying all k neighbours (an oracle: the same samples connected
// both ways) with fewer motion checks; expansion adds only checked, valid edges and stays
// deterministic across thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "roadmap_oracle.h"
#include "synthetic_problems.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/planning/roadmap_builder.h"
#include "voxprm/sampling/uniform_sampler.h"

namespace voxprm {
namespace {

using testing::SyntheticProblem;

StateSamplerAllocator uniformFor(const SyntheticProblem& p) {
  const CollisionChecker* checker = p.checker.get();
  return [checker] { return std::make_unique<UniformSampler>(*checker); };
}

// Grows `batches` batches (sample batches only when expand_every == 0).
void grow(RoadmapBuilder& b, std::size_t batches) {
  PlanStats stats;
  const Deadline forever(1e9);
  for (std::size_t i = 0; i < batches; ++i) ASSERT_TRUE(b.grow(forever, stats));
}

TEST(RoadmapBuilder, PerComponentKeepsTheConnectivityOfAllNearestWithFewerChecks) {
  // A wall with a small hole: several components live side by side for a while.
  for (const double hole : {1.4, 3.0}) {
    SyntheticProblem p = testing::wallWithHole(hole);
    PlannerConfig all;
    all.seed = 7;
    all.expand_every = 0;
    all.connection = ConnectionStrategy::kAllNearest;
    PlannerConfig per = all;
    per.connection = ConnectionStrategy::kPerComponent;

    RoadmapBuilder a(PrmVariant::kPrm, *p.checker, uniformFor(p), all);
    RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), per);
    std::uint64_t checks_all = 0, checks_per = 0;
    for (int round = 0; round < 8; ++round) {
      std::uint64_t m0 = p.checker->counters().motion_checks;
      grow(a, 2);
      checks_all += p.checker->counters().motion_checks - m0;
      m0 = p.checker->counters().motion_checks;
      grow(b, 2);
      checks_per += p.checker->counters().motion_checks - m0;
      ASSERT_EQ(a.roadmap().vertexCount(), b.roadmap().vertexCount());
      // Same samples; same components after every pair of batches.
      EXPECT_EQ(a.roadmap().componentLabels(), b.roadmap().componentLabels())
          << "hole " << hole << " round " << round;
      EXPECT_LE(b.roadmap().edgeCount(), a.roadmap().edgeCount());
    }
    EXPECT_LT(checks_per * 2, checks_all) << "hole " << hole;
  }
}

using EdgeKeys = std::set<std::pair<std::uint32_t, std::uint32_t>>;
EdgeKeys edgeKeys(const Roadmap& map) {
  EdgeKeys e;
  map.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState) { e.insert({u, v}); });
  return e;
}

// Useful cycles (PlannerConfig::cycle_stretch): the same samples give the same vertices, tree
// edges and components as without them; each extra edge is a valid motion at the motion
// resolution and, when added, shortened the roadmap path between its ends by more than the
// stretch (measured in the roadmap before its batch plus the new vertex's tree edges); at most
// cycle_checks were checked per new vertex and component; and roadmap paths get shorter.
TEST(RoadmapBuilder, UsefulCyclesShortenRoadmapPathsByTheStretchAndKeepComponents) {
  for (const double hole : {1.4, 3.0}) {
    SyntheticProblem p = testing::wallWithHole(hole);
    PlannerConfig tree;
    tree.seed = 7;
    PlannerConfig cyclic = tree;
    cyclic.cycle_stretch = 1.5;
    cyclic.cycle_checks = 2;
    RoadmapBuilder a(PrmVariant::kPrm, *p.checker, uniformFor(p), tree);
    RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), cyclic);
    PlanStats stats_a, stats_b;
    const Deadline forever(1e9);
    std::size_t cycle_edges = 0;
    for (int batch = 0; batch < 12; ++batch) {
      const Roadmap before = b.roadmap();
      const std::size_t base = before.vertexCount();
      const EdgeKeys tree_before = edgeKeys(a.roadmap());
      ASSERT_TRUE(a.addBatch(forever, stats_a));
      ASSERT_TRUE(b.addBatch(forever, stats_b));
      ASSERT_EQ(a.roadmap().vertexCount(), b.roadmap().vertexCount());
      EXPECT_EQ(a.roadmap().componentLabels(), b.roadmap().componentLabels()) << batch;
      const EdgeKeys ea = edgeKeys(a.roadmap()), eb = edgeKeys(b.roadmap());
      EdgeKeys tree_new;
      for (const auto& e : ea) {
        EXPECT_TRUE(eb.contains(e)) << "tree edge " << e.first << "-" << e.second;
        if (!tree_before.contains(e)) tree_new.insert(e);
      }
      // Per new vertex and component, the cycle edges of this batch.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> per_component;
      const auto labels = before.componentLabels();
      for (const auto& [u, x] : eb) {
        if (ea.contains({u, x}) || x < base) continue;
        ++cycle_edges;
        ASSERT_LT(u, base) << "a cycle edge joins the new vertex to an older one";
        const Pose& pu = b.roadmap().pose(u);
        const Pose& px = b.roadmap().pose(x);
        EXPECT_TRUE(p.checker->checkMotion(pu, px)) << u << "-" << x;
        ++per_component[{x, labels[u]}];
        // The roadmap before the batch, the new vertex and its tree edges into old vertices.
        Roadmap h = before;
        for (std::uint32_t v = static_cast<std::uint32_t>(base); v <= x; ++v)
          (void)h.addVertex(b.roadmap().pose(v));
        for (const auto& [t, y] : tree_new)
          if (y == x && t < base) h.addEdge(t, x, EdgeState::kValid);
        const double direct = b.roadmap().weight(u, x);
        EXPECT_GT(test::oracleDistances(h, x)[u], cyclic.cycle_stretch * direct) << u << "-" << x;
      }
      for (const auto& [key, n] : per_component)
        EXPECT_LE(n, static_cast<int>(cyclic.cycle_checks));
    }
    EXPECT_GT(cycle_edges, 0u) << "hole " << hole;
    EXPECT_EQ(stats_b.cycle_edges, cycle_edges);
    EXPECT_EQ(stats_a.cycle_edges, 0u);
    // Shorter roadmap paths: the mean over vertex pairs of one component.
    const auto labels = b.roadmap().componentLabels();
    double sum_a = 0, sum_b = 0;
    for (std::uint32_t s = 0; s < b.roadmap().vertexCount(); s += 17) {
      const auto da = test::oracleDistances(a.roadmap(), s),
                 db = test::oracleDistances(b.roadmap(), s);
      for (std::uint32_t v = 0; v < b.roadmap().vertexCount(); ++v) {
        if (labels[v] != labels[s]) continue;
        EXPECT_LE(db[v], da[v] * (1 + 1e-12));
        sum_a += da[v];
        sum_b += db[v];
      }
    }
    EXPECT_LT(sum_b, 0.9 * sum_a) << "hole " << hole;
  }
}

TEST(RoadmapBuilder, UsefulCyclesAreTheSameForAnyThreadCount) {
  SyntheticProblem p = testing::wallWithHole(1.4);
  std::vector<EdgeKeys> edges;
  for (unsigned threads : {1u, 2u, 3u}) {
    PlannerConfig config;
    config.seed = 13;
    config.threads = threads;
    config.cycle_stretch = 2.0;
    RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), config);
    grow(b, 8);
    edges.push_back(edgeKeys(b.roadmap()));
  }
  EXPECT_EQ(edges[0], edges[1]);
  EXPECT_EQ(edges[0], edges[2]);
}

TEST(RoadmapBuilder, ExpansionAddsOnlyValidEdgesAndVerticesInBounds) {
  SyntheticProblem p = testing::wallWithHole(1.4);
  PlannerConfig config;
  config.seed = 3;
  config.expand_every = 1;  // every other batch is an expansion
  RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), config);
  PlanStats stats;
  const Deadline forever(1e9);
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(b.grow(forever, stats));
  EXPECT_EQ(stats.batches, 3u);
  EXPECT_EQ(stats.expansions, 3u);
  // Expansion adds walk chains beyond the sample batches' vertices.
  EXPECT_GT(b.roadmap().vertexCount(), 3 * config.batch_size);
  for (std::uint32_t v = 0; v < b.roadmap().vertexCount(); ++v)
    ASSERT_TRUE(p.checker->isValid(b.roadmap().pose(v))) << "vertex " << v;
  std::size_t edges = 0;
  b.roadmap().forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState state) {
    ++edges;
    EXPECT_EQ(state, EdgeState::kValid);
    EXPECT_TRUE(p.checker->checkMotion(b.roadmap().pose(u), b.roadmap().pose(v))) << u << "-" << v;
  });
  EXPECT_EQ(edges, b.roadmap().edgeCount());
}

TEST(RoadmapBuilder, ExpansionIsTheSameForAnyThreadCount) {
  SyntheticProblem p = testing::wallWithHole(1.4);
  std::vector<std::vector<std::uint32_t>> labels;
  std::vector<std::vector<Pose>> poses;
  for (unsigned threads : {1u, 2u, 3u}) {
    PlannerConfig config;
    config.seed = 11;
    config.threads = threads;
    config.expand_every = 1;
    RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), config);
    grow(b, 6);
    labels.push_back(b.roadmap().componentLabels());
    poses.emplace_back();
    for (std::uint32_t v = 0; v < b.roadmap().vertexCount(); ++v)
      poses.back().push_back(b.roadmap().pose(v));
  }
  for (std::size_t i = 1; i < poses.size(); ++i) {
    EXPECT_EQ(labels[i], labels[0]);
    ASSERT_EQ(poses[i].size(), poses[0].size());
    for (std::size_t v = 0; v < poses[0].size(); ++v) {
      EXPECT_EQ(poses[i][v].p, poses[0][v].p);
      EXPECT_EQ(poses[i][v].q.coeffs(), poses[0][v].q.coeffs());
    }
  }
}

// Records what the builder tells it before each batch, and draws uniformly.
class ProgressRecorder final : public StateSampler {
 public:
  ProgressRecorder(const CollisionChecker& checker, std::vector<std::uint64_t>* seen)
      : inner_(checker), seen_(seen) {}
  bool sample(Rng& rng, Pose& out) override { return inner_.sample(rng, out); }
  [[nodiscard]] std::string_view name() const override { return "recorder"; }
  void beginBatch(std::uint64_t samples_drawn) override { seen_->push_back(samples_drawn); }

 private:
  UniformSampler inner_;
  std::vector<std::uint64_t>* seen_;
};

TEST(RoadmapBuilder, TellsEverySamplerTheSamplesDrawnBeforeEachBatch) {
  SyntheticProblem p = testing::wallWithHole(1.4);
  PlannerConfig config;
  config.seed = 5;
  config.threads = 2;
  config.batch_size = 16;
  config.expand_every = 0;  // sample batches only
  // Each thread's sampler hears the same counts, the batch starts, whatever it drew itself: the
  // three batches' and, for PRM, the fourth's, drawn ahead during the third batch's edge checks.
  // LazyPRM checks no edges while it grows, so it draws nothing ahead.
  for (const auto& [variant, expected] :
       {std::pair{PrmVariant::kPrm, std::vector<std::uint64_t>{0, 16, 32, 48}},
        std::pair{PrmVariant::kLazyPrm, std::vector<std::uint64_t>{0, 16, 32}}}) {
    std::vector<std::vector<std::uint64_t>> seen(config.threads);
    std::size_t made = 0;
    const CollisionChecker* checker = p.checker.get();
    RoadmapBuilder b(
        variant, *checker,
        [&]() -> std::unique_ptr<StateSampler> {
          return std::make_unique<ProgressRecorder>(*checker, &seen[made++]);
        },
        config);
    grow(b, 3);
    ASSERT_EQ(made, config.threads);
    EXPECT_EQ(seen[0], expected);
    EXPECT_EQ(seen[1], expected);
    EXPECT_EQ(b.samplesDrawn(), 48u);
  }
}

// The vertices are exactly the valid samples of streams 0 .. kB-1, in sample order, whether a
// batch was drawn in its own pass or ahead, in the last batch's edge checks (an oracle: the
// uniform sampler run on each stream here), with any thread count; and the samplers' totals
// count the drawn batches only.
TEST(RoadmapBuilder, VerticesAreTheValidSamplesOfTheRunsStreamsInOrder) {
  SyntheticProblem p = testing::wallWithHole(1.4);
  std::vector<Pose> expected;
  UniformSampler oracle(*p.checker);
  const Rng root = Rng(9).fork(0);  // RoadmapBuilder's sample_root_
  for (std::uint64_t j = 0; j < 4 * 16; ++j) {
    Rng rng = root.fork(j);
    Pose x;
    if (oracle.sample(rng, x)) expected.push_back(x);
  }
  ASSERT_GT(expected.size(), 40u);
  for (const unsigned threads : {1u, 2u}) {
    PlannerConfig config;
    config.seed = 9;
    config.threads = threads;
    config.batch_size = 16;
    config.expand_every = 0;
    RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), config);
    grow(b, 4);
    ASSERT_EQ(b.roadmap().vertexCount(), expected.size()) << threads;
    for (std::uint32_t v = 0; v < expected.size(); ++v) {
      ASSERT_EQ(b.roadmap().pose(v).p, expected[v].p) << threads << " " << v;
      ASSERT_EQ(b.roadmap().pose(v).q.coeffs(), expected[v].q.coeffs()) << threads << " " << v;
    }
    EXPECT_EQ(b.samplerTotals().calls, 64u);
    EXPECT_EQ(b.samplerTotals().successes, expected.size());
  }
}

// Each new vertex's candidates are its k nearest among the earlier vertices in the space's
// metric with the rotation weighted by the robot's size (2 sqrt(2/3) x its surface RMS radius):
// an oracle by brute force over that metric, in a world whose one obstacle is out of reach, so
// that every candidate edge is valid and, with all k tried, every candidate is an edge. The
// same samples under OMPL's weight 1 pick other neighbours, so the test tells the two apart.
TEST(RoadmapBuilder, NeighboursAreNearestInTheRobotAwareMetric) {
  TriangleMesh far_box = makeBox(Vec3::Constant(100), Vec3::Constant(101));
  SyntheticProblem p =
      testing::finish(makeBox(Vec3(-2, -1, -0.5), Vec3(2, 1, 0.5)), std::move(far_box),
                      testing::cube(0, 10), testing::at(1, 1, 1), testing::at(9, 9, 9));
  PlannerConfig config;
  config.seed = 3;
  config.batch_size = 16;
  config.neighbors = 5;
  config.connection = ConnectionStrategy::kAllNearest;
  const double w = RoadmapBuilder::neighborRotationWeight(*p.checker, config);
  EXPECT_NEAR(w, 2 * std::sqrt(2.0 / 3.0) * surfaceRmsRadius(p.robot), 1e-12);
  EXPECT_GT(w, 2.0);
  RoadmapBuilder b(PrmVariant::kPrm, *p.checker, uniformFor(p), config);
  EXPECT_EQ(b.neighborSpace().weights().rotation, w);
  grow(b, 4);
  const Roadmap& map = b.roadmap();
  ASSERT_EQ(map.vertexCount(), 64u);
  std::vector<std::set<std::uint32_t>> earlier(map.vertexCount());
  map.forEachEdge([&](std::uint32_t u, std::uint32_t v, EdgeState) { earlier[v].insert(u); });
  auto nearestBefore = [&](std::uint32_t v, double rotation_weight) {
    const Se3Space metric(p.space->bounds(), Se3Weights{1.0, rotation_weight});
    std::vector<Neighbor> all;
    for (std::uint32_t u = 0; u < v; ++u)
      all.push_back({u, metric.distance(map.pose(v), map.pose(u))});
    std::sort(all.begin(), all.end());
    std::set<std::uint32_t> k;
    for (std::size_t i = 0; i < std::min<std::size_t>(5, all.size()); ++i) k.insert(all[i].index);
    return k;
  };
  int differ = 0;
  for (std::uint32_t v = 0; v < map.vertexCount(); ++v) {
    ASSERT_EQ(earlier[v], nearestBefore(v, w)) << "vertex " << v;
    differ += earlier[v] != nearestBefore(v, 1.0);
  }
  EXPECT_GT(differ, 10);

  config.neighbor_rotation_weight = 1.0;
  EXPECT_EQ(RoadmapBuilder::neighborRotationWeight(*p.checker, config), 1.0);
}

}  // namespace
}  // namespace voxprm
