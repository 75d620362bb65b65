// Distance transforms.
//
// Euclidean: Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions", Theory of
// Computing 8, 2012. The squared Euclidean distance transform is separable:
//   D(i,j,k) = min_k' [ (k-k')^2 + min_j' [ (j-j')^2 + min_i' [ (i-i')^2 + f(i',j',k') ] ] ]
// with f = 0 at sites and +inf elsewhere. The innermost (x) pass is a two-sweep 1D distance; the
// y and z passes compute, per line, the lower envelope of the parabolas (q - q')^2 + g(q') in
// O(n) (FH Algorithm 1). Every value is an integer below 2^24, and the envelope's intersection
// comparisons are done cross-multiplied in double (exact below 2^53), so the result is exact,
// not just close; each parabola's first integer abscissa is floor(z) + 1 of a double quotient,
// exact because a non-integer z = a / b with b <= 2^13 is at least 2^-13 from any integer.
// Nearest-site indices ride along: the parabola that wins at q carries the site that produced
// its value in the previous pass.
// Memory: in place in the output floats; the y and z passes gather (transpose) blocks of kBlock
// adjacent x columns into per-thread scratch lines (a cache line per grid row instead of one
// float per row), run the 1D envelopes on the contiguous lines, and scatter back. The x and y
// passes run fused per z slab (the slab stays in cache), the z pass per y row; both parallel,
// each line's result independent of the partition. Time O(voxels).
//
// Chessboard: Rosenfeld & Pfaltz, "Sequential operations in digital picture processing", JACM
// 13, 1966: a forward raster pass over the 13 already-visited neighbours and a backward pass over
// the other 13, each taking min(d(n) + 1), give the exact 26-neighbour (max-norm) distance, the
// field a 26-neighbour BFS from the sites computes: any shortest 26-path can be reordered into a
// part monotone in the forward raster order followed by one monotone in the backward order.
#include "voxprm/voxel/distance.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"

