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
// Kernels: on a CPU with AVX-512 (F, BW, VL; checked at run time, the rest of the build is
// baseline x86-64) the x pass runs 16 voxels of a row a vector and the y and z envelopes 16
// adjacent columns a vector, in place with no transpose (blockPass16, rowPass16). They give the
// same distances and nearest sites as the scalar kernel, bit for bit (distance_test.cpp).
//
// Chessboard: Rosenfeld & Pfaltz, "Sequential operations in digital picture processing", JACM
// 13, 1966: a forward raster pass over the 13 already-visited neighbours and a backward pass over
// the other 13, each taking min(d(n) + 1), give the exact 26-neighbour (max-norm) distance, the
// field a 26-neighbour BFS from the sites computes: any shortest 26-path can be reordered into a
// part monotone in the forward raster order followed by one monotone in the backward order.
#include "voxprm/voxel/distance.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/parallel.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(VOXPRM_EDT_NO_SIMD)
#include <immintrin.h>
#define VOXPRM_EDT_AVX512 1
// Only these functions use AVX-512 (F, BW, VL); they run after a runtime check of the CPU.
#define VOXPRM_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl")))
#else
#define VOXPRM_EDT_AVX512 0
#endif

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

// The same lower envelope on 16 adjacent x columns at once, one per lane of an AVX-512 vector,
// read and written in place in the grid (a row of the block is 16 contiguous floats: no
// transpose), and kGroup such blocks side by side, interleaved so that their dependency chains
// overlap. Meijster, Roerdink and Hesselink's form of the envelope ("A general algorithm for
// computing distance transforms in linear time", 2000), all in exact int32: each stack entry is
// a site s with the first q it wins, t; the new site u pops the top while it is strictly lower
// at the top's t, (t - s)^2 + g(s) > (t - u)^2 + g(u) (values below 2^25), and is pushed with
// t = 1 + floor(x), x = ((u^2 - s^2) + g(u) - g(s)) / (2 (u - s)), when that is < n. x is taken
// as a float quotient of the numerator clamped to [0, n den]: for n <= 2048 both are exact
// floats, the quotient's error is below x 2^-24 <= 2^-13 and a non-integer x is at least 1/den
// >= 2^-12 from an integer, so floor() of it is exact; longer lines correct it by one integer
// step either way. Ties go to the smaller site, as in the scalar envelope, so the two agree in
// the nearest site too. Each lane's stack is a linked list kept in per-thread rows: pushing u
// stores the entry below it (its site and t packed in one int32, its g and nearest) in row u, a
// plain vector store; popping the top s gathers row s. The top entry lives in registers. The
// second sweep walks the stack from the top down as q decreases and writes the rows.
constexpr int kGroup = 2;  // blocks interleaved (1, 2 or 4; 4 was slower)
struct Lanes16 {
  explicit Lanes16(int n, bool feat)
      : below_st(static_cast<std::size_t>(n) * 16 * kGroup),
        below_g(static_cast<std::size_t>(n) * 16 * kGroup),
        below_f(feat ? static_cast<std::size_t>(n) * 16 * kGroup : 0) {}
  std::vector<std::int32_t>
      below_st;                       // row u: (s + 1) | t << 16 of the entry below u, s = -1: none
  std::vector<std::int32_t> below_g;  // its input g (squared distance of the passes before)
  std::vector<std::uint32_t> below_f;  // its nearest site
};

#if VOXPRM_EDT_AVX512
// Conversions, shifts, min and max are the maskz forms with all lanes on: GCC 12's plain forms
// start from _mm512_undefined_*, which trips -Wmaybe-uninitialized (GCC bug 105593).
constexpr __mmask16 kAll = 0xFFFF;
constexpr int kPrefetchRows = 16;

