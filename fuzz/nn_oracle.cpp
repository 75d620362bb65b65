// Fuzz target: random poses -> Se3NearestNeighbors (k-nearest and radius queries), checked
// against a brute-force scan of every pose with the same Se3Space::distance.
//
// The input is a script: weights, leaf size, then a stream of operations (add a pose, query
// k-nearest, query a radius, clear). Positions are drawn on a coarse lattice from single bytes
// so that duplicates and equal coordinates on an axis (median splits of identical values) are
// common; rotations come from four bytes. Results must equal the scan's (distance, index)-ordered
// list exactly: the tree computes the same distances, it may only skip poses the bound proves
// farther. Any difference aborts (libFuzzer saves the input).
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "voxprm/planning/nearest_neighbors.h"

namespace {

voxprm::Pose consumePose(FuzzedDataProvider& in) {
  voxprm::Pose x;
  for (int a = 0; a < 3; ++a)  // lattice of step 0.25 over [-8, 8)
    x.p[a] = (static_cast<int>(in.ConsumeIntegral<std::uint8_t>()) - 128) / 16.0;
  voxprm::Quat q(in.ConsumeIntegral<std::int8_t>(), in.ConsumeIntegral<std::int8_t>(),
                 in.ConsumeIntegral<std::int8_t>(), in.ConsumeIntegral<std::int8_t>());
  if (q.norm() == 0.0) q = voxprm::Quat::Identity();
  x.q = q.normalized();
  return x;
}

void check(const std::vector<voxprm::Neighbor>& got, std::vector<voxprm::Neighbor> want,
           const char* what) {
  std::sort(want.begin(), want.end());
  if (got == want) return;
  std::fprintf(stderr, "nn_oracle: %s: %zu results, brute force %zu\n", what, got.size(),
               want.size());
  for (std::size_t i = 0; i < std::max(got.size(), want.size()); ++i)
    std::fprintf(stderr, "  %zu: got %d %.17g | want %d %.17g\n", i,
                 i < got.size() ? static_cast<int>(got[i].index) : -1,
                 i < got.size() ? got[i].distance : 0.0,
                 i < want.size() ? static_cast<int>(want[i].index) : -1,
                 i < want.size() ? want[i].distance : 0.0);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  voxprm::Aabb bounds;
  bounds.min = voxprm::Vec3::Constant(-8.0);
  bounds.max = voxprm::Vec3::Constant(8.0);
  // Weights from 1/8 to 8: the rotation term can dominate, which the bound must survive.
  const voxprm::Se3Weights weights{in.ConsumeIntegralInRange(1, 64) / 8.0,
                                   in.ConsumeIntegralInRange(0, 64) / 8.0};
  const voxprm::Se3Space space(bounds, weights);
  const std::size_t leaf_size = in.ConsumeIntegralInRange<std::size_t>(2, 9);
  voxprm::Se3NearestNeighbors nn(space, leaf_size);
  std::vector<voxprm::Pose> poses;

  while (in.remaining_bytes() > 0) {
    const int op = in.ConsumeIntegralInRange(0, 15);
    if (op < 10) {  // mostly additions, so that trees grow deep
      poses.push_back(consumePose(in));
      nn.add(poses.back());
      if (nn.size() != poses.size()) std::abort();
    } else if (op < 13) {
      const voxprm::Pose q = consumePose(in);
      const std::size_t k = in.ConsumeIntegralInRange<std::size_t>(0, 20);
      std::vector<voxprm::Neighbor> all;
      for (std::size_t i = 0; i < poses.size(); ++i)
        all.push_back({static_cast<std::uint32_t>(i), space.distance(q, poses[i])});
      std::sort(all.begin(), all.end());
      all.resize(std::min(k, all.size()));
      check(nn.nearest(q, k), all, "nearest");
    } else if (op < 15) {
      const voxprm::Pose q = consumePose(in);
      const double radius = in.ConsumeIntegralInRange(0, 255) / 16.0;
      std::vector<voxprm::Neighbor> within;
      for (std::size_t i = 0; i < poses.size(); ++i) {
        const double d = space.distance(q, poses[i]);
        if (d <= radius) within.push_back({static_cast<std::uint32_t>(i), d});
      }
      check(nn.withinRadius(q, radius), within, "withinRadius");
    } else {
      nn.clear();
      poses.clear();
      if (nn.size() != 0) std::abort();
    }
  }
  return 0;
}
