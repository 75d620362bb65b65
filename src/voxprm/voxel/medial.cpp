// Medial voxels as relaxed local maxima of the distance field (the design report's definition:
// a voxel is kept when at most k of its 26 neighbours are at least as far from obstacles).
// One pass over the grid. Interior voxels of a row first count their 6 face neighbours
// branch-free, one offset at a time over the whole row (vectorized; the row and its neighbour
// rows stay in cache); only voxels with at most k uphill face neighbours (ridges and peaks, a
// small minority) look at the other 20, stopping at k + 1 hits. Voxels on the grid's faces check
// bounds.
#include "voxprm/voxel/medial.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"
#include "voxprm/voxel/grid.h"

namespace voxprm {

std::size_t markMedial(std::span<const float> distance, const Vec3i& dims, int relaxation,
                       std::span<std::uint8_t> flags, unsigned threads) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t n =
      static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  VOXPRM_DEMAND(distance.size() == n && flags.size() == n, "one distance and flag per voxel");
  VOXPRM_DEMAND(kRelaxationRange.contains(relaxation), "relaxation must be in 0..26");
  const std::ptrdiff_t sy = nx, sz = static_cast<std::ptrdiff_t>(nx) * ny;
  // Face neighbours first: they are the likeliest to be uphill, so the early exit comes sooner.
  struct Off {
    int di, dj, dk;
  };
  std::vector<Off> offs;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (std::abs(di) + std::abs(dj) + std::abs(dk) == 1) offs.push_back({di, dj, dk});
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (std::abs(di) + std::abs(dj) + std::abs(dk) > 1) offs.push_back({di, dj, dk});
  std::ptrdiff_t delta[26];
  for (int o = 0; o < 26; ++o) delta[o] = offs[o].dk * sz + offs[o].dj * sy + offs[o].di;

  const float* D = distance.data();
  std::uint8_t* F = flags.data();
  threads = resolveThreads(threads);
  std::vector<std::size_t> counts(threads, 0);
  parallelBlocks(
      static_cast<std::size_t>(nz), threads,
      [&](std::size_t k_begin, std::size_t k_end, unsigned t) {
        std::size_t count = 0;
        std::vector<std::int32_t> uphill_row(static_cast<std::size_t>(nx));
        // Border voxels (and everything in thin grids): neighbour by neighbour with
        // bounds checks.
        auto scalar = [&](int i, int j, int k) -> bool {
          const std::ptrdiff_t v = k * sz + j * sy + i;
          const float d = D[v];
          if (!(d > 0.0f) || d == std::numeric_limits<float>::infinity()) return false;
          int uphill = 0;
          for (int o = 0; o < 26 && uphill <= relaxation; ++o) {
            const int a = i + offs[o].di, b = j + offs[o].dj, c = k + offs[o].dk;
            if (a < 0 || a >= nx || b < 0 || b >= ny || c < 0 || c >= nz) continue;
            uphill += D[v + delta[o]] >= d;
          }
          return uphill <= relaxation;
        };
        auto set = [&](std::ptrdiff_t v, bool medial) {
          if (medial) {
            F[v] |= kVoxelMedial;
            ++count;
          } else {
            F[v] &= static_cast<std::uint8_t>(~kVoxelMedial);
          }
        };
        for (int k = static_cast<int>(k_begin); k < static_cast<int>(k_end); ++k)
          for (int j = 0; j < ny; ++j) {
            const std::ptrdiff_t row = k * sz + j * sy;
            const bool inner_row = k > 0 && k < nz - 1 && j > 0 && j < ny - 1 && nx > 2;
            if (!inner_row) {
              for (int i = 0; i < nx; ++i) set(row + i, scalar(i, j, k));
              continue;
            }
            // Interior of the row: count the 6 face neighbours branch-free, one offset at a time
            // over the whole row (vectorized); in a smooth field most voxels already have more than
            // k of those uphill. The few that do not check the other 20 with an early exit.
            const float* d = D + row + 1;
            std::int32_t* up = uphill_row.data();
            const int m = nx - 2;
            for (int i = 0; i < m; ++i) up[i] = 0;
            for (int o = 0; o < 6; ++o) {
              const float* n = d + delta[o];
              for (int i = 0; i < m; ++i) up[i] += n[i] >= d[i] ? 1 : 0;
            }
            set(row, scalar(0, j, k));
            for (int i = 0; i < m; ++i) {
              const float x = d[i];
              bool medial = false;
              if (up[i] <= relaxation && x > 0.0f && x != std::numeric_limits<float>::infinity()) {
                int uphill = up[i];
                for (int o = 6; o < 26 && uphill <= relaxation; ++o) uphill += d[i + delta[o]] >= x;
                medial = uphill <= relaxation;
              }
              set(row + 1 + i, medial);
            }
            set(row + nx - 1, scalar(nx - 1, j, k));
          }
        counts[t] = count;
      });
  std::size_t total = 0;
  for (auto c : counts) total += c;
  return total;
}

}  // namespace voxprm
