// `voxprm validate`: exit codes, the JSON report, and the first collision it locates (checked
// against the collision layer directly).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/problem/problem.h"

#include "cli_runner.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

using testing::CliRun;
using testing::scratchDir;

CliRun voxprm(const std::string& args) { return testing::runVoxprm(args); }
std::string q(const std::filesystem::path& p) { return testing::quoted(p); }
std::filesystem::path tempDir() { return scratchDir(); }

TEST(ValidateCli, StoredSolutionIsValid) {
  const CliRun r =
      voxprm("validate " + q(kData / "Easy.cfg") + " " + q(kData / "Easy.path") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["problem"], "Easy");
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["states"], 40);
  EXPECT_EQ(j["motions"], 39);
  EXPECT_EQ(j["invalid_states"], 0);
  EXPECT_EQ(j["invalid_motions"], 0);
  EXPECT_EQ(j["motion_checks"], 39);
  EXPECT_TRUE(j["first_collision"].is_null());
  EXPECT_EQ(j["resolution_scale"], 1.0);

  // 10x finer checks about 10x more states and still passes.
  const CliRun fine = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(kData / "Easy.path") +
                             " --json --resolution-scale 0.1");
  ASSERT_EQ(fine.status, 0) << fine.err;
  const auto jf = nlohmann::json::parse(fine.out);
  EXPECT_GT(jf["state_checks"].get<double>(), 5 * j["state_checks"].get<double>());
}

TEST(ValidateCli, LocatesTheFirstCollisionAlongAStraightMotion) {
  // Easy's start to its goal in a straight line runs into the wall between them.
  const Problem pb = loadProblem(kData / "Easy.cfg");
  const auto file = tempDir() / "straight.path";
  writePath(file, {pb.start, pb.goal});
  const CliRun r = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(file) + " --json");
  ASSERT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["invalid_states"], 0);
  EXPECT_EQ(j["invalid_motions"], 1);
  const auto& f = j["first_collision"];
  ASSERT_TRUE(f.is_object());
  EXPECT_EQ(f["segment"], 0);
  EXPECT_EQ(f["reason"], "in_contact");
  EXPECT_TRUE(f["state"].is_null());
  const double t = f["t"];
  ASSERT_GT(t, 0.0);
  ASSERT_LT(t, 1.0);

  // The reported pose is the state at t, in contact, and every sample before it is valid.
  const Se3Space space(pb.bounds);
  const MeshChecker c(pb.robot, pb.world, space);
  const Pose x = space.interpolate(pb.start, pb.goal, t);
  const auto& p = f["pose"];
  ASSERT_EQ(p.size(), 7u);
  EXPECT_NEAR(p[2].get<double>(), x.p.z(), 1e-9);
  EXPECT_EQ(c.classify(x), Validity::kInContact);
  const unsigned n = c.segmentCount(pb.start, pb.goal);
  const auto k = static_cast<unsigned>(std::lround(t * n));
  for (unsigned i = 1; i < k; ++i)
    EXPECT_TRUE(c.isValid(space.interpolate(pb.start, pb.goal, double(i) / n))) << i;

  // Text output names the segment and the reason.
  const CliRun text = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(file));
  EXPECT_EQ(text.status, 1);
  EXPECT_NE(text.out.find("first collision: segment 0 (states 0 -> 1) at t = "), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(": in contact at pose "), std::string::npos);
}

TEST(ValidateCli, OutOfBoundsStateIsReportedAsSuch) {
  const Problem pb = loadProblem(kData / "Easy.cfg");
  Pose outside = pb.start;
  outside.p.x() = pb.bounds.max.x() + 1.0;
  const auto file = tempDir() / "outside.path";
  writePath(file, {pb.start, pb.start, outside});
  const CliRun r = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(file) + " --json");
  ASSERT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["invalid_states"], 1);
  const auto& f = j["first_collision"];
  EXPECT_EQ(f["reason"], "out_of_bounds");
  EXPECT_EQ(f["state"], 2);
  EXPECT_EQ(f["segment"], 1);
  EXPECT_EQ(f["t"], 1.0);
}

TEST(ValidateCli, BadInputExitsTwoWithOneLine) {
  const CliRun missing = voxprm("validate " + q(kData / "nope.cfg") + " " + q(kData / "Easy.path"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "voxprm: error: cannot read problem file '" +
                             (kData / "nope.cfg").string() + "': no such file\n");
  const CliRun scale = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(kData / "Easy.path") +
                              " --resolution-scale -1");
  EXPECT_EQ(scale.status, 2);
  EXPECT_EQ(scale.err, "voxprm: error: --resolution-scale: must be in (0, 1e6], got -1\n");
  const auto bad = tempDir() / "bad.path";
  std::ofstream(bad) << "1 2 3 0 0 0\n";
  const CliRun path = voxprm("validate " + q(kData / "Easy.cfg") + " " + q(bad));
  EXPECT_EQ(path.status, 2);
  EXPECT_NE(path.err.find(bad.string() + ":1: expected 7 numbers"), std::string::npos) << path.err;
}

}  // namespace
}  // namespace voxprm