// B blocks of 16 columns (B <= kGroup), w columns in all (16 (B - 1) < w <= 16 B).
template <bool kFeat, bool kFinal, int B>
VOXPRM_TARGET_AVX512 void blockPass16(float* out, std::uint32_t* nearest, std::size_t base,
                                      std::size_t step, int n, int w, Lanes16& s, Finish fin) {
  constexpr int kLd = 16 * kGroup;  // scratch row length
  constexpr unsigned kShift = std::countr_zero(static_cast<unsigned>(kLd));
  __mmask16 lanes[B];
  for (int b = 0; b < B; ++b) {
    const int wb = std::min(16, w - 16 * b);
    lanes[b] = static_cast<__mmask16>(wb >= 16 ? 0xFFFF : (1u << wb) - 1u);
  }
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  __m512i lane_b[B];
  for (int b = 0; b < B; ++b) lane_b[b] = _mm512_add_epi32(lane, _mm512_set1_epi32(16 * b));
  const __m512 inf = _mm512_set1_ps(kInf);
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __m512i low16 = _mm512_set1_epi32(0xFFFF), N = _mm512_set1_epi32(n);
  const bool correct = n > 2048;
  std::int32_t* bst = s.below_st.data();
  std::int32_t* bg = s.below_g.data();
  std::uint32_t* bf = s.below_f.data();
  // The top of each lane's stack: site (-1: empty), first q, g, value at t, nearest.
  __m512i S[B], T[B], G[B], VT[B], FT[B];
  for (int b = 0; b < B; ++b) {
    S[b] = T[b] = _mm512_set1_epi32(-1);
    G[b] = VT[b] = FT[b] = zero;
  }
// Pops the lanes in m of block b (their top s: the entry below it is in row s).
#define VOXPRM_POP16(b, m)                                                                        \
  do {                                                                                            \
    const __m512i idx = _mm512_add_epi32(_mm512_maskz_slli_epi32(kAll, S[b], kShift), lane_b[b]); \
    const __m512i st = _mm512_mask_i32gather_epi32(zero, m, idx, bst, 4);                         \
    G[b] = _mm512_mask_i32gather_epi32(G[b], m, idx, bg, 4);                                      \
    if constexpr (kFeat) FT[b] = _mm512_mask_i32gather_epi32(FT[b], m, idx, bf, 4);               \
    S[b] = _mm512_mask_sub_epi32(S[b], m, _mm512_and_si512(st, low16), one);                      \
    T[b] = _mm512_mask_mov_epi32(T[b], m, _mm512_maskz_srai_epi32(kAll, st, 16));                 \
  } while (false)
  for (int q = 0; q < n; ++q) {
    const std::size_t row = base + static_cast<std::size_t>(q) * step;
    // Rows are a grid row or slab apart: no hardware prefetcher follows that stride.
    if (q + kPrefetchRows < n) {
      for (int b = 0; b < B; ++b) {
        _mm_prefetch(reinterpret_cast<const char*>(out + row + 16 * b + kPrefetchRows * step),
                     _MM_HINT_T0);
        if constexpr (kFeat)
          _mm_prefetch(reinterpret_cast<const char*>(nearest + row + 16 * b + kPrefetchRows * step),
                       _MM_HINT_T0);
      }
    }
    __m512i gq[B];
    __mmask16 act[B];
    unsigned any = 0;
    for (int b = 0; b < B; ++b) {
      const __m512 gf = _mm512_maskz_loadu_ps(lanes[b], out + row + 16 * b);
      act[b] = _mm512_mask_cmp_ps_mask(lanes[b], gf, inf, _CMP_LT_OQ);
      gq[b] = _mm512_maskz_cvttps_epi32(kAll, gf);
      any |= act[b];
    }
    if (any == 0) continue;
    const __m512i Q = _mm512_set1_epi32(q);
    for (;;) {
      __mmask16 m[B];
      unsigned pops = 0;
      for (int b = 0; b < B; ++b) {
        const __m512i dt = _mm512_sub_epi32(T[b], Q);
        const __m512i at = _mm512_add_epi32(_mm512_mullo_epi32(dt, dt), gq[b]);
        const __mmask16 has = _mm512_cmpge_epi32_mask(S[b], zero);
        m[b] = _mm512_mask_cmpgt_epi32_mask(act[b] & has, VT[b], at);
        pops |= m[b];
      }
      if (pops == 0) break;
      for (int b = 0; b < B; ++b) {
        VOXPRM_POP16(b, m[b]);
        const __m512i d = _mm512_sub_epi32(T[b], S[b]);
        VT[b] = _mm512_mask_add_epi32(VT[b], m[b], _mm512_mullo_epi32(d, d), G[b]);
      }
    }
    const std::size_t rs = static_cast<std::size_t>(q) * kLd;
    for (int b = 0; b < B; ++b) {
      const __mmask16 has = _mm512_cmpge_epi32_mask(S[b], zero);
      // 1 + floor(num / den) for the lanes with a stack.
      const __m512i num0 = _mm512_add_epi32(
          _mm512_sub_epi32(_mm512_mullo_epi32(Q, Q), _mm512_mullo_epi32(S[b], S[b])),
          _mm512_sub_epi32(gq[b], G[b]));
      const __m512i den = _mm512_maskz_slli_epi32(kAll, _mm512_sub_epi32(Q, S[b]), 1);
      const __m512i num = _mm512_maskz_max_epi32(
          kAll, zero, _mm512_maskz_min_epi32(kAll, num0, _mm512_mullo_epi32(N, den)));
      const __m512 x =
          _mm512_div_ps(_mm512_maskz_cvtepi32_ps(kAll, num), _mm512_maskz_cvtepi32_ps(kAll, den));
      __m512i z = _mm512_maskz_cvttps_epi32(
          kAll, _mm512_maskz_roundscale_ps(kAll, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
      if (correct) {
        z = _mm512_mask_sub_epi32(z, _mm512_cmpgt_epi32_mask(_mm512_mullo_epi32(z, den), num), z,
                                  one);
        z = _mm512_mask_add_epi32(
            z, _mm512_cmple_epi32_mask(_mm512_mullo_epi32(_mm512_add_epi32(z, one), den), num), z,
            one);
      }
      const __m512i W = _mm512_add_epi32(z, one);
      const __mmask16 fresh = act[b] & ~has;
      const __mmask16 push = fresh | _mm512_mask_cmplt_epi32_mask(act[b] & has, W, N);
      if (push == 0) continue;
      const std::size_t r = rs + 16 * static_cast<std::size_t>(b);
      _mm512_storeu_si512(bst + r, _mm512_or_si512(_mm512_add_epi32(S[b], one),
                                                   _mm512_maskz_slli_epi32(kAll, T[b], 16)));
      _mm512_storeu_si512(bg + r, G[b]);
      const __m512i Wt = _mm512_mask_mov_epi32(W, fresh, zero);
      if constexpr (kFeat) {
        _mm512_storeu_si512(bf + r, FT[b]);
        FT[b] = _mm512_mask_loadu_epi32(FT[b], push, nearest + row + 16 * b);
      }
      S[b] = _mm512_mask_mov_epi32(S[b], push, Q);
      T[b] = _mm512_mask_mov_epi32(T[b], push, Wt);
      G[b] = _mm512_mask_mov_epi32(G[b], push, gq[b]);
      const __m512i d = _mm512_sub_epi32(Wt, Q);
      VT[b] = _mm512_mask_add_epi32(VT[b], push, _mm512_mullo_epi32(d, d), gq[b]);
    }
  }
  // No site on any of the lines: they are all +inf (and kNoVoxel) already.
  unsigned sites = 0;
  for (int b = 0; b < B; ++b) sites |= _mm512_cmpge_epi32_mask(S[b], zero);
  if (sites == 0) return;
  // Second sweep, from the top entries down.
  const __m512 scale = _mm512_set1_ps(fin.scale);
  for (int q = n - 1; q >= 0; --q) {
    const std::size_t row = base + static_cast<std::size_t>(q) * step;
    const __m512i Q = _mm512_set1_epi32(q);
    for (int b = 0; b < B; ++b) {
      const __mmask16 has = _mm512_cmpge_epi32_mask(S[b], zero);
      const __m512i d = _mm512_sub_epi32(Q, S[b]);
      __m512 v = _mm512_maskz_cvtepi32_ps(kAll, _mm512_add_epi32(_mm512_mullo_epi32(d, d), G[b]));
      if constexpr (kFinal) {
        if (!fin.squared) v = _mm512_mul_ps(_mm512_maskz_sqrt_ps(kAll, v), scale);
      }
      _mm512_mask_storeu_ps(out + row + 16 * b, lanes[b], _mm512_mask_mov_ps(inf, has, v));
      if constexpr (kFeat)
        _mm512_mask_storeu_epi32(nearest + row + 16 * b, lanes[b],
                                 _mm512_mask_mov_epi32(_mm512_set1_epi32(-1), has, FT[b]));
      const __mmask16 m = _mm512_mask_cmpeq_epi32_mask(has, T[b], Q);
      if (m != 0) VOXPRM_POP16(b, m);
    }
  }
}
#undef VOXPRM_POP16

// The next kGroup blocks of a row of blocks with `left` columns left (fewer at the end).
template <bool kFeat, bool kFinal>
void blockGroup(float* out, std::uint32_t* nearest, std::size_t base, std::size_t step, int n,
                int left, Lanes16& s, Finish fin) {
  if constexpr (kGroup >= 4) {
    if (left > 48)
      return blockPass16<kFeat, kFinal, 4>(out, nearest, base, step, n, std::min(left, 64), s, fin);
    if (left > 32) return blockPass16<kFeat, kFinal, 3>(out, nearest, base, step, n, left, s, fin);
  }
  if (left > 16)
    blockPass16<kFeat, kFinal, 2>(out, nearest, base, step, n, std::min(left, 32), s, fin);
  else
    blockPass16<kFeat, kFinal, 1>(out, nearest, base, step, n, left, s, fin);
}

// The x pass on one row, 16 voxels a vector: the nearest site to the left of each voxel is a
// running maximum of the site indices (a prefix maximum in 4 shifted steps, carried from vector
// to vector), the nearest to the right a running minimum from the other end; ties go left, as
// in the scalar pass. A row without a site (the common row of a sparse world) is one test per 64
// flags and a fill.
template <bool kFeat>
VOXPRM_TARGET_AVX512 void rowPass16(const std::uint8_t* f, std::uint8_t site_bits, float* o,
                                    std::uint32_t* feat, std::uint32_t row, int nx,
                                    std::int32_t* left) {
  constexpr int kFar = 1 << 29;
  const __m512i bits64 = _mm512_set1_epi8(static_cast<char>(site_bits));
  bool any = false;
  for (int i = 0; i < nx && !any; i += 64) {
    const __mmask64 m = nx - i >= 64 ? ~__mmask64{0} : (__mmask64{1} << (nx - i)) - 1;
    any = _mm512_mask_test_epi8_mask(m, _mm512_maskz_loadu_epi8(m, f + i), bits64) != 0;
  }
  const __m512 inf = _mm512_set1_ps(kInf);
  if (!any) {
    for (int i = 0; i < nx; i += 16) {
      const __mmask16 m = static_cast<__mmask16>(nx - i >= 16 ? 0xFFFF : (1u << (nx - i)) - 1u);
      _mm512_mask_storeu_ps(o + i, m, inf);
      if constexpr (kFeat) _mm512_mask_storeu_epi32(feat + i, m, _mm512_set1_epi32(-1));
    }
    return;
  }
  const __m128i bits16 = _mm_set1_epi8(static_cast<char>(site_bits));
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i lo = _mm512_set1_epi32(-kFar), hi = _mm512_set1_epi32(2 * kFar);
  const __m512i last = _mm512_set1_epi32(15), first = _mm512_setzero_si512();
  auto tail = [nx](int i) {
    return static_cast<__mmask16>(nx - i >= 16 ? 0xFFFF : (1u << (nx - i)) - 1u);
  };
  __m512i carry = lo;
  for (int i = 0; i < nx; i += 16) {
    const __mmask16 m = tail(i);
    const __mmask16 site = _mm_mask_test_epi8_mask(m, _mm_maskz_loadu_epi8(m, f + i), bits16);
    __m512i x = _mm512_mask_add_epi32(lo, site, iota, _mm512_set1_epi32(i));
    x = _mm512_maskz_max_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, x, lo, 15));
    x = _mm512_maskz_max_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, x, lo, 14));
    x = _mm512_maskz_max_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, x, lo, 12));
    x = _mm512_maskz_max_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, x, lo, 8));
    x = _mm512_maskz_max_epi32(kAll, x, carry);
    carry = _mm512_maskz_permutexvar_epi32(kAll, last, x);
    _mm512_storeu_si512(left + i, x);
  }
  carry = hi;
  for (int i0 = (nx - 1) / 16 * 16; i0 >= 0; i0 -= 16) {
    const __mmask16 m = tail(i0);
    const __mmask16 site = _mm_mask_test_epi8_mask(m, _mm_maskz_loadu_epi8(m, f + i0), bits16);
    const __m512i I = _mm512_add_epi32(iota, _mm512_set1_epi32(i0));
    __m512i x = _mm512_mask_mov_epi32(hi, site, I);
    x = _mm512_maskz_min_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, hi, x, 1));
    x = _mm512_maskz_min_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, hi, x, 2));
    x = _mm512_maskz_min_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, hi, x, 4));
    x = _mm512_maskz_min_epi32(kAll, x, _mm512_maskz_alignr_epi32(kAll, hi, x, 8));
    x = _mm512_maskz_min_epi32(kAll, x, carry);
    carry = _mm512_maskz_permutexvar_epi32(kAll, first, x);
    const __m512i L = _mm512_loadu_si512(left + i0);
    const __m512i dl = _mm512_sub_epi32(I, L), dr = _mm512_sub_epi32(x, I);
    const __m512i d = _mm512_maskz_min_epi32(kAll, dl, dr);
    const __mmask16 found = _mm512_cmple_epi32_mask(d, _mm512_set1_epi32(nx));
    const __m512 v = _mm512_maskz_cvtepi32_ps(kAll, _mm512_mullo_epi32(d, d));
    _mm512_mask_storeu_ps(o + i0, m, _mm512_mask_mov_ps(inf, found, v));
    if constexpr (kFeat) {
      const __m512i near = _mm512_mask_mov_epi32(x, _mm512_cmple_epi32_mask(dl, dr), L);
      const __m512i id = _mm512_add_epi32(near, _mm512_set1_epi32(static_cast<int>(row)));
      _mm512_mask_storeu_epi32(feat + i0, m,
                               _mm512_mask_mov_epi32(_mm512_set1_epi32(-1), found, id));
    }
  }
}
#endif

