#include "voxprm/problem/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <utility>

#include "../support/input_error.h"
#include "voxprm/core/error.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

using testing::messageOf;

// A valid cfg body whose meshes are the bundled Easy ones; tests break one line at a time.
std::string easyCfg() {
  return "[problem]\n"
         "robot = Easy_robot.dae\n"
         "world = Easy_env.dae\n"
         "start.x = 270.0\nstart.y = 160.0\nstart.z = -200.0\n"
         "start.theta = 0\nstart.axis.x = 1\nstart.axis.y = 0\nstart.axis.z = 0\n"
         "goal.x = 270.0\ngoal.y = 160.0\ngoal.z = -400.0\n"
         "goal.theta = 0\ngoal.axis.x = 1\ngoal.axis.y = 0\ngoal.axis.z = 0\n"
         "volume.min.x = 14.46\nvolume.min.y = -24.25\nvolume.min.z = -504.85\n"
         "volume.max.x = 457.96\nvolume.max.y = 321.25\nvolume.max.z = -72.85\n"
         "[benchmark]\ntime_limit=20.0\nrun_count=30\n";
}

std::string replaceLine(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

Problem fromText(const std::string& text) {
  return problemFromCfg(parseCfg(text, "t.cfg"), "t.cfg", kData);
}

TEST(Cfg, ParsesSectionsKeysAndLines) {
  const auto e = parseCfg("# comment\n[problem]\n name = x y \n\n[benchmark]\ntime_limit=5\n", "a");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].section, "problem");
  EXPECT_EQ(e[0].key, "name");
  EXPECT_EQ(e[0].value, "x y");
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[1].section, "benchmark");
  EXPECT_EQ(e[1].line, 6);
}

TEST(Cfg, EveryBundledProblemLoads) {
  for (const char* name : {"Easy", "Twistycool", "bugtrap", "cubicles", "alpha-1.5", "Apartment",
                           "alpha-1.1", "alpha-1.0"}) {
    SCOPED_TRACE(name);
    const Problem p = loadProblem(kData / (std::string(name) + ".cfg"));
    EXPECT_FALSE(p.robot.empty());
    EXPECT_FALSE(p.world.empty());
    EXPECT_TRUE(p.bounds.contains(p.start.p));
    EXPECT_TRUE(p.bounds.contains(p.goal.p));
    EXPECT_GT(p.time_limit_s, 0);
    EXPECT_GT(p.run_count, 0);
    EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
    // The robot is re-centred on its vertex mean: the mean of its vertices is (nearly) zero.
    Vec3 mean = Vec3::Zero();
    for (const auto& v : p.robot.vertices) mean += v;
    mean /= static_cast<double>(p.robot.vertices.size());
    EXPECT_LT(mean.norm(), 1e-3 * p.robot.bounds().extent().norm());
  }
}

TEST(Cfg, ReadsAlphaSamplerHintAndPlanners) {
  const Problem p = loadProblem(kData / "alpha-1.5.cfg");
  EXPECT_EQ(p.name, "alpha-1.5");
  EXPECT_EQ(p.sampler_hint, "obstacle_based");
  EXPECT_EQ(p.time_limit_s, 30.0);
  EXPECT_EQ(p.run_count, 30);
  EXPECT_GE(p.planners.size(), 4u);
}

// The alpha puzzle at 1.1 and 1.0: the same robot as at 1.5, OMPL.app's long time limits.
TEST(Cfg, ReadsTheTighterAlphaPuzzles) {
  const Problem a15 = loadProblem(kData / "alpha-1.5.cfg");
  for (const auto& [name, limit] :
       {std::pair{"alpha-1.1", 7200.0}, std::pair{"alpha-1.0", 36000.0}}) {
    SCOPED_TRACE(name);
    const Problem p = loadProblem(kData / (std::string(name) + ".cfg"));
    EXPECT_EQ(p.name, name);
    EXPECT_EQ(p.time_limit_s, limit);
    EXPECT_EQ(p.robot.size(), a15.robot.size());
    EXPECT_TRUE(p.bounds.min == a15.bounds.min);
    EXPECT_TRUE(p.bounds.max == a15.bounds.max);
    EXPECT_EQ(p.start.p.z(), a15.start.p.z());
  }
}

