// The sphere tree bounds its mesh: every point of every triangle lies in its leaf's sphere and in
// every ancestor's (checked on points sampled over the triangles, against a brute-force walk),
// and leaves meet the asked radius where the mesh allows.
#include "voxprm/geometry/sphere_tree.h"

#include <gtest/gtest.h>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

/// Whether p lies in some leaf whose ancestors all contain p too (what certification relies on:
/// a clear sphere's whole subtree is skipped).
bool coveredBelow(const SphereTree& tree, std::int32_t node, const Vec3& p) {
  const SphereTree::Node& n = tree.nodes[node];
  if ((p - n.centre).norm() > n.radius * (1 + 1e-12) + 1e-12) return false;
  if (n.leaf()) return true;
  return coveredBelow(tree, n.left, p) || coveredBelow(tree, n.right, p);
}

void expectCovers(const TriangleMesh& mesh, double leaf_radius, int points_per_triangle) {
  const SphereTree tree = buildSphereTree(mesh, leaf_radius);
  ASSERT_FALSE(tree.empty());
  Rng rng(5);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto c = mesh.corners(t);
    for (const Vec3& v : c) ASSERT_TRUE(coveredBelow(tree, 0, v)) << "corner of triangle " << t;
    for (int k = 0; k < points_per_triangle; ++k) {
      double u = rng.uniform01(), w = rng.uniform01();
      if (u + w > 1) {  // fold the square onto the triangle
        u = 1 - u;
        w = 1 - w;
      }
      const Vec3 p = c[0] + u * (c[1] - c[0]) + w * (c[2] - c[0]);
      ASSERT_TRUE(coveredBelow(tree, 0, p)) << "point of triangle " << t << ": " << p.transpose();
    }
  }
  // Children are real nodes, and the tree is a tree (every node but the root has one parent).
  std::vector<int> parents(tree.nodes.size(), 0);
  for (const auto& n : tree.nodes) {
    ASSERT_EQ(n.left < 0, n.right < 0);
    if (n.leaf()) continue;
    ASSERT_LT(static_cast<std::size_t>(n.right), tree.nodes.size());
    ++parents[n.left];
    ++parents[n.right];
  }
  EXPECT_EQ(parents[0], 0);
  for (std::size_t i = 1; i < parents.size(); ++i) EXPECT_EQ(parents[i], 1) << "node " << i;
}

TEST(SphereTree, CoversABoxAndMeetsTheLeafRadius) {
  const TriangleMesh box = makeBox(Vec3(-2, -1, -0.5), Vec3(2, 1, 0.5));
  expectCovers(box, 0.4, 200);
  const SphereTree tree = buildSphereTree(box, 0.4);
  for (const auto& n : tree.nodes) {
    if (n.leaf()) {
      EXPECT_LE(n.radius, 0.4 + 1e-12);
    }
  }
  // The root holds the whole box: its radius is at least the half diagonal.
  EXPECT_GE(tree.nodes[0].radius, Vec3(2, 1, 0.5).norm() - 1e-12);
  EXPECT_GT(tree.leafCount(), 20u);  // 12 triangles of up to 4.5 m were halved
}

TEST(SphereTree, ALargeLeafRadiusGivesOneSphere) {
  const TriangleMesh box = makeBox(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const SphereTree tree = buildSphereTree(box, 10.0);
  ASSERT_EQ(tree.nodes.size(), 1u);
  EXPECT_NEAR(tree.nodes[0].radius, 0.5 * std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(tree.nodes[0].centre.isApprox(Vec3(0.5, 0.5, 0.5)));
}

TEST(SphereTree, CoversEveryBundledRobot) {
  for (const char* name : {"Easy", "cubicles", "bugtrap", "alpha-1.5", "Apartment"}) {
    SCOPED_TRACE(name);
    const Problem pb = loadProblem(std::string(VOXPRM_DATA_DIR "/omplapp/") + name + ".cfg");
    const double radius = 0.05 * pb.robot.bounds().extent().norm();
    expectCovers(pb.robot, radius, 3);
  }
}

TEST(SphereTree, EmptyMeshGivesAnEmptyTreeAndBadRadiiAreRefused) {
  EXPECT_TRUE(buildSphereTree(TriangleMesh{}, 1.0).empty());
  EXPECT_THROW((void)buildSphereTree(makeBox(Vec3::Zero(), Vec3::Ones()), 0.0), InternalError);
}

}  // namespace
}  // namespace voxprm
