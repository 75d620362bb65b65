// `voxprm scan`: the scans written are the LIDAR simulator's at the poses of trajectory.txt (bit
// for bit, noise included) and lie on the world (a brute-force point-to-mesh distance over all
// of Easy's triangles); the planned path's first and last scans are the start and goal with the
// mount applied; the same seed gives the same bytes with 1 or 2 threads, another seed other
// bytes; a --trajectory's poses are used exactly; matchScans pairs every scan with its pose by
// the timestamp in its name; KITTI files and no-return markers; no path exits 1 and writes
// nothing; bad input is one exact line, exit 2, and no folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "voxprm/core/file_io.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/robot_radii.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sensor/lidar_sim.h"
#include "voxprm/sensor/point_cloud.h"
#include "voxprm/sensor/scan_set.h"
#include "voxprm/sensor/trajectory.h"

#include "cli_runner.h"
#include "enclosed_problem.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using testing::quoted;

const fs::path kData = VOXPRM_DATA_DIR "/omplapp";
const std::string kEasy = quoted(kData / "Easy.cfg");

fs::path scratch() { return testing::scratchDir(); }
testing::CliRun scan(const std::string& args) { return testing::runVoxprm("scan " + args); }

const Problem& easy() {
  static const Problem pb = loadProblem(kData / "Easy.cfg");
  return pb;
}

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// The folder's files, by name.
std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// The model a run's JSON report describes.
LidarModel modelOf(const nlohmann::json& j) {
  LidarModel m;
  m.beams = j["beams"].get<std::uint32_t>();
  m.fov_up_deg = j["fov_up_deg"].get<double>();
  m.fov_down_deg = j["fov_down_deg"].get<double>();
  m.azimuth_steps = j["horizontal"].get<std::uint32_t>();
  m.max_range = j["range"].get<double>();
  m.range_noise_sigma = j["noise"].get<double>();
  m.no_return_markers = j["no_return_markers"].get<bool>();
  return m;
}

/// Every scan file of a run equals LidarSimulator::scan at its trajectory.txt pose with the
/// generator Rng(seed).fork(k), bit for bit.
void expectScansAreTheSimulators(const nlohmann::json& j, std::uint64_t seed) {
  const auto poses = readTrajectory(j["trajectory"].get<std::string>());
  ASSERT_EQ(j["files"].size(), poses.size());
  const LidarSimulator sim(easy().world, modelOf(j), {.threads = 1});
  for (std::size_t k = 0; k < poses.size(); ++k) {
    Rng rng = Rng(seed).fork(k);
    const LidarScan expected = sim.scan(poses[k].pose, rng);
    const PointCloud got = readPointCloud(j["files"][k].get<std::string>());
    ASSERT_EQ(got.points.size(), expected.points.size()) << k;
    for (std::size_t i = 0; i < got.points.size(); ++i)
      ASSERT_EQ(got.points[i], expected.points[i]) << "scan " << k << " point " << i;
  }
}