TEST(Cfg, AxisAngleMatchesOmpl) {
  // Apartment: theta = 3.12413936107 about (0, 0, -1).
  const Problem p = loadProblem(kData / "Apartment.cfg");
  const double h = 3.12413936107 / 2;
  EXPECT_NEAR(p.start.q.w(), std::cos(h), 1e-12);
  EXPECT_NEAR(p.start.q.z(), -std::sin(h), 1e-12);
  EXPECT_NEAR(p.start.q.x(), 0.0, 1e-15);
  // A non-unit axis is normalised.
  const Quat q = axisAngle(Vec3(0, 2, 0), std::numbers::pi / 2);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), std::sqrt(0.5), 1e-12);
}

TEST(Cfg, BoundsGrowToContainStartAndGoal) {
  const Problem p = fromText(replaceLine(easyCfg(), "goal.z = -400.0", "goal.z = -600.0"));
  EXPECT_EQ(p.volume_cfg.min.z(), -504.85);
  EXPECT_EQ(p.bounds.min.z(), -600.0);
}

TEST(Cfg, UnknownKeysAreReportedNotFatal) {
  const Problem p = fromText(easyCfg() + "[problem]\ncolour = red\n");
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_EQ(p.warnings[0], "t.cfg:28: unknown key 'colour' in [problem]");
}

// A key is its section and name, as boost's config parser sees it: the same name in two
// sections is two keys; [planner] keys are a list, one planner a line, and may repeat.
TEST(Cfg, RepeatsAreRefusedOnlyWithinASectionOtherThanPlanner) {
  const Problem p = fromText(easyCfg() + "[planner]\nprm=\nprm=\n[extra]\nstart.x = 1\n");
  EXPECT_EQ(p.planners, (std::vector<std::string>{"prm", "prm"}));
  EXPECT_EQ(p.start.p.x(), 270.0);
  EXPECT_EQ(
      messageOf([] { (void)parseCfg("[problem]\ncolour = red\n\ncolour = blue\n", "u.cfg"); }),
      "u.cfg:4: key 'colour' repeats line 2");
  // Keys before any section header are in the unnamed section.
  EXPECT_EQ(messageOf([] { (void)parseCfg("a = 1\na = 2\n", "v.cfg"); }),
            "v.cfg:2: key 'a' repeats line 1");
}

TEST(Cfg, PathsResolveRelativeToTheCfg) {
  const Problem p = loadProblem(kData / "Easy.cfg");
  EXPECT_EQ(p.robot_path, kData / "Easy_robot.dae");
  EXPECT_EQ(p.world_path, kData / "Easy_env.dae");
}

// The error catalogue: each message names the file, line, key and value.
struct BadCfg {
  const char* label;
  const char* from;
  const char* to;
  const char* message;
};

void PrintTo(const BadCfg& c, std::ostream* os) { *os << c.label; }

class BadCfgTest : public ::testing::TestWithParam<BadCfg> {};

