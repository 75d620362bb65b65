// voxprm map: a scan stream simulated here (LidarSimulator in a room of boxes) integrated by the
// CLI, checked against oracles that know the world: the distance field written as .npy equals a
// brute-force transform of the sites the occupancy .npy shows, occupied voxels lie on the
// world's surfaces, an obstacle that moves away is cleared, a prior map fills slabs that enter
// the window, snapshots hold what the stream had at their count, and every bad input is one line
// with exit status 2 and nothing written.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/sensor/lidar_sim.h"
#include "voxprm/sensor/point_cloud.h"
#include "voxprm/sensor/trajectory.h"

namespace voxprm {
namespace {

using testing::quoted;
using testing::runVoxprm;
using testing::scratchDir;

namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A closed room [0, 40] x [0, 40] x [0, 20] (its walls seen from inside).
TriangleMesh room() { return makeBox(Vec3(0, 0, 0), Vec3(40, 40, 20)); }

const Vec3 kBoxLo(17, 25, 7), kBoxHi(23, 30, 13);

/// The sensor's poses: along x at y = 20, z = 10, turned a little about z at each step.
std::vector<StampedPose> poses(int count) {
  std::vector<StampedPose> out;
  for (int i = 0; i < count; ++i) {
    StampedPose s;
    s.time = 0.1 * i;
    s.pose.p = Vec3(8 + 24.0 * i / std::max(1, count - 1), 20, 10);
    s.pose.q = Quat(Eigen::AngleAxisd(0.05 * i, Vec3::UnitZ()));
    out.push_back(s);
  }
  return out;
}

/// Scans of `worlds[i]` from poses()[i] written as <dir>/scan_<i>.<ext> with the trajectory.
void writeStream(const fs::path& dir, const std::vector<const TriangleMesh*>& worlds,
                 const std::string& ext = ".ply") {
  fs::create_directories(dir);
  const std::vector<StampedPose> traj = poses(static_cast<int>(worlds.size()));
  LidarModel model;
  model.beams = 24;
  model.fov_up_deg = 40;
  model.fov_down_deg = -40;
  model.azimuth_steps = 180;
  Rng rng(7);
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    const LidarSimulator sim(*worlds[i], model);
    const LidarScan scan = sim.scan(traj[i].pose, rng);
    PointCloud cloud;
    cloud.points = scan.points;
    char name[32];
    std::snprintf(name, sizeof name, "scan_%03zu", i);
    writePointCloud(dir / (name + ext), cloud);
  }
  writeTrajectory(dir / "traj.txt", traj);
}

/// A .npy file's shape and data (the test reads back what voxprm wrote: v1.0, C order).
struct Npy {
  std::string descr;
  std::vector<std::size_t> shape;
  std::string data;
  template <class T>
  [[nodiscard]] T at(std::size_t i) const {
    T v;
    std::memcpy(&v, data.data() + i * sizeof(T), sizeof(T));
    return v;
  }
};

Npy readNpy(const fs::path& file) {
  const std::string bytes = slurp(file);
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  const std::size_t header_len =
      static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  const std::string header = bytes.substr(10, header_len);
  Npy n;
  const auto d = header.find("'descr': '") + 10;
  n.descr = header.substr(d, header.find('\'', d) - d);
  std::size_t s = header.find("'shape': (") + 10;
  const std::size_t e = header.find(')', s);
  while (s < e) {
    n.shape.push_back(std::stoul(header.substr(s)));
    s = header.find(',', s);
    if (s == std::string::npos || s > e) break;
    ++s;
    while (s < e && header[s] == ' ') ++s;
  }
  n.data = bytes.substr(10 + header_len);
  return n;
}

nlohmann::json readJson(const fs::path& file) { return nlohmann::json::parse(slurp(file)); }

/// Distance from p to the surface of the box [lo, hi].
double boxSurfaceDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  if (outside.squaredNorm() > 0) return outside.norm();
  return (p - lo).cwiseMin(hi - p).minCoeff();
}

struct MapRun {
  nlohmann::json map;
  Npy occupancy, distance, medial;
};

MapRun readMap(const fs::path& out) {
  return {readJson(out / "map.json"), readNpy(out / "occupancy.npy"), readNpy(out / "distance.npy"),
          readNpy(out / "medial.npy")};
}

