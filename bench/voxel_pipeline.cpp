// Voxel pipeline benchmark (a plain driver, not Google Benchmark): on the bundled OMPL.app
// worlds and on synthetic worlds, at several resolutions, times voxelize (+ solid fill), the
// Euclidean distance transform (1 and 2 threads), the medial pass and the whole buildVoxelMap;
// reports medians, nanoseconds per voxel and bytes per voxel (the buffers, and the measured peak
// resident set growth). 'cpu' is the process CPU time of buildVoxelMap (all threads): on a busy
// machine it shows the work when wall-clock times are inflated by other processes. Columns:
// seconds (medians) of voxelize, fill (solid fill + border), edt_1t (the EDT alone, 1 thread, on
// a warm buffer), edt (the pipeline's distance stage, --threads, first touch of its buffer
// included), medial (medial pass + max clearance), total (buildVoxelMap), cpu (its process CPU
// time); nanoseconds per voxel of edt, total, and of the 1-thread EDT's CPU time (1t_cpu); bytes
// per voxel of the buffers and of the measured peak RSS growth during buildVoxelMap. With --scipy
// it writes the occupancy as .npy, runs bench/scipy_edt.py (scipy.ndimage.distance_transform_edt on
// the same grid, median of several runs), checks that the distances agree, and prints the speed
// ratio measured in the same run.
//
//   voxprm_bench_voxel_pipeline [--sizes 128,256,512] [--runs 5] [--threads 2]
//       [--worlds Easy,cubicles,Apartment,soup,boxes] [--scipy 128,256] [--scipy-runs 3]
//       [--python /usr/bin/python3] [--scratch /tmp/voxprm_bench]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "voxprm/core/file_io.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/rng.h"
#include "voxprm/core/timer.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/viz/npy.h"
#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/huge_pages.h"
#include "voxprm/voxel/voxel_map.h"
#include "voxprm/voxel/voxelize.h"