TEST_P(BadCfgTest, ExactMessage) {
  const auto& c = GetParam();
  const std::string text = replaceLine(easyCfg(), c.from, c.to);
  EXPECT_EQ(messageOf([&] { (void)fromText(text); }), c.message);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadCfgTest,
    ::testing::Values(BadCfg{"NoEquals", "start.y = 160.0", "start.y 160.0",
                             "t.cfg:5: expected 'key = value', got 'start.y 160.0'"},
                      BadCfg{"MissingKey", "start.y = 160.0\n", "",
                             "t.cfg: missing required key 'start.y' in [problem]"},
                      BadCfg{"MissingRobot", "robot = Easy_robot.dae\n", "",
                             "t.cfg: missing required key 'robot' in [problem]"},
                      BadCfg{"NonNumeric", "start.y = 160.0", "start.y = abc",
                             "t.cfg:5: key 'start.y' has a non-numeric value 'abc'"},
                      BadCfg{"TrailingJunk", "start.y = 160.0", "start.y = 160.0m",
                             "t.cfg:5: key 'start.y' has a non-numeric value '160.0m'"},
                      BadCfg{"Empty", "start.y = 160.0",
                             "start.y =", "t.cfg:5: key 'start.y' has a non-numeric value ''"},
                      BadCfg{"NaN", "start.y = 160.0", "start.y = nan",
                             "t.cfg:5: key 'start.y' must be finite, not 'nan'"},
                      BadCfg{"Inf", "goal.x = 270.0", "goal.x = inf",
                             "t.cfg:11: key 'goal.x' must be finite, not 'inf'"},
                      BadCfg{"ZeroAxis", "start.axis.x = 1", "start.axis.x = 0",
                             "t.cfg:8: rotation axis 'start.axis' is zero"},
                      BadCfg{"VolumeInverted", "volume.max.y = 321.25", "volume.max.y = -30",
                             "t.cfg:22: volume.min.y = -24.25 is not below volume.max.y = -30"},
                      BadCfg{"VolumeFlat", "volume.max.y = 321.25", "volume.max.y = -24.25",
                             "t.cfg:22: volume.min.y = -24.25 is not below volume.max.y = -24.25"},
                      BadCfg{"TimeLimitZero", "time_limit=20.0", "time_limit=0",
                             "t.cfg:25: key 'time_limit' must be positive, not '0'"},
                      BadCfg{"RunCountFraction", "run_count=30", "run_count=2.5",
                             "t.cfg:26: key 'run_count' must be a positive integer, not '2.5'"},
                      BadCfg{"BadSection", "[benchmark]", "[benchmark",
                             "t.cfg:24: malformed section header '[benchmark'"},
                      BadCfg{"RepeatedKey", "goal.theta = 0\n", "goal.theta = 0\nstart.x = 271\n",
                             "t.cfg:15: key 'start.x' repeats line 4"},
                      BadCfg{"RepeatedKeyInASecondSection", "run_count=30\n",
                             "run_count=30\n[problem]\nrobot = other.dae\n",
                             "t.cfg:28: key 'robot' repeats line 2"},
                      BadCfg{"RepeatedTimeLimit", "run_count=30\n",
                             "time_limit = 5\nrun_count=30\n",
                             "t.cfg:26: key 'time_limit' repeats line 25"},
                      BadCfg{"MissingMesh", "robot = Easy_robot.dae", "robot = nope.dae",
                             "cannot read mesh file '" VOXPRM_DATA_DIR
                             "/omplapp/nope.dae': no such file"}),
    [](const auto& info) { return std::string(info.param.label); });

TEST(Cfg, FileErrors) {
  EXPECT_EQ(messageOf([] { (void)loadProblem("/nonexistent/x.cfg"); }),
            "cannot read problem file '/nonexistent/x.cfg': no such file");
  EXPECT_EQ(messageOf([] { (void)loadProblem(kData); }),
            "cannot read problem file '" + kData.string() + "': it is a directory");
  EXPECT_EQ(messageOf([] { (void)parseCfg(std::string("[problem]\n\0\x01", 13), "b.cfg"); }),
            "b.cfg: not a text cfg file (binary data at byte 10)");
}

TEST(PathFile, RoundTripsAtFullPrecision) {
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_problem_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "p.path";
  std::vector<Pose> path = {Pose{Vec3(1.0 / 3, -2, 1e-7), Quat(0.5, 0.5, -0.5, 0.5)},
                            Pose{Vec3(0.1, 0.2, 0.3), axisAngle(Vec3(1, 2, 3), 0.7)}};
  writePath(f, path);
  const auto back = readPath(f);
  ASSERT_EQ(back.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].p, path[i].p);
    EXPECT_NEAR((back[i].q.coeffs() - path[i].q.coeffs()).norm(), 0.0, 1e-15);
  }
  EXPECT_FALSE(std::filesystem::exists(f.string() + ".tmp"));
}

TEST(PathFile, ReadsOmplAppSolutions) {
  const auto p = readPath(kData / "Easy.path");
  EXPECT_GT(p.size(), 10u);
  EXPECT_EQ(p.front().p, Vec3(270.0, 160.0, -200.0));
}

TEST(PathFile, Errors) {
  const auto dir = std::filesystem::temp_directory_path() / "voxprm_problem_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "bad.path";
  std::ofstream(f) << "1 2 3 0 0 0 1\n1 2 3 0 0 1\n";
  EXPECT_EQ(messageOf([&] { (void)readPath(f); }),
            f.string() + ":2: expected 7 numbers 'x y z qx qy qz qw', got '1 2 3 0 0 1'");
  std::ofstream(f) << "1 2 x 0 0 0 1\n";
  EXPECT_EQ(messageOf([&] { (void)readPath(f); }), f.string() + ":1: bad number 'x'");
  std::ofstream(f) << "1 2 3 0 0 0 2\n";
  EXPECT_EQ(messageOf([&] { (void)readPath(f); }),
            f.string() + ":1: quaternion norm 2.000000 is not 1");
  std::ofstream(f) << "\n";
  EXPECT_EQ(messageOf([&] { (void)readPath(f); }), "path file '" + f.string() + "' has no states");
}

}  // namespace
}  // namespace voxprm