// Scenario (1) and (6): a planned path in Easy, noise-free, the sensor mounted off the reference
// point; every point lies on a world triangle, the count matches trajectory.txt, and the
// report has its fields.
TEST(ScanCli, PlannedPathScansLieOnTheWorld) {
  const fs::path dir = scratch() / "planned";
  const auto r =
      scan(kEasy + " --beams 4 --horizontal 32 --noise 0 --mount 5 -3 10 --seed 3 " +
           "--time-limit " + testing::scaledSeconds(30) + " --json --out-dir " + quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"problem",         "cfg",           "source",         "seed",          "threads",
        "beams",           "fov_up_deg",    "fov_down_deg",   "horizontal",    "rays_per_scan",
        "range",           "range_default", "noise",          "noise_default", "no_return_markers",
        "format",          "robot_radius",  "mount",          "planner",       "sampler",
        "time_limit_s",    "plan_s",        "status",         "solved",        "speed",
        "speed_default",   "path_length",   "time_s",         "duration_s",    "scans",
        "points_per_scan", "points",        "returns",        "rays_cast",     "scan_s",
        "rays_per_s",      "write_s",       "estimate_bytes", "bytes_written", "out_dir",
        "trajectory",      "files"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["source"], "plan");
  EXPECT_EQ(j["solved"], true);
  EXPECT_EQ(j["rays_per_scan"], 128);
  const Problem& pb = easy();
  // The defaults: the world box's diagonal, a quarter robot radius between scans at 10 Hz.
  EXPECT_EQ(j["range"].get<double>(), pb.world.bounds().extent().norm());
  EXPECT_EQ(j["range_default"], true);
  EXPECT_EQ(j["noise_default"], false);
  EXPECT_EQ(j["speed_default"], true);
  const double radius = robotRadii(pb.robot).circumscribed;
  EXPECT_EQ(j["robot_radius"].get<double>(), radius);
  EXPECT_DOUBLE_EQ(j["speed"].get<double>(), 0.25 * radius * 10.0);
  EXPECT_GT(j["path_length"].get<double>(), 0.0);

  // One scan per trajectory line, and no other files.
  const auto poses = readTrajectory(dir / "trajectory.txt");
  const std::size_t scans = j["scans"].get<std::size_t>();
  ASSERT_EQ(poses.size(), scans);
  ASSERT_EQ(j["files"].size(), scans);
  EXPECT_EQ(filesIn(dir).size(), scans + 1);
  EXPECT_EQ(j["trajectory"], (dir / "trajectory.txt").string());
  // Along the path at speed V and 10 Hz: scans 0.1 s apart, the last at or past the path's end.
  const double step = j["speed"].get<double>() / 10.0;
  EXPECT_EQ(scans, static_cast<std::size_t>(std::ceil(j["path_length"].get<double>() / step)) + 1);
  for (std::size_t k = 0; k < scans; ++k) EXPECT_EQ(poses[k].time, static_cast<double>(k) / 10.0);
  // The first and last scans: start and goal, the mount applied (X_world_robot * X_robot_sensor).
  const Vec3 mount(5, -3, 10);
  EXPECT_LT((poses.front().pose.p - pb.start.apply(mount)).norm(), 1e-9);
  EXPECT_LT((poses.back().pose.p - pb.goal.apply(mount)).norm(), 1e-9);
  EXPECT_LT(poses.front().pose.q.angularDistance(pb.start.q), 1e-12);

  // Every point within range and on a world triangle (brute force over all of them).
  const double range = j["range"].get<double>();
  double worst = 0.0;
  std::uint64_t points = 0;
  std::size_t min_points = std::numeric_limits<std::size_t>::max(), max_points = 0;
  for (std::size_t k = 0; k < scans; ++k) {
    const fs::path file = j["files"][k].get<std::string>();
    EXPECT_EQ(file.parent_path(), dir);
    const PointCloud cloud = readPointCloud(file);
    EXPECT_TRUE(cloud.intensity.empty());
    EXPECT_LE(cloud.points.size(), 128u);
    points += cloud.points.size();
    min_points = std::min(min_points, cloud.points.size());
    max_points = std::max(max_points, cloud.points.size());
    for (const Vec3f& p : cloud.points) {
      EXPECT_LE(p.cast<double>().norm(), range * (1 + 1e-6));
      const Vec3 w = poses[k].pose.apply(p.cast<double>());
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < pb.world.size(); ++t) {
        const auto c = pb.world.corners(t);
        nearest = std::min(nearest, pointTriangleDistance(w, c[0], c[1], c[2]));
      }
      worst = std::max(worst, nearest);
    }
  }
  EXPECT_GT(points, 0u);
  // Float rounding of the points (range ~700 units: ~4e-5) and of Embree's float scene.
  EXPECT_LT(worst, 1e-3 * (range / 700.0));
  EXPECT_EQ(j["points"], points);
  EXPECT_EQ(j["returns"], points);  // no markers: every point a return
  EXPECT_EQ(j["points_per_scan"]["min"], min_points);
  EXPECT_EQ(j["points_per_scan"]["max"], max_points);
  EXPECT_EQ(j["rays_cast"], 128 * scans);
  EXPECT_GT(j["rays_per_s"].get<double>(), 0.0);
  expectScansAreTheSimulators(j, 3);
}