namespace voxprm {

std::string_view metricName(Metric metric) {
  return metric == Metric::euclidean ? "euclidean" : "chessboard";
}

Metric parseMetric(std::string_view name) {
  if (name == "euclidean") return Metric::euclidean;
  if (name == "chessboard") return Metric::chessboard;
  throw InputError("unknown metric '" + std::string(name) + "' (expected euclidean or chessboard)");
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kBlock = 16;  // x columns per gathered block: one 64-byte cache line of floats

struct Scratch {
  explicit Scratch(int n, bool feat)
      : ld(n + 16 + (n % 16 ? 16 - n % 16 : 0)),
        col(static_cast<std::size_t>(ld) * kBlock),
        featcol(feat ? static_cast<std::size_t>(ld) * kBlock : 0),
        v(static_cast<std::size_t>(n)),
        vd(static_cast<std::size_t>(n)),
        F(static_cast<std::size_t>(n)),
        fv(static_cast<std::size_t>(n)),
        start(static_cast<std::size_t>(n) + 1),
        fe(feat ? static_cast<std::size_t>(n) : 0) {}
  int ld;  // line stride in the scratch: n rounded up to 16, plus 16 against cache-set aliasing
  std::vector<float> col;  // kBlock lines of n values each, line b at b * ld
  std::vector<std::uint32_t> featcol;
  std::vector<int> v;      // envelope: the site q' of each parabola
  std::vector<double> vd;  // the same as double
  std::vector<double> F;   // g(q') + q'^2
  std::vector<float> fv;   // g(q')
  std::vector<int> start;  // first q at which each parabola is the lowest
  std::vector<std::uint32_t> fe;
};

struct Finish {
  bool squared;
  float scale;
};

// Lower envelope of the parabolas (q - q')^2 + d[q'] over one contiguous line, in place.
template <bool kFeat, bool kFinal>
void envelope(float* d, std::uint32_t* feat, int n, Scratch& s, Finish fin) {
  int* v = s.v.data();
  double* vd = s.vd.data();
  double* F = s.F.data();
  float* fv = s.fv.data();
  int* start = s.start.data();
  std::uint32_t* fe = s.fe.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = d[q];
    if (fq == kInf) continue;
    const double Fq = static_cast<double>(fq) + static_cast<double>(q) * q;
    // Pop while the new parabola's intersection with the top one lies left of the top one's
    // own left boundary (both fractions have positive denominators, so compare cross-products).
    const double qd = q;
    while (k > 0 && (Fq - F[k]) * (vd[k] - vd[k - 1]) <= (F[k] - F[k - 1]) * (qd - vd[k])) --k;
    ++k;
    v[k] = q;
    vd[k] = qd;
    F[k] = Fq;
    fv[k] = fq;
    if constexpr (kFeat) fe[k] = feat[q];
  }
  if (k < 0) return;  // no site on this line: all +inf (and kNoVoxel) already
  // Parabola m is lowest for q > z(m-1, m) = (F[m] - F[m-1]) / (2 (v[m] - v[m-1])); that
  // fraction is never within 1/8192 of an integer unless it is one, far more than the double
  // rounding error, so floor() of the double quotient is exact.
  start[0] = 0;
  for (int m = 1; m <= k; ++m) {
    const double z = (F[m] - F[m - 1]) / (2.0 * (vd[m] - vd[m - 1]));
    start[m] = static_cast<int>(std::clamp(std::floor(z) + 1.0, 0.0, static_cast<double>(n)));
  }
  start[k + 1] = n;
  for (int m = 0; m <= k; ++m) {
    const float vm = static_cast<float>(v[m]);
    const float f = fv[m];
    for (int q = start[m]; q < start[m + 1]; ++q) {
      const float dq = static_cast<float>(q) - vm;  // exact: |dq| < 2^12
      d[q] = dq * dq + f;
    }
    if constexpr (kFeat)
      for (int q = start[m]; q < start[m + 1]; ++q) feat[q] = fe[m];
  }
  if constexpr (kFinal) {
    if (!fin.squared)
      for (int q = 0; q < n; ++q) d[q] = std::sqrt(d[q]) * fin.scale;
  }
}

// Runs the envelope on a block of `w` adjacent x columns whose line elements are `step` apart
// in `out` starting at `base`: gathered (transposed) into contiguous scratch lines, solved there,
// and scattered back.
template <bool kFeat, bool kFinal>
void blockPass(float* out, std::uint32_t* nearest, std::size_t base, std::size_t step, int n, int w,
               Scratch& s, Finish fin) {
  float* col = s.col.data();
  std::uint32_t* fcol = s.featcol.data();
  const std::size_t ld = static_cast<std::size_t>(s.ld);
  for (int q = 0; q < n; ++q) {
    const float* src = out + base + q * step;
    for (int b = 0; b < w; ++b) col[b * ld + q] = src[b];
    if constexpr (kFeat) {
      const std::uint32_t* fsrc = nearest + base + q * step;
      for (int b = 0; b < w; ++b) fcol[b * ld + q] = fsrc[b];
    }
  }
  for (int b = 0; b < w; ++b)
    envelope<kFeat, kFinal>(col + b * ld, kFeat ? fcol + b * ld : nullptr, n, s, fin);
  for (int q = 0; q < n; ++q) {
    float* dst = out + base + q * step;
    for (int b = 0; b < w; ++b) dst[b] = col[b * ld + q];
    if constexpr (kFeat) {
      std::uint32_t* fdst = nearest + base + q * step;
      for (int b = 0; b < w; ++b) fdst[b] = fcol[b * ld + q];
    }
  }
}

template <bool kFeat>
void euclidean(std::span<const std::uint8_t> flags, std::uint8_t site_bits, const Vec3i& dims,
               const DistanceOptions& opt, float* out, std::uint32_t* nearest) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * static_cast<std::size_t>(ny);
  const unsigned threads = resolveThreads(opt.threads);
  const Finish fin{opt.squared, opt.scale};
  constexpr int kFar = 1 << 29;

  // x then y, per z slab.
  parallelBlocks(
      static_cast<std::size_t>(nz), threads, [&](std::size_t k_begin, std::size_t k_end, unsigned) {
        Scratch s(ny, kFeat);
        std::vector<int> near_i(static_cast<std::size_t>(nx));
        for (std::size_t k = k_begin; k < k_end; ++k) {
          for (int j = 0; j < ny; ++j) {
            const std::size_t row = k * sz + static_cast<std::size_t>(j) * sy;
            const std::uint8_t* f = flags.data() + row;
            float* o = out + row;
            int last = -kFar;
            for (int i = 0; i < nx; ++i) {
              if (f[i] & site_bits) last = i;
              near_i[i] = last;
            }
            last = 2 * kFar;
            for (int i = nx - 1; i >= 0; --i) {
              if (f[i] & site_bits) last = i;
              if (last - i < i - near_i[i]) near_i[i] = last;
              const int d = std::abs(i - near_i[i]);
              const bool found = d <= nx;
              o[i] = found ? static_cast<float>(d) * static_cast<float>(d) : kInf;
              if constexpr (kFeat)
                nearest[row + i] = found ? static_cast<std::uint32_t>(row + near_i[i]) : kNoVoxel;
            }
          }
          for (int x0 = 0; x0 < nx; x0 += kBlock)
            blockPass<kFeat, false>(out, nearest, k * sz + x0, sy, ny, std::min(kBlock, nx - x0), s,
                                    fin);
        }
      });
  // z, per y row, finishing (sqrt and scale).
  parallelBlocks(static_cast<std::size_t>(ny), threads,
                 [&](std::size_t j_begin, std::size_t j_end, unsigned) {
                   Scratch s(nz, kFeat);
                   for (std::size_t j = j_begin; j < j_end; ++j)
                     for (int x0 = 0; x0 < nx; x0 += kBlock)
                       blockPass<kFeat, true>(out, nearest, j * sy + x0, sz, nz,
                                              std::min(kBlock, nx - x0), s, fin);
                 });
}

