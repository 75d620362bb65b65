// LIDAR simulator (sensor/lidar_sim.h): rays per second of a default scan (32 beams x 1024
// azimuth steps) for each Embree query kind (single rays, a stream per 1024-ray chunk, packets
// of 8 and 16) on 1 and 2 threads, from the poses of the bundled plan in Apartment's and
// Twistycool's worlds (the sensor at the robot's reference point, turned as the robot), and the
// scene's build time. items_per_second is rays per wall second (UseRealTime, so that the 2-thread
// runs count their workers); Mrays/cpu_s is millions of rays per CPU second of the process (all
// threads), which other load on the machine does not inflate.
//
//   voxprm_bench_lidar_sim [--benchmark_filter=Scan] [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <time.h>

#include <filesystem>
#include <string>
#include <vector>

#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sensor/lidar_sim.h"

namespace {

using namespace voxprm;

/// CPU seconds of the whole process (every thread).
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct World {
  std::string name;
  TriangleMesh mesh;
  std::vector<Pose> poses;
};

const World& world(std::int64_t i) {
  static const std::vector<World> worlds = [] {
    const std::filesystem::path data = VOXPRM_DATA_DIR "/omplapp";
    std::vector<World> w;
    for (const char* name : {"Apartment", "Twistycool"}) {
      Problem pb = loadProblem(data / (std::string(name) + ".cfg"));
      w.push_back({name, std::move(pb.world), readPath(data / (std::string(name) + ".path"))});
    }
    return w;
  }();
  return worlds.at(static_cast<std::size_t>(i));
}

constexpr const char* kQueryNames[] = {"single", "stream", "packet8", "packet16"};

void BM_Scan(benchmark::State& state) {
  const World& w = world(state.range(0));
  const auto query = static_cast<RayQuery>(state.range(1));
  const auto threads = static_cast<unsigned>(state.range(2));
  const LidarSimulator sim(w.mesh, LidarModel{}, LidarCasting{threads, query});
  Rng rng(1);
  std::size_t i = 0, returns = 0, scans = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    const LidarScan scan = sim.scan(w.poses[i++ % w.poses.size()], rng);
    returns += scan.returns;
    ++scans;
    benchmark::DoNotOptimize(scan.points.data());
  }
  const double cpu = processCpuSeconds() - cpu0;
  const double rays = static_cast<double>(state.iterations()) * sim.rayCount();
  state.SetItemsProcessed(static_cast<std::int64_t>(rays));
  // Rays per CPU second of all threads: the work, whatever else runs on the machine.
  state.counters["Mrays/cpu_s"] = rays / cpu * 1e-6;
  state.counters["returns/scan"] = static_cast<double>(returns) / static_cast<double>(scans);
  state.SetLabel(w.name + " " + kQueryNames[state.range(1)] + " " + std::to_string(threads) +
                 "t, " + std::to_string(sim.triangles()) + " triangles");
}
BENCHMARK(BM_Scan)
    ->ArgNames({"world", "query", "threads"})
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_BuildScene(benchmark::State& state) {
  const World& w = world(state.range(0));
  for (auto _ : state) {
    const LidarSimulator sim(w.mesh, LidarModel{});
    benchmark::DoNotOptimize(sim.triangles());
  }
  state.SetLabel(w.name + ", " + std::to_string(w.mesh.size()) + " triangles");
}
BENCHMARK(BM_BuildScene)
    ->ArgName("world")
    ->DenseRange(0, 1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
