#include "voxprm/planning/nearest_neighbors.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

std::vector<Neighbor> bruteNearest(const Se3Space& space, const std::vector<Pose>& poses,
                                   const Pose& q, std::size_t k) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < poses.size(); ++i)
    all.push_back({static_cast<std::uint32_t>(i), space.distance(q, poses[i])});
  std::sort(all.begin(), all.end());
  if (all.size() > k) all.resize(k);
  return all;
}

std::vector<Neighbor> bruteRadius(const Se3Space& space, const std::vector<Pose>& poses,
                                  const Pose& q, double r) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double d = space.distance(q, poses[i]);
    if (d <= r) all.push_back({static_cast<std::uint32_t>(i), d});
  }
  std::sort(all.begin(), all.end());
  return all;
}

struct Case {
  const char* name;
  Se3Weights weights;
  Aabb box;
  bool lattice;  // positions on a coarse lattice: many exact ties and equal coordinates
};

class NearestNeighborsOracle : public ::testing::TestWithParam<Case> {};

TEST_P(NearestNeighborsOracle, MatchesLinearScanWhileGrowing) {
  const Case& c = GetParam();
  const Se3Space space(c.box, c.weights);
  Se3NearestNeighbors nn(space, 8);
  std::vector<Pose> poses;
  Rng rng(99);
  auto draw = [&] {
    Pose x{rng.inBox(c.box), rng.rotation()};
    if (c.lattice) {
      x.p = x.p.array().round();
      x.q = rng.below(2) ? Quat::Identity() : Quat(0, 1, 0, 0);
    }
    return x;
  };
  for (int round = 0; round < 12; ++round) {
    for (int i = 0; i < 150; ++i) {
      poses.push_back(draw());
      nn.add(poses.back());
    }
    ASSERT_EQ(nn.size(), poses.size());
    for (int qi = 0; qi < 25; ++qi) {
      const Pose q = qi % 5 == 0 ? poses[rng.below(poses.size())] : draw();
      for (std::size_t k : {std::size_t{1}, std::size_t{5}, std::size_t{10}, std::size_t{40}})
        ASSERT_EQ(nn.nearest(q, k), bruteNearest(space, poses, q, k)) << "k = " << k;
      const double r = space.maxExtent() * (0.02 + 0.1 * rng.uniform01());
      ASSERT_EQ(nn.withinRadius(q, r), bruteRadius(space, poses, q, r)) << "r = " << r;
    }
  }
  EXPECT_EQ(nn.nearest(poses[0], poses.size() + 5).size(), poses.size());
  nn.clear();
  EXPECT_EQ(nn.size(), 0u);
  EXPECT_TRUE(nn.nearest(poses[0], 3).empty());
}

INSTANTIATE_TEST_SUITE_P(
    Cases, NearestNeighborsOracle,
    ::testing::Values(Case{"unit_weights", {1.0, 1.0}, {Vec3(0, 0, 0), Vec3(10, 10, 10)}, false},
                      Case{"rotation_heavy", {1.0, 20.0}, {Vec3(0, 0, 0), Vec3(1, 1, 1)}, false},
                      Case{"flat_box", {0.5, 1.0}, {Vec3(-50, -5, 0), Vec3(50, 5, 0.01)}, false},
                      Case{"lattice_ties", {1.0, 1.0}, {Vec3(0, 0, 0), Vec3(3, 3, 3)}, true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(NearestNeighbors, IdenticalPositionsDoNotBreakSplitting) {
  const Se3Space space(Aabb{Vec3::Zero(), Vec3::Ones()});
  Se3NearestNeighbors nn(space, 4);
  std::vector<Pose> poses;
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    poses.push_back(Pose{Vec3(0.5, 0.5, 0.5), rng.rotation()});
    nn.add(poses.back());
  }
  const Pose q{Vec3(0.4, 0.5, 0.5), rng.rotation()};
  EXPECT_EQ(nn.nearest(q, 7), bruteNearest(space, poses, q, 7));
}

}  // namespace
}  // namespace voxprm
