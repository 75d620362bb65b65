#include "voxprm/sensor/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../support/input_error.h"
#include "sensor_files.h"

namespace voxprm {
namespace {

using testing::messageOf;
using testing::sensorScratch;

void expectSameBits(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double va[8] = {a[i].time,       a[i].pose.p.x(), a[i].pose.p.y(), a[i].pose.p.z(),
                          a[i].pose.q.x(), a[i].pose.q.y(), a[i].pose.q.z(), a[i].pose.q.w()};
    const double vb[8] = {b[i].time,       b[i].pose.p.x(), b[i].pose.p.y(), b[i].pose.p.z(),
                          b[i].pose.q.x(), b[i].pose.q.y(), b[i].pose.q.z(), b[i].pose.q.w()};
    EXPECT_EQ(std::memcmp(va, vb, sizeof va), 0) << "pose " << i;
  }
}

TEST(Trajectory, ReadsTumWithCommentsBlankLinesAndTabs) {
  const std::string text =
      "# ground truth trajectory\n"
      "# timestamp tx ty tz qx qy qz qw\n"
      "1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248\n"
      "\n"
      "  1305031102.2\t-1 2.5 3  0 0 0 1   # identity\r\n"
      "1305031102.3 0 0 0 0 0 0 2\n";
  const auto t = parseTrajectory(text, "gt.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].time, 1305031102.175304);
  EXPECT_EQ(t[0].pose.p, Vec3(1.3405, 0.6266, 1.6575));
  EXPECT_NEAR(t[0].pose.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(t[0].pose.q.x(), 0.6574, 1e-4);  // the file's is of unit length to 4 digits
  EXPECT_NEAR(t[0].pose.q.w(), -0.3248, 1e-4);
  EXPECT_EQ(t[1].pose.p, Vec3(-1, 2.5, 3));
  EXPECT_EQ(t[1].pose.q.coeffs(), Quat::Identity().coeffs());  // kept as written
  EXPECT_EQ(t[2].pose.q.coeffs(), Quat::Identity().coeffs());  // (0 0 0 2) normalised
}

TEST(Trajectory, TinyAndHugeQuaternionsNormaliseWithoutUnderOrOverflow) {
  const auto t = parseTrajectory("0 0 0 0 1e-300 0 0 1e-300\n1 0 0 0 0 3e300 0 4e300\n", "q.txt");
  EXPECT_NEAR(t[0].pose.q.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(t[0].pose.q.w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(t[1].pose.q.y(), 0.6, 1e-15);
  EXPECT_NEAR(t[1].pose.q.w(), 0.8, 1e-15);
}

TEST(Trajectory, WriteThenReadGivesTheSamePosesBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::vector<StampedPose> poses;
  double time = 1.7e9;
  for (int i = 0; i < 500; ++i) {
    time += std::abs(u(rng)) * 1e-3 + 1e-6;
    Quat q(u(rng), u(rng), u(rng), u(rng));
    q.normalize();
    poses.push_back(StampedPose{time, Pose{Vec3(u(rng), u(rng), u(rng)), q}});
  }
  // What the reader returns reads back unchanged: every quaternion it returns is of unit
  // length to rounding, which the reader keeps as written.
  const auto once = parseTrajectory(formatTrajectory(poses), "a.txt");
  expectSameBits(poses, once);
  const auto file = sensorScratch() / "traj.txt";
  writeTrajectory(file, once);
  expectSameBits(once, readTrajectory(file));
  EXPECT_EQ(formatTrajectory({poses[0]}).substr(0, 33), "# timestamp tx ty tz qx qy qz qw\n");
}

struct BadTrajectory {
  const char* case_name;
  std::string text;
  const char* message;
};

void PrintTo(const BadTrajectory& c, std::ostream* os) { *os << c.case_name; }

class BadTrajectoryTest : public ::testing::TestWithParam<BadTrajectory> {};

TEST_P(BadTrajectoryTest, OneMessageNamingFileLineAndValue) {
  EXPECT_EQ(messageOf([&] { (void)parseTrajectory(GetParam().text, "traj.txt"); }),
            GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadTrajectoryTest,
    ::testing::Values(
        BadTrajectory{"WrongColumnCount", "# t x y z qx qy qz qw\n0 1 2 3 0 0 0 1\n1 1 2 3 0 0 1\n",
                      "traj.txt:3: expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got 7: "
                      "'1 1 2 3 0 0 1'"},
        BadTrajectory{"TooManyColumns", "0 1 2 3 0 0 0 1 9\n",
                      "traj.txt:1: expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got 9: "
                      "'0 1 2 3 0 0 0 1 9'"},
        BadTrajectory{"NonNumeric", "0 1 2 3 0 0 0 1\n1 1 2,5 3 0 0 0 1\n",
                      "traj.txt:2: non-numeric value '2,5'"},
        BadTrajectory{"NonFinite", "0 1 2 3 0 0 0 1\n1 1 2 inf 0 0 0 1\n",
                      "traj.txt:2: non-finite value 'inf'"},
        BadTrajectory{"NaN", "0 nan 2 3 0 0 0 1\n", "traj.txt:1: non-finite value 'nan'"},
        BadTrajectory{"ZeroQuaternion", "0 1 2 3 0 0 0 1\n\n1 1 2 3 0 -0 0.0 0\n",
                      "traj.txt:3: zero quaternion (qx qy qz qw = 0 -0 0.0 0)"},
        BadTrajectory{"SameTimestamp", "5 1 2 3 0 0 0 1\n5.0 1 2 3 0 0 0 1\n",
                      "traj.txt:2: timestamp 5.0 is not after the previous one, 5 (line 1)"},
        BadTrajectory{"DecreasingTimestamp", "5 1 2 3 0 0 0 1\n# gap\n4.5 1 2 3 0 0 0 1\n",
                      "traj.txt:3: timestamp 4.5 is not after the previous one, 5 (line 1)"},
        BadTrajectory{"NoPoses", "# nothing here\n\n", "trajectory file 'traj.txt' has no poses"},
        BadTrajectory{"Binary", std::string("0 1 2 3\0 0 0 1\n", 15),
                      "traj.txt: not a text trajectory file (binary data at byte 7)"}),
    [](const auto& info) { return std::string(info.param.case_name); });

TEST(Trajectory, MissingFile) {
  const auto file = sensorScratch() / "none.txt";
  EXPECT_EQ(messageOf([&] { (void)readTrajectory(file); }),
            "cannot read trajectory file '" + file.string() + "': no such file");
}

}  // namespace
}  // namespace voxprm
