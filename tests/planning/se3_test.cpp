#include "voxprm/core/se3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

const Aabb kBounds{Vec3(-3, 0, 1), Vec3(5, 2, 4)};

Pose randomPose(Rng& rng) { return Pose{rng.inBox(kBounds), rng.rotation()}; }

Quat negated(const Quat& q) { return Quat(-q.w(), -q.x(), -q.y(), -q.z()); }

TEST(Se3Space, MetricAxiomsOnRandomPoses) {
  const Se3Space space(kBounds, Se3Weights{1.0, 2.5});
  Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const Pose a = randomPose(rng), b = randomPose(rng), c = randomPose(rng);
    EXPECT_EQ(space.distance(a, a), 0.0);
    EXPECT_EQ(space.distance(a, b), space.distance(b, a));
    EXPECT_GT(space.distance(a, b), 0.0);
    EXPECT_LE(space.distance(a, c), space.distance(a, b) + space.distance(b, c) + 1e-12);
  }
}

TEST(Se3Space, DistanceIsWeightedSumOfTranslationAndHalfAngle) {
  const Se3Space space(kBounds, Se3Weights{2.0, 3.0});
  const Pose a{Vec3(0, 0, 1), Quat::Identity()};
  // A rotation by 1 rad about z: quaternion angle on S^3 is 0.5 rad.
  const Pose b{Vec3(3, 0, 5), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))};
  EXPECT_NEAR(space.distance(a, b), 2.0 * 5.0 + 3.0 * 0.5, 1e-12);
  // The largest rotation distance is pi/2 (a half turn).
  const Pose c{a.p, Quat(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()))};
  EXPECT_NEAR(space.distance(a, c), 3.0 * std::numbers::pi / 2, 1e-12);
}

TEST(Se3Space, QuaternionAndItsNegationAreTheSameRotation) {
  const Se3Space space(kBounds);
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Pose a = randomPose(rng);
    const Pose b{a.p, negated(a.q)};
    EXPECT_EQ(space.distance(a, b), 0.0);
    const Pose c = randomPose(rng);
    EXPECT_NEAR(space.distance(a, c), space.distance(b, c), 1e-12);
  }
}

TEST(Se3Space, InterpolationEndpointsAndMidpoint) {
  const Se3Space space(kBounds);
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Pose a = randomPose(rng), b = randomPose(rng);
    const Pose x0 = space.interpolate(a, b, 0.0), x1 = space.interpolate(a, b, 1.0);
    EXPECT_EQ(x0.p, a.p);
    EXPECT_NEAR((x1.p - b.p).norm(), 0.0, 1e-12);  // a + (b - a) * 1, as OMPL
    EXPECT_NEAR(rotationDistance(x0.q, a.q), 0.0, 1e-6);
    EXPECT_NEAR(rotationDistance(x1.q, b.q), 0.0, 1e-6);
    const Pose m = space.interpolate(a, b, 0.5);
    EXPECT_NEAR(m.q.norm(), 1.0, 1e-12);
    EXPECT_NEAR((m.p - a.p).norm(), 0.5 * (b.p - a.p).norm(), 1e-12);
    // slerp moves along the shorter great arc at constant speed.
    const double r = rotationDistance(a.q, b.q);
    EXPECT_NEAR(rotationDistance(a.q, m.q), r / 2, 1e-9);
    EXPECT_NEAR(rotationDistance(m.q, b.q), r / 2, 1e-9);
    const Pose q = space.interpolate(a, b, 0.25);
    EXPECT_NEAR(rotationDistance(a.q, q.q), r / 4, 1e-9);
    EXPECT_NEAR(space.distance(a, m) + space.distance(m, b), space.distance(a, b), 1e-9);
  }
}

TEST(Se3Space, InterpolationTakesTheShorterArcForNegatedTargets) {
  const Se3Space space(kBounds);
  const Quat a = Quat::Identity();
  const Quat b(Eigen::AngleAxisd(0.6, Vec3::UnitY()));
  const Pose pa{Vec3(0, 1, 2), a};
  const Pose m1 = space.interpolate(pa, Pose{pa.p, b}, 0.5);
  const Pose m2 = space.interpolate(pa, Pose{pa.p, negated(b)}, 0.5);
  EXPECT_NEAR(rotationDistance(m1.q, m2.q), 0.0, 1e-7);
  EXPECT_NEAR(rotationDistance(a, m1.q), 0.15, 1e-9);  // quarter of 0.6 rad on S^3
}

TEST(Se3Space, ValidSegmentCountFollowsOmpl) {
  const Se3Space space(kBounds);  // diagonal sqrt(64 + 4 + 9) = sqrt(77)
  const double lvs = 0.01 * std::sqrt(77.0);
  EXPECT_DOUBLE_EQ(space.translationSegment(), lvs);
  EXPECT_DOUBLE_EQ(space.rotationSegment(), 0.01 * std::numbers::pi / 2);
  const Pose a{Vec3(0, 1, 2), Quat::Identity()};
  EXPECT_EQ(space.validSegmentCount(a, a), 1u);
  const Pose b{Vec3(0, 1, 2) + Vec3(1, 0, 0) * (10.5 * lvs), Quat::Identity()};
  EXPECT_EQ(space.validSegmentCount(a, b), 11u);
  // Rotation dominates: 0.5 rad on S^3 = 0.5 / (0.0157..) -> ceil = 32.
  const Pose c{a.p, Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))};
  EXPECT_EQ(space.validSegmentCount(a, c),
            static_cast<unsigned>(std::ceil(0.5 / (0.01 * std::numbers::pi / 2))));
}

TEST(Se3Space, SatisfiesBounds) {
  const Se3Space space(kBounds);
  EXPECT_TRUE(space.satisfiesBounds(Pose{kBounds.min, Quat::Identity()}));
  EXPECT_TRUE(space.satisfiesBounds(Pose{kBounds.max, Quat::Identity()}));
  EXPECT_FALSE(space.satisfiesBounds(Pose{Vec3(5.001, 1, 2), Quat::Identity()}));
  EXPECT_FALSE(space.satisfiesBounds(Pose{Vec3(0, -0.001, 2), Quat::Identity()}));
  Quat not_unit(1, 1, 0, 0);
  EXPECT_FALSE(space.satisfiesBounds(Pose{Vec3(0, 1, 2), not_unit}));
}

TEST(Se3Space, UniformRotationsHaveIsotropicMoments) {
  // For uniformly random rotations R, E[R] = 0 and E[R_ij^2] = 1/3.
  Rng rng(17);
  constexpr int n = 20000;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero(), sum_sq = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Quat q = rng.rotation();
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
    const Eigen::Matrix3d r = q.toRotationMatrix();
    sum += r;
    sum_sq += r.cwiseProduct(r);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(sum(i, j) / n, 0.0, 0.02);
      EXPECT_NEAR(sum_sq(i, j) / n, 1.0 / 3.0, 0.02);
    }
}

}  // namespace
}  // namespace voxprm
