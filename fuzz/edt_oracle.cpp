// Fuzz target: random occupancy -> distanceTransform, checked against a brute-force oracle.
//
// The input chooses the grid shape (1..12 voxels per axis), the metric, the thread count, the
// output form (squared or scaled) and the occupancy bits. The oracle scans every site for every
// voxel (O(voxels x sites), at most 1728^2): the squared Euclidean distance is an exact integer
// and so is the chessboard distance, so the transform must match it exactly (the scaled form
// to float rounding), and the nearest-site index must name a site at that distance. Any
// mismatch aborts, which libFuzzer reports as a crash with the input saved.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "voxprm/voxel/distance.h"

namespace {

[[noreturn]] void mismatch(const char* what, std::size_t voxel, double got, double want) {
  std::fprintf(stderr, "edt_oracle: %s at voxel %zu: got %.9g, want %.9g\n", what, voxel, got,
               want);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const voxprm::Vec3i dims(in.ConsumeIntegralInRange(1, 12), in.ConsumeIntegralInRange(1, 12),
                           in.ConsumeIntegralInRange(1, 12));
  const bool chessboard = in.ConsumeBool();
  const bool squared = in.ConsumeBool();
  const bool want_nearest = in.ConsumeBool();
  const unsigned threads = in.ConsumeIntegralInRange(1u, 3u);
  const float scale = squared ? 1.0f : in.ConsumeFloatingPointInRange(0.001f, 10.0f);
  // Occupancy: one bit per voxel; a density byte first so that sparse grids are common.
  const auto n = static_cast<std::size_t>(dims.prod());
  const std::uint8_t density = in.ConsumeIntegral<std::uint8_t>();
  std::vector<std::uint8_t> flags(n, 0);
  for (std::size_t v = 0; v < n && in.remaining_bytes() > 0; ++v) {
    const std::uint8_t b = in.ConsumeIntegral<std::uint8_t>();
    // Bit 1 set on some voxels that are not sites: site_bits must mask it out.
    flags[v] = static_cast<std::uint8_t>((b < density ? 1 : 0) | (b & 2));
  }

  voxprm::DistanceOptions options;
  options.metric = chessboard ? voxprm::Metric::chessboard : voxprm::Metric::euclidean;
  options.threads = threads;
  options.squared = squared;
  options.scale = scale;
  std::vector<float> out(n, -1.0f);
  std::vector<std::uint32_t> nearest(want_nearest ? n : 0, 0);
  voxprm::distanceTransform(flags, 1, dims, options, out, nearest);

  // Voxel coordinates once, as plain ints: the oracle's inner loop is the target's hot spot.
  std::vector<std::array<int, 3>> at(n);
  for (std::size_t v = 0; v < n; ++v)
    at[v] = {static_cast<int>(v % dims.x()), static_cast<int>((v / dims.x()) % dims.y()),
             static_cast<int>(v / (static_cast<std::size_t>(dims.x()) * dims.y()))};
  auto metric = [&](std::size_t a, std::size_t b) {
    const int dx = std::abs(at[a][0] - at[b][0]), dy = std::abs(at[a][1] - at[b][1]),
              dz = std::abs(at[a][2] - at[b][2]);
    return chessboard ? std::max({dx, dy, dz}) : dx * dx + dy * dy + dz * dz;
  };
  std::vector<std::size_t> sites;
  for (std::size_t v = 0; v < n; ++v)
    if (flags[v] & 1) sites.push_back(v);

  for (std::size_t v = 0; v < n; ++v) {
    int best_voxels = std::numeric_limits<int>::max();
    for (std::size_t s : sites) best_voxels = std::min(best_voxels, metric(v, s));
    const double best = sites.empty() ? std::numeric_limits<double>::infinity() : best_voxels;
    // best is in voxel units: squared Euclidean or chessboard steps.
    double want = best;
    if (!std::isinf(best)) {
      if (chessboard)
        want = squared ? best * best : best * scale;
      else
        want = squared ? best : std::sqrt(best) * scale;
    }
    const double got = out[v];
    if (std::isinf(want)) {
      if (!std::isinf(got) || got < 0) mismatch("distance (no site)", v, got, want);
    } else if (std::abs(got - want) > 1e-6 * std::max(1.0, want)) {
      mismatch("distance", v, got, want);
    }
    if (want_nearest) {
      const std::uint32_t s = nearest[v];
      if (sites.empty()) {
        if (s != voxprm::kNoVoxel) mismatch("nearest (no site)", v, s, voxprm::kNoVoxel);
      } else {
        if (s >= n || !(flags[s] & 1)) mismatch("nearest is not a site", v, s, -1);
        if (metric(v, s) != best_voxels)
          mismatch("nearest site's distance", v, metric(v, s), best_voxels);
      }
    }
  }
  return 0;
}