// Scenario (2) on a planned path: the default noise, the same seed with 1 and 2 threads gives
// the same files (the plan too), and those are the simulator's with the seed's streams.
TEST(ScanCli, PlannedRunsAreTheSameWithOneOrTwoThreads) {
  const std::string args = kEasy + " --beams 8 --horizontal 64 --seed 11 --json --time-limit " +
                           testing::scaledSeconds(30) + " --out-dir ";
  const auto a = scan(args + quoted(scratch() / "t1") + " --threads 1");
  const auto b = scan(args + quoted(scratch() / "t2") + " --threads 2");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["noise_default"], true);
  EXPECT_EQ(ja["noise"].get<double>(), ja["range"].get<double>() / 5000.0);
  const auto fa = filesIn(scratch() / "t1"), fb = filesIn(scratch() / "t2");
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].filename(), fb[i].filename());
    EXPECT_EQ(bytesOf(fa[i]), bytesOf(fb[i])) << fa[i];
  }
  expectScansAreTheSimulators(ja, 11);
}

/// A trajectory in Easy's upper room with Unix-like timestamps and a quaternion not of unit
/// length (normalised when read).
fs::path writeTrajectoryFile() {
  const fs::path file = scratch() / "input_trajectory.txt";
  writeFileAtomic(file,
                  "# timestamp tx ty tz qx qy qz qw\n"
                  "1305031102.175304 270 160 -200 0 0 0 1\n"
                  "1305031102.211227 260 150 -190 0 0 0.1 0.995\n"
                  "\n"
                  "1305031102.247165 250 140 -180 0.2 0 0 2\n"
                  "1305031102.283106 240 170 -170 0 0.1 0 1\n");
  return file;
}

// Scenario (2) on given poses: same seed same bytes with 1 and 2 threads; another seed, with
// noise, other bytes (the trajectory the same).
TEST(ScanCli, SameSeedSameBytesAnotherSeedOtherBytes) {
  const std::string args = kEasy + " --trajectory " + quoted(writeTrajectoryFile()) +
                           " --beams 16 --horizontal 128 --noise 0.5 -q --out-dir ";
  const auto a = scan(args + quoted(scratch() / "s7t1") + " --seed 7 --threads 1");
  const auto b = scan(args + quoted(scratch() / "s7t2") + " --seed 7 --threads 2");
  const auto c = scan(args + quoted(scratch() / "s8t2") + " --seed 8 --threads 2");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  const auto fa = filesIn(scratch() / "s7t1"), fb = filesIn(scratch() / "s7t2"),
             fc = filesIn(scratch() / "s8t2");
  ASSERT_EQ(fa.size(), 5u);  // 4 scans and the trajectory
  ASSERT_EQ(fb.size(), 5u);
  ASSERT_EQ(fc.size(), 5u);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_EQ(fa[i].filename(), fb[i].filename());
    EXPECT_EQ(fa[i].filename(), fc[i].filename());
    EXPECT_EQ(bytesOf(fa[i]), bytesOf(fb[i])) << fa[i];
    if (fa[i].filename() == "trajectory.txt")
      EXPECT_EQ(bytesOf(fa[i]), bytesOf(fc[i]));
    else
      EXPECT_NE(bytesOf(fa[i]), bytesOf(fc[i])) << fa[i];
  }
}

