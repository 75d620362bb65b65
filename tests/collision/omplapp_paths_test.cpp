// OMPL.app's stored solutions must be collision-free under our checker at OMPL's default
// resolution, and start and goal valid: the end-to-end proof that problem loading (frames,
// re-centring) and collision semantics match OMPL.app's. A test of the test: the same paths
// checked in a wrong frame (robot not re-centred, or world without the Z-up rotation) must fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

struct PathReport {
  std::size_t invalid_states{0};
  std::size_t invalid_motions{0};
};

PathReport checkPath(const CollisionChecker& c, const std::vector<Pose>& path, double scale = 1) {
  PathReport r;
  for (const Pose& x : path) r.invalid_states += !c.isValid(x);
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    r.invalid_motions += !c.checkMotion(path[i], path[i + 1], scale);
  return r;
}

// The world as it would be read without assimp's Z-up -> Y-up root rotation (x,y,z)->(x,z,-y).
TriangleMesh withoutZUp(const TriangleMesh& world) {
  TriangleMesh w = world;
  for (Vec3& v : w.vertices) v = Vec3(v.x(), -v.z(), v.y());
  return w;
}

struct StoredCase {
  std::string name;
  // Without the Z-up rotation the world lands elsewhere; for Easy and Twistycool the robot then
  // simply meets nothing along the path, so only the other three must fail.
  bool fails_without_z_up;
};

class StoredPath : public testing::TestWithParam<StoredCase> {};

// One test per problem, so that each (large) problem is loaded once even when ctest runs every
// test in its own process.
TEST_P(StoredPath, IsValidInOmplAppFrameAndFailsInWrongFrames) {
  const std::string& name = GetParam().name;
  const Problem pb = loadProblem(kData / (name + ".cfg"));
  const std::vector<Pose> path = readPath(kData / (name + ".path"));
  ASSERT_GE(path.size(), 2u);
  const Se3Space space(pb.bounds);
  const MeshChecker c(pb.robot, pb.world, space);
  EXPECT_EQ(c.classify(pb.start), Validity::kValid);
  EXPECT_EQ(c.classify(pb.goal), Validity::kValid);
  const PathReport ok = checkPath(c, path);
  EXPECT_EQ(ok.invalid_states, 0u);
  EXPECT_EQ(ok.invalid_motions, 0u);
  EXPECT_EQ(c.counters().motion_checks, path.size() - 1);
  // Every motion was checked in full: more state checks than states.
  EXPECT_GT(c.counters().state_checks, 2 * path.size());
  // These solutions also survive the planner's 10x finer re-check.
  const PathReport fine = checkPath(c, path, 0.1);
  EXPECT_EQ(fine.invalid_motions, 0u);

  // Test of the test: the wrong frames make the same path collide.
  const MeshChecker uncentred(pb.robot.translated(pb.robot_reference), pb.world, space);
  const PathReport bad_centre = checkPath(uncentred, path);
  EXPECT_GT(bad_centre.invalid_states + bad_centre.invalid_motions, 0u) << "robot not re-centred";
  const MeshChecker no_z_up(pb.robot, withoutZUp(pb.world), space);
  const PathReport bad_z_up = checkPath(no_z_up, path);
  if (GetParam().fails_without_z_up) {
    EXPECT_GT(bad_z_up.invalid_states, path.size() / 5) << "world without the Z-up rotation";
  }
}

INSTANTIATE_TEST_SUITE_P(OmplApp, StoredPath,
                         testing::Values(StoredCase{"Easy", false}, StoredCase{"Twistycool", false},
                                         StoredCase{"cubicles", true},
                                         StoredCase{"alpha-1.5", true},
                                         StoredCase{"Apartment", true}),
                         [](const testing::TestParamInfo<StoredCase>& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == '-' || ch == '.') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace voxprm
