// Nearest neighbours over the SE(3) metric: the kd-tree with the rotation bound
// (planning/nearest_neighbors.h) against a linear scan, k = 10, uniform poses in a box shaped
// like Easy's bounds. Shows that the query cost grows sub-linearly with the roadmap size.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "voxprm/core/rng.h"
#include "voxprm/planning/nearest_neighbors.h"

namespace {

using namespace voxprm;

const Aabb kBox{Vec3(14.5, -24.3, -504.9), Vec3(458.0, 321.3, -72.9)};  // Easy.cfg volume

std::vector<Pose> poses(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Pose> out(n);
  for (auto& x : out) x = Pose{rng.inBox(kBox), rng.rotation()};
  return out;
}

void BM_KdTreeNearest10(benchmark::State& state) {
  const Se3Space space(kBox);
  Se3NearestNeighbors nn(space);
  for (const auto& x : poses(static_cast<std::size_t>(state.range(0)), 1)) nn.add(x);
  const auto queries = poses(1024, 2);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nn.nearest(queries[i++ & 1023], 10));
}
BENCHMARK(BM_KdTreeNearest10)->RangeMultiplier(10)->Range(1000, 100000);

void BM_LinearScanNearest10(benchmark::State& state) {
  const Se3Space space(kBox);
  const auto data = poses(static_cast<std::size_t>(state.range(0)), 1);
  const auto queries = poses(1024, 2);
  std::vector<Neighbor> all(data.size());
  std::size_t qi = 0;
  for (auto _ : state) {
    const Pose& q = queries[qi++ & 1023];
    for (std::size_t i = 0; i < data.size(); ++i)
      all[i] = {static_cast<std::uint32_t>(i), space.distance(q, data[i])};
    std::partial_sort(all.begin(), all.begin() + 10, all.end());
    benchmark::DoNotOptimize(all.data());
  }
}
BENCHMARK(BM_LinearScanNearest10)->RangeMultiplier(10)->Range(1000, 100000);

void BM_KdTreeInsert(benchmark::State& state) {
  const Se3Space space(kBox);
  const auto data = poses(static_cast<std::size_t>(state.range(0)), 3);
  for (auto _ : state) {
    Se3NearestNeighbors nn(space);
    for (const auto& x : data) nn.add(x);
    benchmark::DoNotOptimize(nn.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_KdTreeInsert)->Arg(100000);

}  // namespace

BENCHMARK_MAIN();