void chessboard(std::span<const std::uint8_t> flags, std::uint8_t site_bits, const Vec3i& dims,
                const DistanceOptions& opt, float* out, std::uint32_t* nearest) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::ptrdiff_t sy = nx, sz = static_cast<std::ptrdiff_t>(nx) * ny;
  const std::size_t n = flags.size();
  for (std::size_t v = 0; v < n; ++v) {
    const bool site = flags[v] & site_bits;
    out[v] = site ? 0.0f : kInf;
    if (nearest) nearest[v] = site ? static_cast<std::uint32_t>(v) : kNoVoxel;
  }
  // One raster pass; dir = -1 looks at the 13 neighbours before (forward), +1 after (backward).
  auto pass = [&](int dir) {
    for (int kk = 0; kk < nz; ++kk) {
      const int k = dir < 0 ? kk : nz - 1 - kk;
      for (int jj = 0; jj < ny; ++jj) {
        const int j = dir < 0 ? jj : ny - 1 - jj;
        // Neighbour (di, dj, dk) precedes in raster order iff (dk, dj, di) < 0 lexicographically.
        struct Off {
          int di;
          std::ptrdiff_t delta;
        };
        Off offs[13];
        int m = 0;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int lex = dk != 0 ? dk : (dj != 0 ? dj : di);
              if (lex != dir) continue;
              if (k + dk < 0 || k + dk >= nz || j + dj < 0 || j + dj >= ny) continue;
              offs[m++] = {di, dk * sz + dj * sy + di};
            }
        const std::ptrdiff_t row = k * sz + j * sy;
        for (int ii = 0; ii < nx; ++ii) {
          const int i = dir < 0 ? ii : nx - 1 - ii;
          const std::ptrdiff_t v = row + i;
          float best = out[v];
          if (best == 0.0f) continue;
          std::uint32_t from = kNoVoxel;
          for (int o = 0; o < m; ++o) {
            if (i + offs[o].di < 0 || i + offs[o].di >= nx) continue;
            const float c = out[v + offs[o].delta] + 1.0f;
            if (c < best) {
              best = c;
              if (nearest) from = nearest[v + offs[o].delta];
            }
          }
          if (best < out[v]) {
            out[v] = best;
            if (nearest) nearest[v] = from;
          }
        }
      }
    }
  };
  pass(-1);
  pass(+1);
  for (std::size_t v = 0; v < n; ++v) out[v] = opt.squared ? out[v] * out[v] : out[v] * opt.scale;
}

}  // namespace

void distanceTransform(std::span<const std::uint8_t> flags, std::uint8_t site_bits,
                       const Vec3i& dims, const DistanceOptions& options, std::span<float> out,
                       std::span<std::uint32_t> nearest) {
  const std::size_t n = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                        static_cast<std::size_t>(dims.z());
  VOXPRM_DEMAND((dims.array() >= 1).all(), "grid dimensions must be positive");
  VOXPRM_DEMAND(flags.size() == n && out.size() == n, "one flag and one float per voxel");
  VOXPRM_DEMAND(nearest.empty() || (nearest.size() == n && n < kNoVoxel),
                "nearest needs one entry per voxel and fewer than 2^32 voxels");
  std::uint32_t* feat = nearest.empty() ? nullptr : nearest.data();
  if (options.metric == Metric::chessboard) {
    chessboard(flags, site_bits, dims, options, out.data(), feat);
  } else if (feat) {
    euclidean<true>(flags, site_bits, dims, options, out.data(), feat);
  } else {
    euclidean<false>(flags, site_bits, dims, options, out.data(), nullptr);
  }
}

}  // namespace voxprm
