#include "voxprm/geometry/robot_radii.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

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

TEST(PrincipalAxes, OfARotatedBoxAreItsEdgesThinnestFirst) {
  // A 1 x 4 x 2 box (extents along x, y, z), rotated and shifted: the axes are the rotated
  // edges ordered z... by extent (x, z, y), up to sign, and the extents are exact.
  const Quat q = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Pose X{Vec3(0.3, -0.2, 0.1), q};
  const TriangleMesh box = makeBox(Vec3(-0.5, -2, -1), Vec3(0.5, 2, 1)).transformed(X);
  const PrincipalAxes a = principalAxes(box);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  EXPECT_NEAR(std::abs(a.axes.col(0).dot(R.col(0))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(a.axes.col(1).dot(R.col(2))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(a.axes.col(2).dot(R.col(1))), 1.0, 1e-9);
  EXPECT_NEAR(a.extents[0], 1.0, 1e-9);
  EXPECT_NEAR(a.extents[1], 2.0, 1e-9);
  EXPECT_NEAR(a.extents[2], 4.0, 1e-9);
  EXPECT_NEAR(a.axes.determinant(), 1.0, 1e-12);
  EXPECT_LT((a.centroid - X.p).norm(), 1e-12);
  // The same surface with one face's triangles split 4^3 times (many more vertices on one
  // side) has the same axes: the moments are surface integrals, not vertex averages.
  TriangleMesh dense;
  dense.vertices = box.vertices;
  std::vector<std::array<std::uint32_t, 3>> split{box.triangles[0], box.triangles[1]};
  for (int round = 0; round < 3; ++round) {
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& f : split) {
      const auto mid = [&](std::uint32_t i, std::uint32_t j) {
        dense.vertices.push_back(0.5 * (dense.vertices[i] + dense.vertices[j]));
        return static_cast<std::uint32_t>(dense.vertices.size() - 1);
      };
      const std::uint32_t a = mid(f[0], f[1]), b = mid(f[1], f[2]), c = mid(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({a, f[1], b});
      next.push_back({c, b, f[2]});
      next.push_back({a, b, c});
    }
    split = std::move(next);
  }
  dense.triangles = split;
  dense.triangles.insert(dense.triangles.end(), box.triangles.begin() + 2, box.triangles.end());
  ASSERT_GT(dense.vertices.size(), 10 * box.vertices.size());
  const PrincipalAxes b = principalAxes(dense);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(a.axes.col(k).dot(b.axes.col(k))), 1.0, 1e-6);
  EXPECT_EQ(principalAxes(TriangleMesh{}).extents, Vec3::Zero());
}

TEST(RobotRadii, ReferenceOutsideGivesZeroInscribed) {
  const RobotRadii r = robotRadii(makeBox(Vec3(1, 1, 1), Vec3(2, 2, 2)));
  EXPECT_FALSE(r.reference_inside);
  EXPECT_EQ(r.inscribed, 0.0);
  EXPECT_DOUBLE_EQ(r.circumscribed, std::sqrt(12.0));
}

TEST(RobotRadii, DoubleSidedMeshesAreSolidToo) {
  // Every face also given reversed (SketchUp's COLLADA export): the winding number is 0, yet the
  // reference point is inside the box, 0.5 from its nearest face.
  const TriangleMesh box = makeBox(Vec3(-0.5, -1, -2), Vec3(1.5, 1, 2));
  TriangleMesh twice = box;
  TriangleMesh reversed = box;
  for (auto& f : reversed.triangles) std::swap(f[1], f[2]);
  twice.append(reversed);
  EXPECT_NEAR(windingNumber(twice, Vec3::Zero()), 0.0, 1e-9);
  const RobotRadii r = robotRadii(twice);
  EXPECT_TRUE(r.reference_inside);
  EXPECT_NEAR(r.inscribed, 0.5, 1e-12);
  // Outside stays outside.
  const RobotRadii out = robotRadii(twice.translated(Vec3(3, 0, 0)));
  EXPECT_FALSE(out.reference_inside);
  EXPECT_EQ(out.inscribed, 0.0);
  // Parity means nothing on an open surface: a double-sided box without its last face (both
  // copies) is not solid, whichever way the rays go.
  TriangleMesh open = box;
  open.triangles.resize(open.triangles.size() - 2);
  TriangleMesh open_reversed = open;
  for (auto& f : open_reversed.triangles) std::swap(f[1], f[2]);
  open.append(open_reversed);
  EXPECT_FALSE(robotRadii(open).reference_inside);
}

TEST(RobotRadii, InsideTheBundledRodOfBugtrap) {
  // bugtrap's rod (radius 0.714) is exported double-sided; its reference point is on its axis.
  LoadedMesh m = loadMesh(VOXPRM_DATA_DIR "/omplapp/bugtrap_robot.dae");
  const RobotRadii r = robotRadii(m.mesh.translated(-m.vertex_mean));
  EXPECT_TRUE(r.reference_inside);
  EXPECT_GT(r.inscribed, 0.65);
  EXPECT_LT(r.inscribed, 0.715);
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

// The mean of |x|^2 over a face x = 1 of [-1, 1]^3 is 1 + 1/3 + 1/3.
TEST(SurfaceRmsRadius, OfABoxAboutItsCentre) {
  EXPECT_NEAR(surfaceRmsRadius(makeBox(Vec3(-1, -1, -1), Vec3(1, 1, 1))), std::sqrt(5.0 / 3.0),
              1e-12);
  EXPECT_EQ(surfaceRmsRadius(TriangleMesh{}), 0.0);
}

// Against points drawn uniformly on the surface (a triangle by area, then a point in it), on a
// bundled robot whose triangles differ in size by orders of magnitude; a copy of every triangle
// (a double-sided mesh) changes nothing.
TEST(SurfaceRmsRadius, IsTheRmsDistanceOfUniformSurfacePoints) {
  const LoadedMesh m = loadMesh(VOXPRM_DATA_DIR "/omplapp/bugtrap_robot.dae");
  const TriangleMesh& robot = m.mesh;
  std::vector<double> prefix;
  double area = 0;
  for (std::size_t t = 0; t < robot.size(); ++t) {
    const auto [a, b, c] = robot.corners(t);
    area += 0.5 * (b - a).cross(c - a).norm();
    prefix.push_back(area);
  }
  Rng rng(5);
  double sum = 0;
  constexpr int kPoints = 400000;
  for (int i = 0; i < kPoints; ++i) {
    const auto t =
        std::upper_bound(prefix.begin(), prefix.end(), rng.uniform01() * area) - prefix.begin();
    const auto [a, b, c] = robot.corners(std::min<std::size_t>(t, robot.size() - 1));
    double u = rng.uniform01(), v = rng.uniform01();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    sum += (a + u * (b - a) + v * (c - a)).squaredNorm();
  }
  const double rms = surfaceRmsRadius(robot);
  EXPECT_NEAR(rms, std::sqrt(sum / kPoints), 0.005 * rms);
  TriangleMesh twice = robot;
  twice.append(robot);
  EXPECT_NEAR(surfaceRmsRadius(twice), rms, 1e-9 * rms);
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
