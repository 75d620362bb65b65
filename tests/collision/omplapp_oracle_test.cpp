// FCL against the brute-force triangle oracle on real problem geometry (Easy, cubicles): the
// meshes as loaded, the robot re-centred, random poses in the bounds.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "triangle_oracle.h"
#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

class RealMeshOracle : public testing::TestWithParam<std::string> {};

TEST_P(RealMeshOracle, FclAgreesWithBruteForce) {
  const Problem pb =
      loadProblem(std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp" / (GetParam() + ".cfg"));
  const Se3Space space(pb.bounds);
  const MeshChecker checker(pb.robot, pb.world, space);
  const test::CulledWorld world(pb.world);
  // Cases whose answer flips under a nudge of 1e-6 of the bounds' diagonal are near-touching.
  const double eps = 1e-6 * pb.bounds.extent().norm();
  Rng rng(99);
  int compared = 0, contacts = 0, skipped = 0;
  for (int k = 0; k < 1500; ++k) {
    const Pose x{rng.inBox(pb.bounds), rng.rotation()};
    const bool oracle = world.contact(pb.robot, x);
    bool stable = true;
    for (int axis = 0; axis < 3 && stable; ++axis)
      for (double s : {-eps, eps}) {
        Pose y = x;
        y.p[axis] += s;
        if (world.contact(pb.robot, y) != oracle) stable = false;
      }
    if (!stable) {
      ++skipped;
      continue;
    }
    ++compared;
    contacts += oracle;
    ASSERT_EQ(checker.inContact(x), oracle) << "pose " << k;
  }
  EXPECT_GT(contacts, compared / 5);
  EXPECT_LT(contacts, compared * 4 / 5);
  EXPECT_LT(skipped, 15);
}

INSTANTIATE_TEST_SUITE_P(OmplApp, RealMeshOracle, testing::Values("Easy", "cubicles"),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace voxprm