template <bool kFeat>
void euclidean(std::span<const std::uint8_t> flags, std::uint8_t site_bits, const Vec3i& dims,
               const DistanceOptions& opt, float* out, std::uint32_t* nearest, bool simd) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * static_cast<std::size_t>(ny);
  const unsigned threads = resolveThreads(opt.threads);
  const Finish fin{opt.squared, opt.scale};
  constexpr int kFar = 1 << 29;

  // x then y, per z slab.
  parallelBlocks(
      static_cast<std::size_t>(nz), threads, [&](std::size_t k_begin, std::size_t k_end, unsigned) {
        Scratch s(simd ? 0 : ny, kFeat);
        Lanes16 lanes(simd ? ny : 0, kFeat);
        std::vector<int> near_i(static_cast<std::size_t>(nx) + 16);
        for (std::size_t k = k_begin; k < k_end; ++k) {
          for (int j = 0; j < ny; ++j) {
            const std::size_t row = k * sz + static_cast<std::size_t>(j) * sy;
            const std::uint8_t* f = flags.data() + row;
            float* o = out + row;
#if VOXPRM_EDT_AVX512
            if (simd) {
              rowPass16<kFeat>(f, site_bits, o, kFeat ? nearest + row : nullptr,
                               static_cast<std::uint32_t>(row), nx, near_i.data());
              continue;
            }
#endif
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
          for (int x0 = 0; x0 < nx; x0 += kBlock) {
#if VOXPRM_EDT_AVX512
            if (simd) {
              blockGroup<kFeat, false>(out, nearest, k * sz + x0, sy, ny, nx - x0, lanes, fin);
              x0 += kBlock * (kGroup - 1);
              continue;
            }
#endif
            blockPass<kFeat, false>(out, nearest, k * sz + x0, sy, ny, std::min(kBlock, nx - x0), s,
                                    fin);
          }
        }
      });
  // z, per y row, finishing (sqrt and scale).
  parallelBlocks(
      static_cast<std::size_t>(ny), threads, [&](std::size_t j_begin, std::size_t j_end, unsigned) {
        Scratch s(simd ? 0 : nz, kFeat);
        Lanes16 lanes(simd ? nz : 0, kFeat);
        for (std::size_t j = j_begin; j < j_end; ++j)
          for (int x0 = 0; x0 < nx; x0 += kBlock) {
#if VOXPRM_EDT_AVX512
            if (simd) {
              blockGroup<kFeat, true>(out, nearest, j * sy + x0, sz, nz, nx - x0, lanes, fin);
              x0 += kBlock * (kGroup - 1);
              continue;
            }
#endif
            blockPass<kFeat, true>(out, nearest, j * sy + x0, sz, nz, std::min(kBlock, nx - x0), s,
                                   fin);
          }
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

bool cpuHasAvx512() {
#if VOXPRM_EDT_AVX512
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512vl");
  return has;
#else
  return false;
#endif
}

}  // namespace

namespace detail {

bool edtKernelAvailable(EdtKernel kernel) { return kernel != EdtKernel::avx512 || cpuHasAvx512(); }

struct LineEnvelopes::Impl {
  explicit Impl(int n) : lanes(n, false) {}
  Lanes16 lanes;
};

LineEnvelopes::LineEnvelopes(int n) : n_(n) {
#if VOXPRM_EDT_AVX512
  if (cpuHasAvx512()) impl_ = std::make_unique<Impl>(n);
#endif
}
LineEnvelopes::~LineEnvelopes() = default;

void LineEnvelopes::run(float* block, std::size_t step, int n, int w) {
  VOXPRM_DEMAND(impl_ != nullptr, "LineEnvelopes: no AVX-512 kernel on this CPU or build");
  VOXPRM_DEMAND(n >= 1 && n <= n_ && w >= 1 && w <= kLines && step >= kLines,
                "LineEnvelopes: 1 <= n <= its length, 1 <= w <= 32 lines, step >= 32");
#if VOXPRM_EDT_AVX512
  blockGroup<false, false>(block, nullptr, 0, step, n, w, impl_->lanes, Finish{true, 1.0f});
#else
  (void)block;
#endif
}

void distanceTransformWith(EdtKernel kernel, std::span<const std::uint8_t> flags,
                           std::uint8_t site_bits, const Vec3i& dims,
                           const DistanceOptions& options, std::span<float> out,
                           std::span<std::uint32_t> nearest) {
  const std::size_t n = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                        static_cast<std::size_t>(dims.z());
  VOXPRM_DEMAND((dims.array() >= 1).all(), "grid dimensions must be positive");
  VOXPRM_DEMAND(flags.size() == n && out.size() == n, "one flag and one float per voxel");
  VOXPRM_DEMAND(nearest.empty() || (nearest.size() == n && n < kNoVoxel),
                "nearest needs one entry per voxel and fewer than 2^32 voxels");
  VOXPRM_DEMAND(edtKernelAvailable(kernel),
                "the AVX-512 kernel needs a CPU with AVX-512 F, BW and VL");
  const bool simd =
      kernel == EdtKernel::avx512 || (kernel == EdtKernel::automatic && cpuHasAvx512());
  std::uint32_t* feat = nearest.empty() ? nullptr : nearest.data();
  if (options.metric == Metric::chessboard) {
    chessboard(flags, site_bits, dims, options, out.data(), feat);
  } else if (feat) {
    euclidean<true>(flags, site_bits, dims, options, out.data(), feat, simd);
  } else {
    euclidean<false>(flags, site_bits, dims, options, out.data(), nullptr, simd);
  }
}

}  // namespace detail

void distanceTransform(std::span<const std::uint8_t> flags, std::uint8_t site_bits,
                       const Vec3i& dims, const DistanceOptions& options, std::span<float> out,
                       std::span<std::uint32_t> nearest) {
  detail::distanceTransformWith(detail::EdtKernel::automatic, flags, site_bits, dims, options, out,
                                nearest);
}

}  // namespace voxprm