// Scenarios (3) and (4): the poses used are the file's exactly; matchScans pairs every scan with
// its pose by the timestamp in its name, in time order.
TEST(ScanCli, TrajectoryPosesAreUsedAsGivenAndMatchByTimestamp) {
  const fs::path input = writeTrajectoryFile();
  const fs::path dir = scratch() / "given";
  const auto r = scan(kEasy + " --trajectory " + quoted(input) +
                      " --beams 4 --horizontal 64 --seed 5 --json --out-dir " + quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], "trajectory");
  EXPECT_EQ(j["trajectory_in"], input.string());
  EXPECT_FALSE(j.contains("mount"));
  const auto given = readTrajectory(input);
  const auto used = readTrajectory(dir / "trajectory.txt");
  ASSERT_EQ(used.size(), given.size());
  for (std::size_t k = 0; k < given.size(); ++k) {
    EXPECT_EQ(used[k].time, given[k].time) << k;
    EXPECT_EQ(used[k].pose.p, given[k].pose.p) << k;
    EXPECT_EQ(used[k].pose.q.coeffs(), given[k].pose.q.coeffs()) << k;
  }
  EXPECT_EQ(bytesOf(dir / "trajectory.txt"), formatTrajectory(given));
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), given.back().time - given.front().time);
  expectScansAreTheSimulators(j, 5);

  const ScanSet set = matchScans(dir, used, "trajectory.txt");
  EXPECT_EQ(set.matched_by, ScanMatchRule::by_timestamp);
  EXPECT_EQ(set.other_files, 1u);  // trajectory.txt
  ASSERT_EQ(set.scans.size(), used.size());
  for (std::size_t k = 0; k < used.size(); ++k) {
    EXPECT_EQ(set.scans[k].pose_index, k);
    EXPECT_EQ(set.scans[k].file.string(), j["files"][k].get<std::string>());
    ASSERT_TRUE(set.scans[k].name_time.has_value());
    EXPECT_NEAR(*set.scans[k].name_time, used[k].time, 1e-6);
  }
  EXPECT_EQ(fs::path(j["files"][0].get<std::string>()).filename(),
            "scan_000000_1305031102.175304.ply");
}

// KITTI files with no-return markers: one point per ray, intensity 1 for a return and 0 for a
// marker, which lies at the range along its ray.
TEST(ScanCli, KittiWithNoReturnMarkers) {
  const fs::path dir = scratch() / "kitti";
  const auto r = scan(kEasy + " --trajectory " + quoted(writeTrajectoryFile()) +
                      " --beams 8 --horizontal 32 --range 150 --noise 0 --format bin "
                      "--no-return-markers --json --out-dir " +
                      quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "bin");
  EXPECT_EQ(j["no_return_markers"], true);
  std::uint64_t returns = 0, markers = 0;
  for (const auto& f : j["files"]) {
    EXPECT_EQ(fs::path(f.get<std::string>()).extension(), ".bin");
    const PointCloud cloud = readPointCloud(f.get<std::string>());
    ASSERT_EQ(cloud.points.size(), 256u);
    ASSERT_EQ(cloud.intensity.size(), 256u);
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const double d = cloud.points[i].cast<double>().norm();
      if (cloud.intensity[i] == 1.0f) {
        ++returns;
        EXPECT_LE(d, 150.0 * (1 + 1e-6));
      } else {
        EXPECT_EQ(cloud.intensity[i], 0.0f);
        ++markers;
        EXPECT_NEAR(d, 150.0, 1e-4);
      }
    }
  }
  EXPECT_GT(markers, 0u);  // 150 units do not reach every wall of Easy
  EXPECT_EQ(j["returns"], returns);
  EXPECT_EQ(j["points"], returns + markers);
  EXPECT_EQ(j["points_per_scan"]["min"], 256);
}