/// Window voxel (i, j, k)'s centre in the world.
Vec3 centre(const nlohmann::json& map, int i, int j, int k) {
  const double h = map["voxel_size"];
  const auto& lo = map["window"]["min"];
  return Vec3(lo[0].get<double>() + (i + 0.5) * h, lo[1].get<double>() + (j + 0.5) * h,
              lo[2].get<double>() + (k + 0.5) * h);
}

TEST(MapCli, DistanceFieldIsTheExactTransformOfTheOccupancyItWrites) {
  const fs::path dir = scratchDir() / "exact";
  const TriangleMesh world = [] {
    TriangleMesh m = room();
    m.append(makeBox(kBoxLo, kBoxHi));
    return m;
  }();
  writeStream(dir / "scans", std::vector<const TriangleMesh*>(8, &world));
  // The window moves at every scan, or (--recentre 1) only when the sensor is more than a voxel
  // off its centre: fewer moves, the same exact field.
  std::size_t moves[2] = {0, 0};
  for (const auto& [unknown, recentre] :
       {std::pair{"free", 0}, std::pair{"occupied", 0}, std::pair{"free", 1}}) {
    SCOPED_TRACE(std::string(unknown) + " recentre " + std::to_string(recentre));
    const fs::path out = dir / (std::string("out_") + unknown + "_" + std::to_string(recentre));
    const auto r = runVoxprm(
        "map --scans " + quoted(dir / "scans") + " --trajectory " + quoted(dir / "scans/traj.txt") +
        " --window 20 18 16 --voxel-size 2 --npy --json --unknown " + unknown + " --recentre " +
        std::to_string(recentre) + " --out-dir " + quoted(out));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto report = nlohmann::json::parse(r.out);
    EXPECT_EQ(report["scans"], 8);
    EXPECT_EQ(report["matched_by"], "index");  // names without timestamps
    if (std::string(unknown) == "free") {
      const auto timings = readJson(out / "timings.json");
      for (const auto& scan : timings["scans"])
        moves[recentre] += scan["moved"] != nlohmann::json::array({0, 0, 0}) ? 1 : 0;
    }
    const MapRun m = readMap(out);
    ASSERT_EQ(m.occupancy.shape, (std::vector<std::size_t>{16, 18, 20}));
    ASSERT_EQ(m.distance.descr, "<f4");
    const bool unknown_site = std::string(unknown) == "occupied";
    const int nx = 20, ny = 18, nz = 16;
    std::vector<Eigen::Vector3i> sites;
    std::size_t occupied = 0, free = 0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const auto s = m.occupancy.at<std::uint8_t>(i + nx * (j + ny * k));
          ASSERT_LE(s, 2);
          occupied += s == 1;
          free += s == 0;
          if (s == 1 || (unknown_site && s == 2)) sites.emplace_back(i, j, k);
        }
    // The stream saw both walls and free space (else the oracle below proves little).
    EXPECT_GT(occupied, 100u);
    EXPECT_GT(free, 1000u);
    EXPECT_EQ(report["voxels"]["occupied"], occupied);
    const double h = 2.0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          // Brute force: the nearest site, and with unknown as occupied the window's outside
          // (the nearest voxel beyond a face is one step past it).
          long best = -1;
          for (const auto& s : sites) {
            const long d = (s - Eigen::Vector3i(i, j, k)).squaredNorm();
            if (best < 0 || d < best) best = d;
          }
          if (unknown_site)
            for (const int d : {i + 1, nx - i, j + 1, ny - j, k + 1, nz - k})
              if (best < 0 || long(d) * d < best) best = long(d) * d;
          const float got = m.distance.at<float>(i + nx * (j + ny * k));
          if (best < 0)
            ASSERT_TRUE(std::isinf(got)) << i << " " << j << " " << k;
          else
            ASSERT_FLOAT_EQ(got, static_cast<float>(std::sqrt(double(best)) * h))
                << i << " " << j << " " << k;
        }
  }
  EXPECT_GT(moves[0], 2u);
  EXPECT_LT(moves[1], moves[0]);
  EXPECT_GT(moves[1], 0u);
}

