#include "voxprm/sensor/scan_set.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../support/input_error.h"
#include "sensor_files.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using testing::messageOf;
using testing::sensorScratch;

fs::path folderWith(const std::string& name, const std::vector<std::string>& files) {
  const fs::path dir = sensorScratch() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& f : files) testing::writeBytes(dir / f, "");
  return dir;
}

std::vector<StampedPose> posesAt(const std::vector<double>& times) {
  std::vector<StampedPose> t;
  for (double x : times) t.push_back(StampedPose{x, Pose{}});
  return t;
}

std::vector<std::string> names(const ScanSet& s) {
  std::vector<std::string> out;
  for (const auto& m : s.scans) out.push_back(m.file.filename().string());
  return out;
}

std::vector<std::size_t> poseIndices(const ScanSet& s) {
  std::vector<std::size_t> out;
  for (const auto& m : s.scans) out.push_back(m.pose_index);
  return out;
}

TEST(ScanSet, TimestampInTheName) {
  EXPECT_EQ(timestampInName("1234.567.ply"), 1234.567);
  EXPECT_EQ(timestampInName("/data/scan_000123_1234.567.bin"), 1234.567);
  EXPECT_EQ(timestampInName("cloud_1305031102.175304.PCD"), 1305031102.175304);
  EXPECT_EQ(timestampInName("000123.bin"), std::nullopt);  // an index, not a time
  EXPECT_EQ(timestampInName("scan_7.ply"), std::nullopt);
  EXPECT_EQ(timestampInName("scan_1234.567_left.ply"), std::nullopt);  // not after the last '_'
  EXPECT_EQ(timestampInName("1234..567.ply"), std::nullopt);
  EXPECT_EQ(timestampInName(".5.ply"), std::nullopt);
  EXPECT_EQ(timestampInName("5..ply"), std::nullopt);
  EXPECT_EQ(timestampInName("1e3.5.ply"), std::nullopt);
  EXPECT_EQ(timestampInName("scan_-1.5.ply"), std::nullopt);
}

TEST(ScanSet, ByIndexInNameOrderSkippingOtherFiles) {
  const fs::path dir = folderWith("kitti", {"000002.bin", "000000.bin", "000001.BIN", "times.txt",
                                            ".000003.bin", "calib.yaml"});
  fs::create_directory(dir / "sub.bin");
  const ScanSet s = matchScans(dir, posesAt({0, 0.1, 0.2, 0.3}), "poses.txt");
  EXPECT_EQ(s.matched_by, ScanMatchRule::by_index);
  EXPECT_EQ(names(s), (std::vector<std::string>{"000000.bin", "000001.BIN", "000002.bin"}));
  EXPECT_EQ(poseIndices(s), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(s.other_files, 2u);
  EXPECT_FALSE(s.scans[0].name_time.has_value());
}

TEST(ScanSet, ByTimestampToTheNearestPoseInTimeOrder) {
  // Name order would put 10.5 before 9.5; the timestamps decide.
  const fs::path dir =
      folderWith("timed", {"cloud_10.5.pcd", "cloud_9.5.pcd", "scan_000007_11.49.ply"});
  const auto poses = posesAt({9.0, 9.49, 9.6, 10.51, 11.0, 11.5, 12.0});
  const ScanSet s = matchScans(dir, poses, "gt.txt");
  EXPECT_EQ(s.matched_by, ScanMatchRule::by_timestamp);
  EXPECT_EQ(names(s),
            (std::vector<std::string>{"cloud_9.5.pcd", "cloud_10.5.pcd", "scan_000007_11.49.ply"}));
  EXPECT_EQ(poseIndices(s), (std::vector<std::size_t>{1, 3, 5}));
  EXPECT_EQ(s.scans[1].name_time, 10.5);
  // Asked to, the same folder is matched by index (in name order).
  const ScanSet i = matchScans(dir, poses, "gt.txt", {ScanMatchRule::by_index, 0.02});
  EXPECT_EQ(i.matched_by, ScanMatchRule::by_index);
  EXPECT_EQ(names(i),
            (std::vector<std::string>{"cloud_10.5.pcd", "cloud_9.5.pcd", "scan_000007_11.49.ply"}));
}

TEST(ScanSet, ByIndexWhenOneNameHasNoTimestamp) {
  const fs::path dir = folderWith("mixed", {"1.5.ply", "2.5.ply", "last.ply"});
  const ScanSet s = matchScans(dir, posesAt({1, 2, 3}), "gt.txt");
  EXPECT_EQ(s.matched_by, ScanMatchRule::by_index);
  EXPECT_EQ(
      messageOf([&] {
        (void)matchScans(dir, posesAt({1, 2, 3}), "gt.txt", {ScanMatchRule::by_timestamp, 0.02});
      }),
      "scan '" + (dir / "last.ply").string() +
          "' has no timestamp in its name (expected <seconds>.<fraction> after the last "
          "'_', e.g. scan_12_1234.567.ply)");
}

TEST(ScanSet, MoreScansThanPosesIsRefused) {
  const fs::path dir = folderWith("many", {"0.bin", "1.bin", "2.bin"});
  EXPECT_EQ(messageOf([&] {
              (void)matchScans(dir, posesAt({0, 1}), "poses.txt");
            }),
            "scan folder '" + dir.string() +
                "' has 3 scans, more than the 2 poses of trajectory 'poses.txt'");
}

TEST(ScanSet, TimestampWithoutANearPoseOrTwoScansOnOnePose) {
  const fs::path far = folderWith("far", {"1.00.ply", "2.50.ply"});
  EXPECT_EQ(messageOf([&] {
              (void)matchScans(far, posesAt({1.0, 2.45, 3.0}), "gt.txt");
            }),
            "scan '" + (far / "2.50.ply").string() +
                "' (t = 2.5) has no pose within 0.02 s in trajectory 'gt.txt' (nearest: pose 1, "
                "t = 2.45)");
  EXPECT_EQ(matchScans(far, posesAt({1.0, 2.45, 3.0}), "gt.txt", {ScanMatchRule::automatic, 0.1})
                .scans[1]
                .pose_index,
            1u);
  const fs::path twice = folderWith("twice", {"1.00.ply", "1.01.ply"});
  EXPECT_EQ(messageOf([&] {
              (void)matchScans(twice, posesAt({1.005, 2.0}), "gt.txt");
            }),
            "scans '" + (twice / "1.00.ply").string() + "' and '" + (twice / "1.01.ply").string() +
                "' both match pose 0 (t = 1.005) of trajectory 'gt.txt'");
}

TEST(ScanSet, FolderErrors) {
  const fs::path empty = folderWith("empty", {"notes.txt"});
  EXPECT_EQ(messageOf([&] { (void)listScanFiles(empty); }),
            "scan folder '" + empty.string() + "' has no point cloud files (.ply, .pcd, .bin)");
  EXPECT_EQ(messageOf([&] { (void)listScanFiles(empty / "nope"); }),
            "cannot read scan folder '" + (empty / "nope").string() + "': no such folder");
  EXPECT_EQ(messageOf([&] { (void)listScanFiles(empty / "notes.txt"); }),
            "cannot read scan folder '" + (empty / "notes.txt").string() + "': not a folder");
}

}  // namespace
}  // namespace voxprm
