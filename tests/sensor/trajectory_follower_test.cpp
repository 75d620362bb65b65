// scanPosesAlongPath: constant speed along straight and bent paths (spacing V / rate along the
// path, timestamps k / rate, the last scan at the path's end), slerp by arc length, turns in
// place, a bundled plan (every scan on the path's polyline at its arc length), input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/se3.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sensor/trajectory_follower.h"

namespace voxprm {
namespace {

Pose at(double x, double y, double z, const Quat& q = Quat::Identity()) {
  return Pose{Vec3(x, y, z), q};
}

/// Brute force: the position at arc length s along the polyline, walking it from the start.
Vec3 positionAt(const std::vector<Pose>& path, double s) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1].p - path[i].p).norm();
    if (s <= len && len > 0) return path[i].p + (s / len) * (path[i + 1].p - path[i].p);
    s -= len;
  }
  return path.back().p;
}

TEST(TrajectoryFollower, StraightPathAtConstantSpeed) {
  const std::vector<Pose> path{at(0, 0, 0), at(4, 0, 0), at(10, 0, 0)};
  const double v = 2.0, rate = 10.0;  // 0.2 units per scan
  const auto scans = scanPosesAlongPath(path, v, rate);
  ASSERT_EQ(scans.size(), 51u);  // s = 0, 0.2, ..., 10
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_NEAR(scans[k].first, k / rate, 1e-12);
    EXPECT_NEAR(scans[k].second.p.x(), v * k / rate, 1e-9);
    EXPECT_EQ(scans[k].second.p.y(), 0.0);
    if (k > 0) {
      EXPECT_NEAR((scans[k].second.p - scans[k - 1].second.p).norm(), v / rate, 1e-9);
    }
  }
  EXPECT_EQ(scans.front().second.p, path.front().p);
  EXPECT_EQ(scans.back().second.p, path.back().p);
}

TEST(TrajectoryFollower, EndsAtThePathsEndWhenTheLengthIsNotAWholeNumberOfSteps) {
  const std::vector<Pose> path{at(1, 2, 3), at(1, 2, 4.05)};
  const auto scans = scanPosesAlongPath(path, 1.0, 5.0);  // 0.2 per scan
  ASSERT_EQ(scans.size(), 7u);                            // 0, 0.2, ..., 1.0, then the end
  for (std::size_t k = 0; k + 1 < scans.size(); ++k)
    EXPECT_NEAR(scans[k].second.p.z(), 3 + 0.2 * k, 1e-12);
  EXPECT_NEAR(scans.back().first, 6 / 5.0, 1e-12);  // the first scan time after arriving
  EXPECT_EQ(scans.back().second.p, path.back().p);
  EXPECT_LE((scans[6].second.p - scans[5].second.p).norm(), 0.2);
}

TEST(TrajectoryFollower, BentPathKeepsArcLengthSpacing) {
  const std::vector<Pose> path{at(0, 0, 0), at(3, 0, 0), at(3, 4, 0), at(3, 4, -2.5)};
  const double v = 0.7, rate = 3.0;
  const auto scans = scanPosesAlongPath(path, v, rate);
  const double length = 3 + 4 + 2.5;
  ASSERT_EQ(scans.size(), static_cast<std::size_t>(std::ceil(length / (v / rate))) + 1);
  for (std::size_t k = 0; k + 1 < scans.size(); ++k)
    EXPECT_LT((scans[k].second.p - positionAt(path, v * k / rate)).norm(), 1e-12) << k;
  EXPECT_EQ(scans.back().second.p, path.back().p);
}

TEST(TrajectoryFollower, RotationIsSlerpedByTheSegmentsArcLength) {
  const Quat q0 = Quat::Identity();
  const Quat q1(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  const std::vector<Pose> path{at(0, 0, 0, q0), at(8, 0, 0, q1)};
  const auto scans = scanPosesAlongPath(path, 1.0, 1.0);  // s = 0, 1, ..., 8
  ASSERT_EQ(scans.size(), 9u);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const Quat& q = scans[k].second.q;
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    // The rotation angle grows linearly: pi/2 * s / L, about z.
    const Eigen::AngleAxisd aa(q);
    EXPECT_NEAR(aa.angle(), std::numbers::pi / 2 * k / 8.0, 1e-9) << k;
    if (k > 0) {
      EXPECT_NEAR(aa.axis().z(), 1.0, 1e-9);
    }
  }
}

TEST(TrajectoryFollower, TurnInPlaceTakesNoTime) {
  const Quat q0 = Quat::Identity();
  const Quat q1(Eigen::AngleAxisd(1.0, Vec3::UnitX()));
  const std::vector<Pose> path{at(0, 0, 0, q0), at(0, 0, 0, q1), at(2, 0, 0, q1)};
  const auto scans = scanPosesAlongPath(path, 1.0, 2.0);  // s = 0, 0.5, ..., 2
  ASSERT_EQ(scans.size(), 5u);
  EXPECT_TRUE(scans[0].second.q.isApprox(q0));  // the start pose at t = 0
  for (std::size_t k = 1; k < scans.size(); ++k) {
    EXPECT_NEAR(rotationDistance(scans[k].second.q, q1), 0.0, 1e-12) << k;
    EXPECT_NEAR(scans[k].second.p.x(), 0.5 * k, 1e-12);
  }
  // A path that never moves: one scan, its last pose.
  const auto still = scanPosesAlongPath({at(1, 1, 1, q0), at(1, 1, 1, q1)}, 1.0, 10.0);
  ASSERT_EQ(still.size(), 1u);
  EXPECT_EQ(still[0].first, 0.0);
  EXPECT_TRUE(still[0].second.q.isApprox(q1));
}

TEST(TrajectoryFollower, FollowsABundledPlanOnItsPolyline) {
  const auto path = readPath(std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp" / "Easy.path");
  ASSERT_GE(path.size(), 2u);
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].p - path[i - 1].p).norm();
  const double v = 15.0, rate = 10.0;
  const auto scans = scanPosesAlongPath(path, v, rate);
  ASSERT_EQ(scans.size(), static_cast<std::size_t>(std::ceil(length * rate / v)) + 1);
  for (std::size_t k = 0; k + 1 < scans.size(); ++k) {
    ASSERT_LT((scans[k].second.p - positionAt(path, v * k / rate)).norm(), 1e-9 * length) << k;
    ASSERT_NEAR(scans[k].second.q.norm(), 1.0, 1e-12);
  }
  EXPECT_EQ(scans.back().second.p, path.back().p);
  EXPECT_TRUE(scans.back().second.q.isApprox(path.back().q));
}

TEST(TrajectoryFollower, RefusesBadInput) {
  const std::vector<Pose> path{at(0, 0, 0), at(1, 0, 0)};
  EXPECT_THROW((void)scanPosesAlongPath({}, 1.0), InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, 0.0), InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, -1.0), InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, std::nan("")), InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, 1.0, 0.0), InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, 1.0, std::numeric_limits<double>::infinity()),
               InputError);
  EXPECT_THROW((void)scanPosesAlongPath(path, 1e-12, 1.0), InputError);  // 10^12 scans
}

}  // namespace
}  // namespace voxprm