TEST(MapCli, OccupiedVoxelsLieOnTheWorldsSurfaces) {
  const fs::path dir = scratchDir() / "surfaces";
  const TriangleMesh world = [] {
    TriangleMesh m = room();
    m.append(makeBox(kBoxLo, kBoxHi));
    return m;
  }();
  writeStream(dir / "scans", std::vector<const TriangleMesh*>(10, &world));
  const auto r = runVoxprm("map --scans " + quoted(dir / "scans") + " --trajectory " +
                           quoted(dir / "scans/traj.txt") +
                           " --window 32 --voxel-size 1.5 --npy --out-dir " + quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const MapRun m = readMap(dir / "out");
  const double h = 1.5;
  std::size_t occupied = 0, on_box = 0;
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        if (m.occupancy.at<std::uint8_t>(i + 32 * (j + 32 * k)) != 1) continue;
        ++occupied;
        const Vec3 c = centre(m.map, i, j, k);
        const double d = std::min(boxSurfaceDistance(c, Vec3(0, 0, 0), Vec3(40, 40, 20)),
                                  boxSurfaceDistance(c, kBoxLo, kBoxHi));
        // A hit voxel holds a surface point: its centre is within half a diagonal of it.
        EXPECT_LE(d, h * std::sqrt(3.0) / 2 + 1e-6) << c.transpose();
        on_box += boxSurfaceDistance(c, kBoxLo, kBoxHi) <= h;
      }
  EXPECT_GT(occupied, 200u);
  EXPECT_GT(on_box, 10u);
  // occupied.ply holds the same voxels' centres.
  const PointCloud ply = readPointCloud(dir / "out/occupied.ply");
  EXPECT_EQ(ply.points.size(), occupied);
  EXPECT_EQ(ply.intensity.size(), occupied);
  for (const float v : ply.intensity) EXPECT_GT(v, 0.0f);
  // The same input gives the same files.
  const auto again = runVoxprm(
      "map --scans " + quoted(dir / "scans") + " --trajectory " + quoted(dir / "scans/traj.txt") +
      " --window 32 --voxel-size 1.5 --npy --out-dir " + quoted(dir / "again"));
  ASSERT_EQ(again.status, 0) << again.err;
  for (const char* f : {"occupancy.npy", "distance.npy", "medial.npy", "log_odds.npy",
                        "occupied.ply", "medial.ply", "slice_z.png", "trajectory.txt"})
    EXPECT_EQ(slurp(dir / "out" / f), slurp(dir / "again" / f)) << f;
}

/// Occupied voxels of a map whose centres lie within the box [lo, hi] grown by `margin`.
std::size_t occupiedIn(const MapRun& m, const Vec3& lo, const Vec3& hi, double margin) {
  const int nx = static_cast<int>(m.occupancy.shape[2]),
            ny = static_cast<int>(m.occupancy.shape[1]),
            nz = static_cast<int>(m.occupancy.shape[0]);
  std::size_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (m.occupancy.at<std::uint8_t>(i + nx * (j + ny * k)) != 1) continue;
        const Vec3 c = centre(m.map, i, j, k);
        if ((c.array() >= lo.array() - margin).all() && (c.array() <= hi.array() + margin).all())
          ++n;
      }
  return n;
}

