// The queries file (`voxprm query --queries`): comments and blank lines are skipped and each
// query keeps its line number; quaternions are normalized within the tolerance; every bad file
// is refused with its exact one-line message.
#include "voxprm/problem/queries_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../support/input_error.h"
#include "voxprm/core/error.h"

namespace voxprm {
namespace {

using testing::messageOf;

std::filesystem::path scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("voxprm_queries_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

struct ScratchCleanup : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratch(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::filesystem::path fileWith(const std::string& text) {
  const auto f = scratch() / "q.txt";
  std::ofstream(f, std::ios::binary | std::ios::trunc) << text;
  return f;
}

TEST(QueriesFile, SkipsCommentsAndBlankLinesAndKeepsLineNumbers) {
  const auto f = fileWith(
      "# start, goal\n"
      "\n"
      "1 2 3 0 0 0 1  4 5 6 0 0 0 1\n"
      "  -1.5 0 2e1 0 0 0.6 0.8   0 0 0 0 0 0 1.0005  # a comment after\n");
  const std::vector<PoseQuery> q = readQueries(f);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].line, 3u);
  EXPECT_EQ(q[1].line, 4u);
  EXPECT_EQ(q[0].start.p, Vec3(1, 2, 3));
  EXPECT_EQ(q[0].goal.p, Vec3(4, 5, 6));
  EXPECT_EQ(q[1].start.p, Vec3(-1.5, 0, 20));
  EXPECT_NEAR(q[1].start.q.z(), 0.6, 1e-15);
  EXPECT_NEAR(q[1].start.q.w(), 0.8, 1e-15);
  // Within the tolerance: normalized.
  EXPECT_NEAR(q[1].goal.q.norm(), 1.0, 1e-15);
}

TEST(QueriesFile, PoseFromNumbersNamesTheSource) {
  const std::array<double, 7> two{0, 0, 0, 0, 0, 0, 2};
  EXPECT_EQ(messageOf([&] { (void)poseFromNumbers(two, "--goal"); }),
            "--goal: quaternion (qx qy qz qw) must have unit length, got norm 2");
  const std::array<double, 7> inf{0, 0, INFINITY, 0, 0, 0, 1};
  EXPECT_EQ(messageOf([&] { (void)poseFromNumbers(inf, "--start"); }),
            "--start: must be 7 finite numbers (x y z qx qy qz qw), got inf");
}

TEST(QueriesFile, RefusesBadFilesWithOneLine) {
  auto refused = [](const std::string& text) {
    const auto f = fileWith(text);
    return messageOf([&] { (void)readQueries(f); });
  };
  const std::string f = (scratch() / "q.txt").string();
  EXPECT_EQ(refused("1 2 3 0 0 0 1 4 5 6 0 0 x 1\n"), f + ":1: 'x' is not a number");
  EXPECT_EQ(
      refused("# one\n1 2 3 0 0 0 1 1 2 3\n"),
      f + ":2: expected 14 numbers (start x y z qx qy qz qw, goal x y z qx qy qz qw), got 10");
  EXPECT_EQ(refused("1 2 3 0 0 0 2 4 5 6 0 0 0 1\n"),
            f + ":1 start: quaternion (qx qy qz qw) must have unit length, got norm 2");
  EXPECT_EQ(refused("1 2 3 0 0 0 1 4 5 nan 0 0 0 1\n"),
            f + ":1 goal: must be 7 finite numbers (x y z qx qy qz qw), got nan");
  EXPECT_EQ(refused("# nothing\n\n"),
            f + ": no queries (one start/goal pair of 14 numbers a line)");
  EXPECT_EQ(refused(""), f + ": no queries (one start/goal pair of 14 numbers a line)");
  const auto none = scratch() / "none.txt";
  EXPECT_EQ(messageOf([&] { (void)readQueries(none); }),
            "cannot read queries file '" + none.string() + "': no such file");
}

}  // namespace
}  // namespace voxprm