TEST(ScanCli, TextReport) {
  const fs::path dir = scratch() / "text";
  const auto r = scan(kEasy + " --trajectory " + quoted(writeTrajectoryFile()) +
                      " --beams 4 --horizontal 16 --out-dir " + quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Easy: 4 scans at the poses of "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sensor:  4 beams from -25 to 15 deg x 16 azimuth steps (64 rays a scan)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(default: the world box's diagonal)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(default: range / 5000)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points:  per scan min "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" M rays/s; writing "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wrote:   " + dir.string() +
                       ": 4 binary PLY scans (scan_000000_1305031102.175304.ply .. "
                       "scan_000003_1305031102.283106.ply) and trajectory.txt"),
            std::string::npos)
      << r.out;
}

using testing::enclosedGoalCfg;

TEST(ScanCli, NoPathExitsOneWithOneLineAndWritesNothing) {
  const fs::path dir = scratch() / "nopath" / "scans";
  const std::string limit = testing::scaledSeconds(0.5);
  const auto r =
      scan(quoted(enclosedGoalCfg()) + " --time-limit " + limit + " --out-dir " + quoted(dir));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "voxprm: no path found for enclosed within the time limit of " + limit +
                       " s (seed 1); nothing written\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(scratch() / "nopath"));
  const auto j = scan(quoted(enclosedGoalCfg()) + " --time-limit " + limit + " --json --out-dir " +
                      quoted(dir));
  EXPECT_EQ(j.status, 1);
  const auto report = nlohmann::json::parse(j.out);
  EXPECT_EQ(report["solved"], false);
  EXPECT_EQ(report["status"], "timeout");
  EXPECT_FALSE(report.contains("files"));
  EXPECT_FALSE(fs::exists(scratch() / "nopath"));
}