TEST(MapCli, AnObstacleThatMovesAwayIsClearedByTheScansThatSeeThroughItsPlace) {
  const fs::path dir = scratchDir() / "clearing";
  TriangleMesh with_box = room();
  with_box.append(makeBox(kBoxLo, kBoxHi));
  const TriangleMesh without_box = room();
  // The box stands for 6 scans, then is gone for 24.
  std::vector<const TriangleMesh*> worlds(6, &with_box);
  worlds.resize(30, &without_box);
  writeStream(dir / "scans", worlds);
  // After 6 scans (a snapshot) the box is in the map; at the end it is not.
  const auto r = runVoxprm(
      "map --scans " + quoted(dir / "scans") + " --trajectory " + quoted(dir / "scans/traj.txt") +
      " --window 36 --voxel-size 1.25 --npy --every 6 --out-dir " + quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const MapRun before = readMap(dir / "out/snapshots/000006");
  EXPECT_EQ(before.map["scans_integrated"], 6);
  EXPECT_GT(occupiedIn(before, kBoxLo, kBoxHi, 0.75), 20u);
  const MapRun after = readMap(dir / "out");
  EXPECT_EQ(after.map["scans_integrated"], 30);
  EXPECT_EQ(occupiedIn(after, kBoxLo, kBoxHi, 0.75), 0u);
  // Snapshots every 6 scans, not at the end (the map itself is there).
  for (const char* s : {"000006", "000012", "000018", "000024"})
    EXPECT_TRUE(fs::exists(dir / "out/snapshots" / s / "map.json")) << s;
  EXPECT_FALSE(fs::exists(dir / "out/snapshots/000030"));
  // Each snapshot's trajectory holds the poses integrated so far.
  const auto traj = readTrajectory(dir / "out/snapshots/000012/trajectory.txt");
  ASSERT_EQ(traj.size(), 12u);
  EXPECT_EQ(traj.back().pose.p, poses(30)[11].pose.p);
  // One timing record per scan, with its stages.
  const auto timings = readJson(dir / "out/timings.json");
  ASSERT_EQ(timings["scans"].size(), 30u);
  EXPECT_EQ(timings["scans"][29]["file"], "scan_029.ply");
  for (const char* stage : {"read_s", "move_s", "integrate_s", "distance_s"})
    EXPECT_GE(timings["scans"][0]["stages"][stage].get<double>(), 0.0) << stage;
  EXPECT_GT(timings["scans"][0]["points"].get<int>(), 1000);
}

TEST(MapCli, APriorMapFillsTheWindowAndTheSlabsThatEnterIt) {
  const fs::path dir = scratchDir() / "prior";
  const TriangleMesh world = room();
  writeStream(dir / "scans", std::vector<const TriangleMesh*>(12, &world));
  // Occupied cells behind the far wall (x 42..44), which no ray reaches; the window of 24
  // voxels of 1.5 (36 units) about the first pose (x = 8) does not hold them, about the last
  // (x = 32) it does.
  octomap::OcTree tree(0.5);
  for (double x = 42.25; x < 44; x += 0.5)
    for (double y = 18.25; y < 22; y += 0.5)
      for (double z = 8.25; z < 12; z += 0.5) tree.updateNode(octomap::point3d(x, y, z), true);
  ASSERT_TRUE(tree.writeBinary((dir / "prior.bt").string()));
  const std::string args = "map --scans " + quoted(dir / "scans") + " --trajectory " +
                           quoted(dir / "scans/traj.txt") + " --window 24 --voxel-size 1.5 --npy";
  auto r = runVoxprm(args + " --prior " + quoted(dir / "prior.bt") + " --every 1 --out-dir " +
                     quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const Vec3 lo(42, 18, 8), hi(44, 22, 12);
  EXPECT_EQ(occupiedIn(readMap(dir / "out/snapshots/000001"), lo, hi, 0.75), 0u);
  // Voxels of 1.5 (lattice from the origin) whose cube overlaps the prior's 2 x 4 x 4 block:
  // 2 along x (42..43.5, 43.5..45), 3 along y (18..19.5 .. 21..22.5), 3 along z.
  EXPECT_EQ(occupiedIn(readMap(dir / "out"), lo, hi, 0.75), 18u);
  r = runVoxprm(args + " --out-dir " + quoted(dir / "none"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(occupiedIn(readMap(dir / "none"), lo, hi, 0.75), 0u);
}

TEST(MapCli, MatchesByTimestampAndReadsKittiBin) {
  const fs::path dir = scratchDir() / "stamped";
  const TriangleMesh world = room();
  writeStream(dir / "raw", std::vector<const TriangleMesh*>(4, &world), ".bin");
  // Names with the pose's time, in an order that is not the file-name order of the indices.
  fs::create_directories(dir / "scans");
  const auto traj = poses(4);
  for (int i = 0; i < 4; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "cloud_%d_%.3f.bin", 9 - i, traj[i].time);
    fs::copy_file(dir / "raw" / ("scan_00" + std::to_string(i) + ".bin"), dir / "scans" / name);
  }
  const auto r = runVoxprm("map --scans " + quoted(dir / "scans") + " --trajectory " +
                           quoted(dir / "raw/traj.txt") +
                           " --window 16 --voxel-size 3 --json --out-dir " + quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["matched_by"], "timestamp");
  const auto timings = readJson(dir / "out/timings.json");
  for (int i = 0; i < 4; ++i) EXPECT_EQ(timings["scans"][i]["pose_index"], i);
  EXPECT_EQ(timings["scans"][0]["file"], "cloud_9_0.000.bin");
}

TEST(MapCli, DerivesTheVoxelSizeFromTheFirstScan) {
  const fs::path dir = scratchDir() / "derived";
  const TriangleMesh world = room();
  writeStream(dir / "scans", std::vector<const TriangleMesh*>(2, &world));
  const auto r = runVoxprm("map --scans " + quoted(dir / "scans") + " --trajectory " +
                           quoted(dir / "scans/traj.txt") + " --window 64 --json --out-dir " +
                           quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report["voxel_size_derived"].get<bool>());
  // Twice the 95th percentile range over 64 voxels, from the first scan's own points.
  const PointCloud first = readPointCloud(dir / "scans/scan_000.ply");
  std::vector<double> ranges;
  for (const auto& p : first.points) ranges.push_back(p.cast<double>().norm());
  std::sort(ranges.begin(), ranges.end());
  const double at = 0.95 * static_cast<double>(ranges.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  const double p95 = ranges[i] + (at - i) * (ranges[i + 1] - ranges[i]);
  EXPECT_DOUBLE_EQ(report["voxel_size"].get<double>(), 2 * p95 / 64);
}

// Bad input: one line naming the file (and line) and the value, exit 2, nothing written.
TEST(MapCli, BadInputIsOneLineWithExitTwoAndNothingWritten) {
  const fs::path base = scratchDir() / "bad";
  const TriangleMesh world = room();
  writeStream(base / "good", std::vector<const TriangleMesh*>(3, &world));
  const fs::path good = base / "good";
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> make;  // makes the scans folder from the good one
    std::string extra;                          // more options
    std::string expect;                         // the message with DIR for the folder
  };
  const std::vector<Case> cases = {
      {"truncated ply",
       [&](const fs::path& d) {
         const std::string b = slurp(d / "scan_001.ply");
         std::ofstream(d / "scan_001.ply", std::ios::binary) << b.substr(0, b.size() - 5);
       },
       "",
       "point cloud file 'DIR/scan_001.ply' is truncated: the 4320 vertices its binary PLY "
       "header declares need at least 51958 bytes, the file has 51953"},
      {"pcd count",
       [&](const fs::path& d) {
         fs::remove(d / "scan_002.ply");
         std::ofstream(d / "scan_002.pcd")
             << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
                "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n";
       },
       "",
       "point cloud file 'DIR/scan_002.pcd' is truncated: its PCD header declares 3 points, the "
       "data has 2"},
      {"bin size",
       [&](const fs::path& d) {
         fs::remove(d / "scan_002.ply");
         std::ofstream(d / "scan_002.bin", std::ios::binary) << std::string(20, '\0');
       },
       "",
       "point cloud file 'DIR/scan_002.bin' has 20 bytes, not a whole number of 16-byte KITTI "
       "records (float32 x, y, z, intensity)"},
      {"infinite",
       [&](const fs::path& d) {
         fs::remove(d / "scan_001.ply");
         std::ofstream(d / "scan_001.pcd")
             << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 inf 3\n";
       },
       "", "DIR/scan_001.pcd:11: point 0 has an infinite coordinate (y = inf)"},
      {"columns",
       [&](const fs::path& d) {
         std::ofstream(d / "traj.txt", std::ios::app) << "0.9 1 2 3 0 0 0\n";
       },
       "",
       "DIR/traj.txt:5: expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got 7: '0.9 1 2 3 0 0 "
       "0'"},
      {"zero quaternion",
       [&](const fs::path& d) {
         std::ofstream(d / "traj.txt", std::ios::app) << "0.9 1 2 3 0 0 0 0\n";
       },
       "", "DIR/traj.txt:5: zero quaternion (qx qy qz qw = 0 0 0 0)"},
      {"more scans than poses",
       [&](const fs::path& d) { fs::copy_file(d / "scan_002.ply", d / "scan_003.ply"); }, "",
       "scan folder 'DIR' has 4 scans, more than the 3 poses of trajectory 'DIR/traj.txt'"},
      {"window", [](const fs::path&) {}, "--window 4", "--window: must be in 8..1024, got 4"},
      {"recentre", [](const fs::path&) {}, "--window 16 --recentre 8",
       "--recentre: must be in 0..7, got 8"},
      {"window count", [](const fs::path&) {}, "--window 8 8",
       "--window: expected N or NX NY NZ, got 2 numbers"},
      {"voxel size", [](const fs::path&) {}, "--voxel-size -1",
       "--voxel-size: must be a positive number (world units), got -1"},
      {"prob hit", [](const fs::path&) {}, "--prob-hit 0.4",
       "--prob-hit: must be in (0.5, 1), got 0.4"},
      {"unknown", [](const fs::path&) {}, "--unknown maybe",
       "--unknown: expected free or occupied, got 'maybe'"},
      {"max range", [](const fs::path&) {}, "--min-range 5 --max-range 2",
       "--max-range: must be a number above --min-range (5), got 2"},
      {"prior extension", [](const fs::path&) {}, "--prior map.txt",
       "cannot read octomap file 'map.txt': unknown extension '.txt' (valid: .bt, .ot)"},
      {"prior missing", [](const fs::path&) {}, "--prior nowhere.bt",
       "cannot read octomap file 'nowhere.bt': no such file"},
      {"window memory", [](const fs::path&) {}, "--window 1024 --max-memory-mb 100",
       "the map's window needs 19.0 GiB (1024 x 1024 x 1024 voxels of 19 bytes), more than the "
       "memory limit of 100.0 MiB"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path d = base / ("case_" + std::to_string(&c - cases.data()));
    fs::copy(good, d);
    c.make(d);
    const fs::path out = d / "out";
    const auto r =
        runVoxprm("map --scans " + quoted(d) + " --trajectory " + quoted(d / "traj.txt") +
                  (c.extra.find("--voxel-size") == std::string::npos ? " --voxel-size 2" : "") +
                  " --every 1 --out-dir " + quoted(out) + " " + c.extra);
    EXPECT_EQ(r.status, 2) << r.err;
    std::string expect = c.expect;
    for (auto at = expect.find("DIR"); at != std::string::npos; at = expect.find("DIR", at))
      expect.replace(at, 3, d.string());
    EXPECT_EQ(r.err.rfind("voxprm: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err, "voxprm: error: " + expect + "\n");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(out)) << "wrote " << out;
  }
}

}  // namespace
}  // namespace voxprm

namespace voxprm {
namespace {

TEST(MapCli, ViewShowsAMapFolderWithItsScansAndTrajectory) {
  const fs::path dir = scratchDir() / "view";
  const TriangleMesh world = room();
  writeStream(dir / "scans", std::vector<const TriangleMesh*>(6, &world));
  auto r = runVoxprm("map --scans " + quoted(dir / "scans") + " --trajectory " +
                     quoted(dir / "scans/traj.txt") + " --window 24 --voxel-size 2 --out-dir " +
                     quoted(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t medial = readPointCloud(dir / "out/medial.ply").points.size();
  ASSERT_GT(medial, 0u);
  std::size_t points = 0;
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "scan_%03d.ply", i);
    points += readPointCloud(dir / "scans" / name).points.size();
  }
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "v.glb") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["map"]["occupied_voxels"], readPointCloud(dir / "out/occupied.ply").points.size());
  EXPECT_EQ(j["map"]["medial_voxels"], medial);
  EXPECT_EQ(j["map"]["poses"], 6);
  EXPECT_EQ(j["map"]["scans_shown"], 6);
  EXPECT_EQ(j["map"]["scan_points"], points);
  EXPECT_EQ(j["path_states"], 6);
  EXPECT_GT(fs::file_size(dir / "v.glb"), 1000u);
  // A point budget keeps whole scans, evenly spaced: 1 in 3 of 6 scans of similar size.
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "w.glb") +
                " --json --max-points " + std::to_string(points / 3 + 1));
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["map"]["scan_stride"], 3);
  EXPECT_EQ(j["map"]["scans_shown"], 2);
  // The scans moved: named, and --scans finds them.
  fs::rename(dir / "scans", dir / "moved");
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "x.glb"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "voxprm: error: view: scan '" + (dir / "scans/scan_000.ply").string() +
                       "' of map folder '" + (dir / "out").string() +
                       "' is missing (give the scans' folder with --scans, or --no-scans)\n");
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "x.glb") + " --scans " +
                quoted(dir / "moved"));
  EXPECT_EQ(r.status, 0) << r.err;
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "y.glb") +
                " --no-scans --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["map"]["scans_shown"], 0);
  // Not a map folder; options of the other kind of input.
  r = runVoxprm("view " + quoted(dir / "moved") + " --glb " + quoted(dir / "z.glb"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "voxprm: error: view: '" + (dir / "moved").string() +
                       "' is neither a .cfg file nor a map folder (no map.json)\n");
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "z.glb") + " --medial");
  EXPECT_EQ(r.err,
            "voxprm: error: --medial: only with a .cfg; a map folder has its medial voxels and "
            "trajectory\n");
  std::ofstream(dir / "out/map.json") << "{\"format\": \"voxprm-map\", \"version\": 2}";
  r = runVoxprm("view " + quoted(dir / "out") + " --glb " + quoted(dir / "z.glb"));
  EXPECT_EQ(r.err, "voxprm: error: " + (dir / "out/map.json").string() +
                       ": key 'version': expected 1, got 2\n");
  EXPECT_FALSE(fs::exists(dir / "z.glb"));
}

}  // namespace
}  // namespace voxprm