namespace voxprm {
namespace {

struct Args {
  std::vector<int> sizes{128, 256, 512};
  std::vector<std::string> worlds{"Easy", "cubicles", "Apartment", "soup", "boxes"};
  std::vector<int> scipy_sizes;
  int runs{5};
  int scipy_runs{3};
  unsigned threads{2};
  std::string python{"/usr/bin/python3"};
  std::filesystem::path scratch{std::filesystem::temp_directory_path() / "voxprm_bench"};
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Resets the peak RSS counter (Linux >= 4.0); returns false when not supported.
bool resetPeakRss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}

struct World {
  std::string name;
  TriangleMesh mesh;
  Aabb box;
};

World makeWorld(const std::string& name) {
  World w{name, {}, {}};
  if (name == "soup" || name == "boxes") {
    // Synthetic worlds in the unit cube (so that N means N^3 voxels).
    Rng rng(2026);
    w.box.min = Vec3::Zero();
    w.box.max = Vec3::Ones();
    if (name == "soup") {  // worst case for voxelization: 200k random triangles up to 0.03
      for (int t = 0; t < 200000; ++t) {
        const auto u = static_cast<std::uint32_t>(w.mesh.vertices.size());
        const Vec3 a = rng.inBox(w.box);
        w.mesh.vertices.push_back(a);
        for (int c = 0; c < 2; ++c)
          w.mesh.vertices.push_back(
              a + 0.03 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
        w.mesh.triangles.push_back({u, u + 1, u + 2});
      }
    } else {  // 40 random boxes: a cheap voxelization, a typical distance field
      for (int b = 0; b < 40; ++b) {
        const Vec3 lo = rng.inBox(w.box);
        w.mesh.append(makeBox(
            lo, lo + Vec3(rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2))));
      }
    }
    return w;
  }
  const auto loaded =
      loadMesh(std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp" / (name + "_env.dae"));
  w.mesh = loaded.mesh;
  w.box = w.mesh.bounds();
  return w;
}

struct ScipyResult {
  bool ok{false};
  double median_s{0};
  double max_abs_diff{0};
};

ScipyResult runScipy(const Args& args, const VoxelMap& map, const std::string& stem) {
  std::filesystem::create_directories(args.scratch);
  const auto occ = args.scratch / (stem + "_occupancy.npy");
  const auto dist = args.scratch / (stem + "_distance.npy");
  writeOccupancyNpy(occ, map);
  // Our distances in voxel units, for the comparison.
  std::vector<float> d(map.distance().begin(), map.distance().end());
  const float inv = static_cast<float>(1.0 / map.voxelSize());
  for (float& x : d) x *= inv;
  writeFileAtomic(dist, npyBytes(d, npyShape(map.grid())));
  const std::string script = std::string(VOXPRM_DATA_DIR) + "/../bench/scipy_edt.py";
  const std::string cmd = args.python + " '" + script + "' '" + occ.string() + "' '" +
                          dist.string() + "' --runs " + std::to_string(args.scipy_runs);
  ScipyResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  if (pclose(pipe) != 0) {
    std::cerr << "scipy_edt.py failed: " << out << "\n";
    return r;
  }
  const auto j = nlohmann::json::parse(out);
  r.ok = j["agree"].get<bool>();
  r.median_s = j["median_s"].get<double>();
  r.max_abs_diff = j["max_abs_diff"].get<double>();
  std::filesystem::remove(occ);
  std::filesystem::remove(dist);
  return r;
}

int run(const Args& args) {
  std::printf("%-10s %-16s %11s | %9s %9s %9s %9s %9s %9s %9s | %7s %7s %7s | %5s %7s\n", "world",
              "grid", "voxels", "voxelize", "fill", "edt_1t", "edt", "medial", "total", "cpu",
              "edt_ns", "all_ns", "1t_cpu", "B/vox", "peakB/v");
  for (const std::string& name : args.worlds) {
    const World w = makeWorld(name);
    for (int size : args.sizes) {
      VoxelConfig cfg;
      cfg.cells_longest_axis = size;
      cfg.threads = args.threads;
      std::vector<double> vox, fill, edt, edt1, edt1_cpu, med, total, peak, cpu;
      VoxelMapStats st;
      GridGeometry grid = voxelGridFor(w.box, cfg);
      std::vector<float, HugePageAllocator<float>> out(grid.voxelCount());
      for (int r = 0; r < args.runs; ++r) {
        const bool reset = resetPeakRss();
        const std::uint64_t before = currentRssBytes();
        const std::clock_t c0 = std::clock();
        const VoxelMap map = buildVoxelMap(w.mesh, w.box, cfg);
        cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
        if (reset) peak.push_back(static_cast<double>(peakRssBytes() - before));
        st = map.stats();
        vox.push_back(st.voxelize_s);
        fill.push_back(st.fill_s);
        edt.push_back(st.distance_s);
        med.push_back(st.medial_s);
        total.push_back(st.total_s);
        // The EDT alone on one thread, on the same occupancy.
        Stopwatch sw;
        const std::clock_t e0 = std::clock();
        distanceTransform(map.flags(), kVoxelOccupied, grid.dims(), {.threads = 1}, out);
        edt1.push_back(sw.seconds());
        edt1_cpu.push_back(static_cast<double>(std::clock() - e0) / CLOCKS_PER_SEC);
        const bool scipy_here =
            r == 0 && std::find(args.scipy_sizes.begin(), args.scipy_sizes.end(), size) !=
                          args.scipy_sizes.end();
        if (scipy_here) {
          // Our EDT timed again right before scipy, same grid, same process.
          std::vector<double> ours;
          for (int k = 0; k < args.runs; ++k) {
            Stopwatch s2;
            distanceTransform(map.flags(), kVoxelOccupied, grid.dims(), {.threads = args.threads},
                              out);
            ours.push_back(s2.seconds());
          }
          const ScipyResult sr = runScipy(args, map, name + "_" + std::to_string(size));
          std::printf(
              "  scipy %s %s: scipy.ndimage.distance_transform_edt median %.3f s, voxprm EDT "
              "median %.4f s (%u threads): %.0fx faster; max |difference| %.2g voxel (%s)\n",
              name.c_str(), grid.dimsString().c_str(), sr.median_s, median(ours), args.threads,
              sr.median_s / median(ours), sr.max_abs_diff, sr.ok ? "agree" : "DISAGREE");
        }
      }
      const double n = static_cast<double>(grid.voxelCount());
      std::printf(
          "%-10s %-16s %11zu | %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f | %7.2f %7.2f %7.2f | "
          "%5.1f %7.2f\n",
          name.c_str(), grid.dimsString().c_str(), grid.voxelCount(), median(vox), median(fill),
          median(edt1), median(edt), median(med), median(total), median(cpu), 1e9 * median(edt) / n,
          1e9 * median(total) / n, 1e9 * median(edt1_cpu) / n,
          static_cast<double>(st.buffer_bytes) / n, peak.empty() ? 0.0 : median(peak) / n);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace voxprm

int main(int argc, char** argv) {
  voxprm::Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--sizes") {
      args.sizes.clear();
      for (const auto& s : voxprm::split(next())) args.sizes.push_back(std::stoi(s));
    } else if (a == "--worlds") {
      args.worlds = voxprm::split(next());
    } else if (a == "--scipy") {
      for (const auto& s : voxprm::split(next())) args.scipy_sizes.push_back(std::stoi(s));
    } else if (a == "--runs") {
      args.runs = std::stoi(next());
    } else if (a == "--scipy-runs") {
      args.scipy_runs = std::stoi(next());
    } else if (a == "--threads") {
      args.threads = static_cast<unsigned>(std::stoi(next()));
    } else if (a == "--python") {
      args.python = next();
    } else if (a == "--scratch") {
      args.scratch = next();
    } else {
      std::cerr << "unknown argument " << a << " (see the comment at the top of the source)\n";
      return 2;
    }
  }
  try {
    return voxprm::run(args);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
