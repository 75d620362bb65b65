// Collision checks per second on each bundled OMPL.app problem: MeshChecker::isValid on
// uniform random poses in the problem's bounds (uniform rotations), 1 and 2 threads sharing one
// checker, checkMotion on random short motions, and FCL distance (clearance) at valid poses.
// Medians over repetitions.
//
//   voxprm_bench_collision_rate --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "voxprm/collision/mesh_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

constexpr std::size_t kPool = 4096;  // poses per thread, cycled

struct Loaded {
  Problem problem;
  std::unique_ptr<MeshChecker> checker;
  std::vector<std::vector<Pose>> poses;  // per thread
  double valid_fraction{0};
};

std::unique_ptr<Loaded> load(const std::string& name) {
  auto l = std::make_unique<Loaded>();
  l->problem = loadProblem(std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp" / (name + ".cfg"));
  l->checker = std::make_unique<MeshChecker>(l->problem.robot, l->problem.world,
                                             Se3Space(l->problem.bounds));
  const Rng root(12345);
  std::size_t valid = 0;
  for (unsigned t = 0; t < 2; ++t) {
    Rng rng = root.fork(t);
    auto& pool = l->poses.emplace_back(kPool);
    for (auto& x : pool) {
      x = Pose{rng.inBox(l->problem.bounds), rng.rotation()};
      valid += l->checker->isValid(x);
    }
  }
  l->valid_fraction = static_cast<double>(valid) / (2 * kPool);
  return l;
}

void stateChecks(benchmark::State& state, const Loaded* l) {
  const auto& pool = l->poses[static_cast<std::size_t>(state.thread_index()) % l->poses.size()];
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(l->checker->isValid(pool[i]));
    if (++i == pool.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  // Per-problem constants: averaged over threads so that they are not summed.
  constexpr auto kAvg = benchmark::Counter::kAvgThreads;
  state.counters["valid_fraction"] = benchmark::Counter(l->valid_fraction, kAvg);
  state.counters["robot_tris"] =
      benchmark::Counter(static_cast<double>(l->problem.robot.size()), kAvg);
  state.counters["world_tris"] =
      benchmark::Counter(static_cast<double>(l->problem.world.size()), kAvg);
}

// Motions from a random pose to a pose 5 segment lengths away (translation and rotation).
void motionChecks(benchmark::State& state, const Loaded* l) {
  const auto& pool = l->poses[static_cast<std::size_t>(state.thread_index()) % l->poses.size()];
  const Se3Space& space = l->checker->space();
  std::size_t i = 0;
  const std::uint64_t before = l->checker->counters().state_checks;
  for (auto _ : state) {
    const Pose& a = pool[i];
    const Pose& c = pool[(i + 1) % pool.size()];
    const double d = space.distance(a, c);
    const Pose b = space.interpolate(a, c, std::min(1.0, 5 * space.translationSegment() / d));
    benchmark::DoNotOptimize(l->checker->checkMotion(a, b));
    if (++i == pool.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["states_per_motion"] = benchmark::Counter(
      static_cast<double>(l->checker->counters().state_checks - before) / state.iterations());
}

// FCL distance (MeshChecker::clearance) at the pool's valid poses: what a distance-based
// motion certificate would pay per query, against isValid's cost.
void clearanceQueries(benchmark::State& state, const Loaded* l) {
  std::vector<Pose> valid;
  for (const Pose& x : l->poses[0])
    if (l->checker->isValid(x)) valid.push_back(x);
  if (valid.empty()) {
    state.SkipWithError("no valid pose in the pool");
    return;
  }
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const double d = l->checker->clearance(valid[i]);
    sum += d;
    benchmark::DoNotOptimize(d);
    if (++i == valid.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["mean_clearance"] = benchmark::Counter(sum / state.iterations());
  state.counters["translation_segment"] =
      benchmark::Counter(l->checker->space().translationSegment());
}

}  // namespace
}  // namespace voxprm

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::vector<std::unique_ptr<voxprm::Loaded>> problems;
  for (const char* name : {"Easy", "Twistycool", "cubicles", "bugtrap", "alpha-1.5", "Apartment"}) {
    problems.push_back(voxprm::load(name));
    const voxprm::Loaded* l = problems.back().get();
    benchmark::RegisterBenchmark((std::string("isValid/") + name).c_str(), voxprm::stateChecks, l)
        ->Threads(1)
        ->Threads(2)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("checkMotion/") + name).c_str(), voxprm::motionChecks,
                                 l)
        ->Threads(1)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("clearance/") + name).c_str(),
                                 voxprm::clearanceQueries, l)
        ->Threads(1)
        ->UseRealTime();
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
