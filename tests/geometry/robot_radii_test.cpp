#include "voxprm/geometry/robot_radii.h"

#include <gtest/gtest.h>

#include <cmath>

#include "voxprm/core/rng.h"
#include "voxprm/geometry/mesh_io.h"

namespace voxprm {
namespace {

TEST(RobotRadii, BoxAboutItsCentre) {
  const RobotRadii r = robotRadii(makeBox(Vec3(-1, -2, -3), Vec3(1, 2, 3)));
  EXPECT_TRUE(r.reference_inside);
  EXPECT_DOUBLE_EQ(r.circumscribed, std::sqrt(1 + 4 + 9));
  EXPECT_DOUBLE_EQ(r.inscribed, 1.0);
}

TEST(RobotRadii, ReferenceOutsideGivesZeroInscribed) {
  const RobotRadii r = robotRadii(makeBox(Vec3(1, 1, 1), Vec3(2, 2, 2)));
  EXPECT_FALSE(r.reference_inside);
  EXPECT_EQ(r.inscribed, 0.0);
  EXPECT_DOUBLE_EQ(r.circumscribed, std::sqrt(12.0));
}

TEST(RobotRadii, WindingNumberOfABox) {
  const TriangleMesh box = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_NEAR(windingNumber(box, Vec3(0.5, 0.5, 0.5)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(box, Vec3(0.9, 0.1, 0.2)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumber(box, Vec3(1.5, 0.5, 0.5)), 0.0, 1e-9);
  EXPECT_NEAR(windingNumber(box, Vec3(-3, 7, 2)), 0.0, 1e-9);
}

// Oracle: the closest point on a triangle, found by dense sampling of its barycentric domain,
// is never closer than the exact distance and approaches it.
TEST(RobotRadii, PointTriangleDistanceAgainstSampling) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(rng.normal(), rng.normal(), rng.normal()),
        b(rng.normal(), rng.normal(), rng.normal()), c(rng.normal(), rng.normal(), rng.normal());
    const Vec3 p(2 * rng.normal(), 2 * rng.normal(), 2 * rng.normal());
    const double exact = pointTriangleDistance(p, a, b, c);
    double best = 1e300;
    constexpr int kSteps = 200;
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; i + j <= kSteps; ++j) {
        const double u = double(i) / kSteps, v = double(j) / kSteps;
        best = std::min(best, (p - (a + u * (b - a) + v * (c - a))).norm());
      }
    ASSERT_LE(exact, best + 1e-12);
    ASSERT_NEAR(exact, best, 0.02 * ((b - a).norm() + (c - a).norm()));
  }
}

TEST(RobotRadii, CircumscribedBoundsEveryVertexOfABundledRobot) {
  LoadedMesh m = loadMesh(VOXPRM_DATA_DIR "/omplapp/Easy_robot.dae");
  const TriangleMesh robot = m.mesh.translated(-m.vertex_mean);
  const RobotRadii r = robotRadii(robot);
  double far = 0;
  for (const auto& v : robot.vertices) far = std::max(far, v.norm());
  EXPECT_DOUBLE_EQ(r.circumscribed, far);
  EXPECT_LE(r.inscribed, r.circumscribed);
}

}  // namespace
}  // namespace voxprm
