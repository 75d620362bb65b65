#include "voxprm/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synthetic_scene.h"
#include "voxprm/core/error.h"
#include "voxprm/core/se3.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

Pose at(double x, double y, double z, double angle_z = 0.0) {
  return {Vec3(x, y, z), Quat(Eigen::AngleAxisd(angle_z, Vec3::UnitZ()))};
}

TEST(PathParameters, ProportionalToOmplSe3Distance) {
  // Steps: translation 1; translation 3; rotation by 1 rad about z (OMPL distance 0.5).
  const std::vector<Pose> path{at(0, 0, 0), at(1, 0, 0), at(1, 3, 0), at(1, 3, 0, 1.0)};
  const std::vector<double> u = pathParameters(path);
  ASSERT_EQ(u.size(), 4u);
  EXPECT_DOUBLE_EQ(u[0], 0.0);
  EXPECT_NEAR(u[1], 1.0 / 4.5, 1e-12);
  EXPECT_NEAR(u[2], 4.0 / 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(u[3], 1.0);
}

TEST(PathParameters, DegenerateCases) {
  EXPECT_TRUE(pathParameters({}).empty());
  EXPECT_EQ(pathParameters({at(1, 2, 3)}), std::vector<double>{0.0});
  // Zero length: evenly spaced.
  EXPECT_EQ(pathParameters({at(1, 2, 3), at(1, 2, 3), at(1, 2, 3)}),
            (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(PoseAlongPath, InterpolatesInsideTheRightSegment) {
  const std::vector<Pose> path{at(0, 0, 0), at(1, 0, 0), at(1, 4, 0, 0.8)};
  const std::vector<double> u = pathParameters(path);  // lengths 1 and 4 + 0.4
  const Pose mid = poseAlongPath(path, u, u[1] + 0.5 * (1 - u[1]));
  EXPECT_TRUE(mid.p.isApprox(Vec3(1, 2, 0), 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(mid.q).angle(), 0.4, 1e-9);
  EXPECT_TRUE(poseAlongPath(path, u, u[1]).p.isApprox(path[1].p));
  EXPECT_TRUE(poseAlongPath(path, u, -3).p.isApprox(path[0].p));
  EXPECT_TRUE(poseAlongPath(path, u, 7).p.isApprox(path[2].p));
  EXPECT_TRUE(poseAlongPath(path, u, 0.1).p.isApprox(Vec3(0.1 * 5.4, 0, 0), 1e-12));
}

TEST(PosesAlongPath, EquallySpacedEndpointsIncluded) {
  const std::vector<Pose> path{at(0, 0, 0), at(2, 0, 0), at(2, 6, 0)};  // length 8
  const std::vector<Pose> poses = posesAlongPath(path, 5);
  ASSERT_EQ(poses.size(), 5u);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // Arc length 2i along the polyline.
    const double s = 2.0 * static_cast<double>(i);
    const Vec3 expect = s <= 2 ? Vec3(s, 0, 0) : Vec3(2, s - 2, 0);
    EXPECT_TRUE(poses[i].p.isApprox(expect, 1e-12)) << i << ": " << poses[i].p.transpose();
  }
  EXPECT_EQ(posesAlongPath(path, 1).size(), 1u);
  EXPECT_TRUE(posesAlongPath(path, 1)[0].p.isApprox(path[0].p));
  EXPECT_TRUE(posesAlongPath(path, 0).empty());
  EXPECT_TRUE(posesAlongPath({}, 4).empty());
}

TEST(Colors, ViridisEndsAndClamping) {
  EXPECT_EQ(viridis(0.0), (Rgb8{68, 1, 84}));
  EXPECT_EQ(viridis(1.0), (Rgb8{253, 231, 37}));
  EXPECT_EQ(viridis(0.5), (Rgb8{33, 145, 140}));
  EXPECT_EQ(viridis(-1.0), viridis(0.0));
  EXPECT_EQ(viridis(5.0), viridis(1.0));
  EXPECT_EQ(viridis(std::nan("")), viridis(0.0));
  // Halfway between two stops.
  EXPECT_EQ(viridis(1.0 / 16), (Rgb8{70, 23, 103}));
}

TEST(Colors, CategoricalRepeatsAfterTen) {
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(categoricalColor(i), categoricalColor(j));
  EXPECT_EQ(categoricalColor(13), categoricalColor(3));
}

TEST(Colors, PointColorPrecedence) {
  PointSet p;
  p.positions = {Vec3::Zero(), Vec3::Ones(), Vec3::Constant(2)};
  p.color = {1, 2, 3};
  EXPECT_EQ(pointColors(p), std::vector<Rgb8>(3, Rgb8{1, 2, 3}));
  p.scalars = {5.0, 7.0, 6.0};  // min 5 -> 0, max 7 -> 1
  EXPECT_EQ(pointColors(p), (std::vector<Rgb8>{viridis(0), viridis(1), viridis(0.5)}));
  p.colors = {{9, 9, 9}, {8, 8, 8}, {7, 7, 7}};
  EXPECT_EQ(pointColors(p), p.colors);
  LineSet l;
  l.segments.resize(2);
  l.color = {4, 5, 6};
  EXPECT_EQ(segmentColors(l), std::vector<Rgb8>(2, Rgb8{4, 5, 6}));
  l.colors = {{1, 1, 1}, {2, 2, 2}};
  EXPECT_EQ(segmentColors(l), l.colors);
}

TEST(CheckScene, AcceptsTheSyntheticScene) { EXPECT_NO_THROW(checkScene(test::syntheticScene())); }

TEST(CheckScene, RejectsBrokenScenes) {
  auto broken = [](auto&& mutate) {
    Scene s = test::syntheticScene();
    mutate(s);
    EXPECT_THROW(checkScene(s), InternalError);
  };
  broken([](Scene& s) { s.world.triangles[0][1] = 9999; });
  broken([](Scene& s) { s.robot.vertices[0].x() = std::nan(""); });
  broken([](Scene& s) { s.path[1].q.coeffs() *= 2.0; });
  broken([](Scene& s) { s.goal->p.y() = std::numeric_limits<double>::infinity(); });
  broken([](Scene& s) { s.point_sets[0].scalars.pop_back(); });
  broken([](Scene& s) { s.point_sets[1].colors.push_back({}); });
  broken([](Scene& s) { s.point_sets[0].point_size_px = 0; });
  broken([](Scene& s) { s.line_sets[0].colors.pop_back(); });
  broken([](Scene& s) { s.line_sets[0].name = "medial"; });
  broken([](Scene& s) { s.line_sets[0].segments[2][1].z() = std::nan(""); });
}

TEST(SceneFromProblem, TakesMeshesPosesAndTitle) {
  const Problem pb = loadProblem(VOXPRM_DATA_DIR "/omplapp/Easy.cfg");
  const std::vector<Pose> path = readPath(VOXPRM_DATA_DIR "/omplapp/Easy.path");
  const Scene s = sceneFromProblem(pb, path);
  EXPECT_EQ(s.title, "Easy");
  EXPECT_EQ(s.world.size(), 174u);  // 176 triangles in Easy_env.dae, 2 of zero area
  EXPECT_EQ(s.robot.size(), 56u);
  ASSERT_TRUE(s.start && s.goal);
  EXPECT_TRUE(s.start->p.isApprox(Vec3(270, 160, -200)));
  EXPECT_TRUE(s.goal->p.isApprox(Vec3(270, 160, -400)));
  EXPECT_EQ(s.path.size(), path.size());
  EXPECT_NO_THROW(checkScene(s));
}

}  // namespace
}  // namespace voxprm