// Scenario (5): one exact line, exit 2, nothing on stdout, the folder not created.
TEST(ScanCli, BadInputIsOneLineExitTwoAndNoFolder) {
  const fs::path d = scratch() / "bad";
  fs::create_directories(d);
  writeFileAtomic(d / "t.txt", "0 270 160 -200 0 0 0 1\n0.1 270 160 -210 0 0 0 1\n");
  writeFileAtomic(d / "short.txt", "0 270 160 -200 0 0 0 1\n0.1 270 160 -210 0 0 1\n");
  writeFileAtomic(d / "negative.txt", "-1 270 160 -200 0 0 0 1\n");
  writeFileAtomic(d / "close.txt", "0 270 160 -200 0 0 0 1\n0.000001 270 160 -201 0 0 0 1\n");
  writeFileAtomic(d / "afile", "x");
  fs::create_directories(d / "old");
  writeFileAtomic(d / "old" / "scan_000000_0.000000.ply", "x");
  writeFileAtomic(d / "old" / "a.bin", "x");
  const std::int64_t hw =
      std::thread::hardware_concurrency() == 0 ? 1 : std::thread::hardware_concurrency();
  const std::string easy = quoted(kData / "Easy.cfg") + " ";
  const std::pair<std::string, std::string> cases[] = {
      {"--beams 0", "--beams: must be in 1..4096, got 0"},
      {"--beams 4097", "--beams: must be in 1..4096, got 4097"},
      {"--horizontal 0", "--horizontal: must be in 1..1048576, got 0"},
      {"--beams 4096 --horizontal 1048576",
       "--beams x --horizontal: must be at most 67108864 rays a scan, got 4096 x 1048576 = "
       "4294967296"},
      {"--fov-up 10 --fov-down 20", "--fov-up: must be at least --fov-down (20), got 10"},
      {"--fov-up 91", "--fov-up: must be in [-90, 90], got 91"},
      {"--fov-down nan", "--fov-down: must be in [-90, 90], got nan"},
      {"--rate 0", "--rate: must be in (0, 10000], got 0"},
      {"--rate 20000", "--rate: must be in (0, 10000], got 20000"},
      {"--range 0", "--range: must be a finite number > 0, got 0"},
      {"--range inf", "--range: must be a finite number > 0, got inf"},
      {"--noise=-1", "--noise: must be a finite number >= 0, got -1"},
      {"--noise nan", "--noise: must be a finite number >= 0, got nan"},
      {"--speed 0", "--speed: must be a finite number > 0, got 0"},
      {"--time-limit 0", "--time-limit: must be a positive number of seconds, got 0"},
      {"--seed -1", "--seed: must be a non-negative integer below 2^64, got -1"},
      {"--threads 0", "--threads: must be in 1.." + std::to_string(8 * hw) + " (8 x the " +
                          std::to_string(hw) +
                          (hw == 1 ? " hardware thread" : " hardware threads") + "), got 0"},
      {"--mount 1 2 3 4", "--mount: expected 3 numbers (X Y Z) or 7 (X Y Z QX QY QZ QW), got 4"},
      {"--mount 1 2 3 0 0 0 2",
       "--mount: quaternion (qx qy qz qw) must have unit length, got norm 2"},
      {"--mount 1 nan 3", "--mount: must be 7 finite numbers (x y z qx qy qz qw), got nan"},
      {"--mount 1 2", "--mount: At least 3 required but received 2 (see voxprm --help)"},
      {"--format pcd", "unknown --format 'pcd' (valid: ply, bin)"},
      {"--max-output-mb 0", "--max-output-mb: must be a positive number, got 0"},
      {"--trajectory t.txt --speed 3", "--trajectory excludes --speed (see voxprm --help)"},
      {"--trajectory t.txt --mount 1 2 3", "--trajectory excludes --mount (see voxprm --help)"},
      {"--trajectory t.txt --time-limit 5",
       "--trajectory excludes --time-limit (see voxprm --help)"},
      {"--trajectory nope.txt", "cannot read trajectory file 'nope.txt': no such file"},
      {"--trajectory short.txt",
       "short.txt:2: expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got 7: '0.1 270 160 "
       "-210 0 0 1'"},
      {"--trajectory negative.txt",
       "--trajectory: 'negative.txt' pose 1 has timestamp -1; scan file names need timestamps "
       "in [0, 1e12) s"},
      {"--trajectory close.txt",
       "--trajectory: 'close.txt' poses 1 and 2 are 1e-06 s apart; scan file names need "
       "timestamps at least 1e-05 s apart"},
      {"--trajectory t.txt --max-output-mb 0.5",
       "scan output needs up to 776.0 KiB (2 scans of up to 32768 points at 12 B per point), "
       "more than the output limit of 512.0 KiB (--max-output-mb)"},
      {"--trajectory t.txt --beams 4096 --horizontal 16384 --format bin --max-output-mb 1024",
       "scan output needs up to 2.00 GiB (2 scans of up to 67108864 points at 16 B per point), "
       "more than the output limit of 1.00 GiB (--max-output-mb)"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = testing::runVoxprm("scan " + easy + args + " --out-dir scans", d);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, "voxprm: error: " + message + "\n") << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_FALSE(fs::exists(d / "scans")) << args;
  }
  const std::pair<std::string, std::string> folders[] = {
      {"nope.cfg --out-dir scans", "cannot read problem file 'nope.cfg': no such file"},
      {easy + "--out-dir afile/scans",
       "--out-dir: cannot create folder 'afile/scans': 'afile' is a file"},
      {easy + "--out-dir old",
       "--out-dir: folder 'old' already holds 2 scan files (first: 'a.bin'); give a new or "
       "empty folder: a scan folder is read whole"},
      {easy, "--out-dir is required (see voxprm --help)"},
  };
  for (const auto& [args, message] : folders) {
    const auto r = testing::runVoxprm("scan " + args, d);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err, "voxprm: error: " + message + "\n") << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_FALSE(fs::exists(d / "scans")) << args;
  }
  EXPECT_EQ(filesIn(d / "old").size(), 2u);
}

}  // namespace
}  // namespace voxprm
