// IncrementalEdt against DynamicEDT3D (Lau, Sprunk and Burgard, RAS 2013; Debian's
// libdynamicedt3d-dev) fed the same occupancy changes, like for like: no truncation (or the same
// squared truncation), no window shifts. A box of n^3 voxels gets 100 random boxes of sites, then
// 30 updates each adding an 8 x 8 patch of sites and removing another. Prints the first update's
// time, the median update of each, their ratio, and how many voxels' squared distances differ.
// Usage: voxprm_bench_incremental_vs_dynamicedt3d [truncation=0] [patch=8] [n=128]
#include <dynamicEDT3D/dynamicEDT3D.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "voxprm/voxel/incremental_edt.h"

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace voxprm;
  const unsigned T = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 0;
  const int patch = argc > 2 ? std::atoi(argv[2]) : 8;
  const int n = argc > 3 ? std::atoi(argv[3]) : 128;
  IncrementalEdt edt(Vec3i(n, n, n), {.truncation = T});
  DynamicEDT3D dyn(T > 0 ? static_cast<int>(T * T) : 1 << 30);
  dyn.initializeEmpty(n, n, n, true);
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> u(0, n - 1);
  for (int b = 0; b < 100; ++b) {
    const int x = u(rng), y = u(rng), z = u(rng), s = 4 + u(rng) % 12;
    for (int k = z; k < std::min(n, z + s); ++k)
      for (int j = y; j < std::min(n, y + s); ++j)
        for (int i = x; i < std::min(n, x + s); ++i) {
          edt.setSite({i, j, k}, true);
          dyn.occupyCell(i, j, k);
        }
  }
  double t0 = now();
  (void)edt.update();
  double t1 = now();
  dyn.update(true);
  double t2 = now();
  std::printf("first update: IncrementalEdt %.3f s, DynamicEDT3D %.3f s\n", t1 - t0, t2 - t1);
  std::vector<double> ours, theirs;
  long differing = 0;
  const long clip = T > 0 ? static_cast<long>(T) * T : -1;
  for (int s = 0; s < 30; ++s) {
    const int x = u(rng), y = u(rng), z = u(rng), x2 = u(rng), y2 = u(rng), z2 = u(rng);
    for (int j = 0; j < patch; ++j)
      for (int i = 0; i < patch; ++i) {
        const int X = std::min(n - 1, x + i), Y = std::min(n - 1, y + j);
        edt.setSite({X, Y, z}, true);
        dyn.occupyCell(X, Y, z);
        const int X2 = std::min(n - 1, x2 + i), Z2 = std::min(n - 1, z2 + j);
        edt.setSite({X2, y2, Z2}, false);
        dyn.clearCell(X2, y2, Z2);
      }
    t0 = now();
    (void)edt.update();
    t1 = now();
    dyn.update(true);
    t2 = now();
    ours.push_back(t1 - t0);
    theirs.push_back(t2 - t1);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const long e = edt.squared({i, j, k});
          const long f = dyn.getSQCellDistance(i, j, k);
          if (e == static_cast<long>(kNoSiteSquared) || (clip >= 0 && e >= clip && f >= clip))
            continue;
          differing += e != f ? 1 : 0;
        }
  }
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  std::printf(
      "n=%d truncation=%u: median update IncrementalEdt %.4f s, DynamicEDT3D %.4f s "
      "(%.1fx); voxels differing over the 30 updates: %ld\n",
      n, T, ours[15], theirs[15], theirs[15] / ours[15], differing);
  return 0;
}
