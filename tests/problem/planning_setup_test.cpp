#include "voxprm/problem/planning_setup.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "../support/input_error.h"
#include "voxprm/collision/certified_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/collision/path_check.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/planning/planner.h"

namespace voxprm {
namespace {

const std::filesystem::path kEasy = VOXPRM_DATA_DIR "/omplapp/Easy.cfg";

using testing::messageOf;

// A unit robot cube and a wall slab x in [4, 6] inside the box [0, 10]^3, built in code.
Problem wallProblem() {
  Problem pb;
  pb.name = "wall";
  pb.robot = makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  pb.world = makeBox(Vec3(4, 0, 0), Vec3(6, 10, 10));
  pb.bounds = Aabb{Vec3::Zero(), Vec3::Constant(10)};
  pb.volume_cfg = pb.bounds;
  pb.start.p = Vec3(2, 5, 5);
  pb.goal.p = Vec3(8, 5, 5);
  return pb;
}

TEST(PlanningSetup, VoxelSamplerCertifiesThePlannersCheckerAndSolvesEasy) {
  const Problem pb = loadProblem(kEasy);
  PlanningSetup setup(pb, {.sampler = "voxel", .threads = 2, .resolution = 32, .relaxation = 4});
  ASSERT_NE(setup.sampler().certifier, nullptr);
  // The planner's checker is a CertifiedChecker with the sampler's certificate over the FCL
  // checker of set-up, which has none.
  const auto* certified = dynamic_cast<const CertifiedChecker*>(&setup.checker());
  ASSERT_NE(certified, nullptr);
  EXPECT_EQ(&certified->certifier(), setup.sampler().certifier.get());
  EXPECT_EQ(&certified->base(), &setup.meshChecker());
  // Its counters include the start and goal checks made on the FCL checker.
  EXPECT_EQ(setup.meshChecker().counters().state_checks, 2u);
  EXPECT_EQ(setup.checker().counters(), setup.meshChecker().counters());
  const VoxelField& map = setup.sampler().certifier->map();
  EXPECT_EQ(map.grid().dims().maxCoeff(), 32);  // cells along the bounds' longest axis
  EXPECT_EQ(map.relaxation(), 4);
  EXPECT_EQ(setup.sampler().medial_voxels, map.medialVoxels().size());
  EXPECT_GT(setup.preprocessSeconds(), 0.0);

  const PlanningContext ctx = setup.planningContext();
  EXPECT_EQ(ctx.checker, &setup.checker());
  EXPECT_EQ(ctx.start.p, pb.start.p);
  EXPECT_EQ(ctx.goal.p, pb.goal.p);
  EXPECT_EQ(ctx.preprocess_s, setup.preprocessSeconds());
  PlannerConfig config;
  config.seed = 5;
  const PlanResult r = makePlanner("prm", ctx, config)->solve(Deadline(60.0));
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.path.front().p, pb.start.p);
  EXPECT_EQ(r.path.back().p, pb.goal.p);
  // FCL alone, at OMPL's resolution: the certificate did not let an invalid path through.
  const MeshChecker plain(pb.robot, pb.world, Se3Space(pb.bounds));
  EXPECT_TRUE(isPathValid(plain, r.path));
}

TEST(PlanningSetup, UniformSamplerHasNoVoxelMap) {
  const Problem pb = wallProblem();
  PlanningSetup setup(pb, {.sampler = "uniform"});
  EXPECT_EQ(setup.sampler().certifier, nullptr);
  EXPECT_EQ(&setup.checker(), &setup.meshChecker());  // nothing to certify with
  EXPECT_EQ(setup.sampler().medial_voxels, 0u);
  EXPECT_TRUE(setup.planningContext().sampler != nullptr);
}

TEST(PlanningSetup, ExactMessages) {
  Problem pb = wallProblem();
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {.threads = 0}); }),
            messageOf([] { requireThreadCount("threads", 0); }));
  const auto too_many = static_cast<unsigned>(maxThreads() + 1);
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {.threads = too_many}); }),
            messageOf([&] { requireThreadCount("threads", too_many); }));
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {.resolution = 1}); }),
            "resolution: must be in 2..2048, got 1");
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {.relaxation = 27}); }),
            "relaxation: must be in 0..26, got 27");
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {.sampler = "magic"}); }),
            "unknown sampler 'magic' (valid: " + joinNames(samplerNames()) + ")");

  pb.goal.p = Vec3(4, 5, 5);  // the robot cube straddles the wall's face
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {}); }),
            "wall: goal pose (x, y, z = 4, 5, 5) is in contact with the world");
  pb.start.p = Vec3(11, 5, 5);  // the start is checked first
  EXPECT_EQ(messageOf([&] { PlanningSetup s(pb, {}); }),
            "wall: start pose (x, y, z = 11, 5, 5) is outside the position bounds");

  Problem easy = loadProblem(kEasy);
  easy.start.p = easy.bounds.max + Vec3::Ones();
  EXPECT_EQ(messageOf([&] { PlanningSetup s(easy, {}); }),
            kEasy.string() +
                ": start pose (x, y, z = 458.96, 322.25, -71.8551) is outside the position bounds");
}

TEST(PlanningSetup, DefaultTimeLimitIsTheCfgsElseSixtySeconds) {
  EXPECT_EQ(defaultTimeLimitSeconds(loadProblem(kEasy)), 20.0);  // [benchmark] time_limit=20.0
  EXPECT_EQ(defaultTimeLimitSeconds(wallProblem()), 60.0);
}

}  // namespace
}  // namespace voxprm
