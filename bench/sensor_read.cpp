// Point cloud reading (issue 22): the time to read a 100k-point scan from a file in each format
// the sensor layer reads (median of several runs, the file in the page cache), with the file's
// size. Prints a markdown table (docs/design.md, "Sensor input").
//
//   voxprm_bench_sensor_read [--runs 9] [--points 100000] [--dir /tmp]
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "voxprm/core/file_io.h"
#include "voxprm/core/stats.h"
#include "voxprm/core/timer.h"
#include "voxprm/sensor/point_cloud.h"

namespace {

using namespace voxprm;

std::string plyAscii(const PointCloud& c) {
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\nelement vertex " << c.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\n"
       "end_header\n";
  s.precision(9);
  for (std::size_t i = 0; i < c.points.size(); ++i)
    s << c.points[i].x() << ' ' << c.points[i].y() << ' ' << c.points[i].z() << ' '
      << c.intensity[i] << '\n';
  return s.str();
}

std::string pcdHeader(std::size_t n, const char* data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
         "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
         std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) +
         "\nDATA " + data + "\n";
}

std::string pcdAscii(const PointCloud& c) {
  std::ostringstream s;
  s << pcdHeader(c.points.size(), "ascii");
  s.precision(9);
  for (std::size_t i = 0; i < c.points.size(); ++i)
    s << c.points[i].x() << ' ' << c.points[i].y() << ' ' << c.points[i].z() << ' '
      << c.intensity[i] << '\n';
  return s.str();
}

std::string pcdBinary(const PointCloud& c) {
  std::string s = pcdHeader(c.points.size(), "binary");
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    s.append(reinterpret_cast<const char*>(c.points[i].data()), 12);
    s.append(reinterpret_cast<const char*>(&c.intensity[i]), 4);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 9;
  std::size_t points = 100000;
  std::filesystem::path dir = std::filesystem::temp_directory_path();
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--points")) points = std::strtoull(argv[i + 1], nullptr, 10);
    if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
  }
  // A LIDAR-like scan: points on a sphere shell of radius 1..50 m, intensities in [0, 1].
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1), r(1, 50), in(0, 1);
  PointCloud cloud;
  for (std::size_t i = 0; i < points; ++i) {
    Vec3f d(u(rng), u(rng), u(rng));
    d = d.normalized() * r(rng);
    cloud.points.push_back(d);
    cloud.intensity.push_back(in(rng));
  }
  struct Case {
    const char* name;
    std::string file;
    std::string bytes;
  };
  const std::string tag = std::to_string(::getpid());
  std::vector<Case> cases = {
      {"PLY binary little endian", "scan-" + tag + ".ply",
       encodePointCloud(cloud, PointCloudFormat::ply)},
      {"PLY ascii", "scan-ascii-" + tag + ".ply", plyAscii(cloud)},
      {"PCD binary", "scan-" + tag + ".pcd", pcdBinary(cloud)},
      {"PCD ascii", "scan-ascii-" + tag + ".pcd", pcdAscii(cloud)},
      {"KITTI .bin", "scan-" + tag + ".bin", encodePointCloud(cloud, PointCloudFormat::kitti)},
  };
  std::printf("| format (%zu points) | file size | read (median of %d) | per point |\n", points,
              runs);
  std::printf("|---|---|---|---|\n");
  for (const Case& c : cases) {
    const auto file = dir / c.file;
    writeFileAtomic(file, c.bytes);
    std::vector<double> t;
    for (int k = 0; k < runs; ++k) {
      Stopwatch w;
      const PointCloud got = readPointCloud(file);
      t.push_back(w.seconds());
      if (got.points.size() != points) return 1;
    }
    std::filesystem::remove(file);
    const double med = quantile(t, 0.5);
    std::printf("| %s | %.2f MB | %.2f ms | %.1f ns |\n", c.name, c.bytes.size() / 1e6, med * 1e3,
                med * 1e9 / static_cast<double>(points));
  }
  return 0;
}
