// Incremental exact Euclidean distance transform by dirty lines through the separable passes.
//
// Method. The squared Euclidean distance transform is separable (Felzenszwalb and Huttenlocher,
// "Distance Transforms of Sampled Functions", Theory of Computing 8, 2012):
//   g1 = Px(f),  g2 = Py(g1),  d = Pz(g2),
// where f is 0 at sites and +inf elsewhere and each pass P_a maps every grid line along axis a
// on its own: out(q) = min over q' of the line [(q - q')^2 + in(q')], the lower envelope of
// parabolas, O(n) per line (FH's Algorithm 1, here in exact 64-bit integer arithmetic). With an
// outside of sites, each line also gets parabolas at q' = -1 and q' = n with value 0: the
// voxels beyond the box's faces along that axis (in the x pass they are the outside voxels of the
// row; in the y and z passes the outside voxels have g = 0 at every coordinate, and a parabola
// of value 0 just beyond the face is the lowest of them). This class keeps g1, g2 and d, and on
// update() brings up to date exactly the lines whose input may have changed:
//   - x rows holding a site that changed: whole, or with truncation only the outputs within
//     reach of the changes (Rows, below);
//   - y columns holding a g1 value that the x pass changed: in part, from those changes (below);
//   - z lines holding a g2 value that the y pass changed, likewise;
//   - the rows, columns and lines through the slabs that entered the box, whole;
//   - after a shift along an axis, every line along it: whole, or with truncation only its end
//     runs (Shifts, below).
// Lines are read and written in logical order through the circular offset, so a shift moves no
// voxel: it changes the offset and resets the slots of the slabs that left.
//
// Why it is exact. Invariant: after update(), g1 = Px(f), g2 = Py(g1) and d = Pz(g2) for the
// current sites and logical geometry. Each output line of P_a is a function of its input line
// alone: the sequence of input values in logical order along a (for Px, the sites). Suppose the
// invariant held before a batch of changes. An x row's sequence changes only if a site on it
// changed, its slots entered the box, or the logical order along x changed (a shift along x):
// all of these rows are recomputed, so g1 is right everywhere after the x pass. A y column's
// input sequence, g1 along it in logical order, can differ from the one its stored g2 was
// computed from only if a g1 value on it changed (each write of g1 that changes it records the
// column, the position and the old value), or the logical order along y changed (a shift along y
// marks all columns whole), or its slots entered (marked whole). A column with none of these has
// the same input sequence, so its stored g2 is still its output - even where a slot now holds a
// different voxel of the world with an equal value. So g2 is right after the y pass, and by the
// same argument d after the z pass. Shifts along an axis keep the logical order along the other
// two, which is what makes the comparison test valid for their lines.
//
// Partial lines. Write p_i(q) = (q - i)^2 + in(i) for input i's parabola and o = min(clip,
// min_i p_i) for the line's output. For any parabola p, h = p - o = max(p - clip, max_i (p -
// p_i)) is convex in q: each p - p_i is linear in q (the squares cancel) and p - clip is convex.
// So {q : h(q) < t} is an interval, found from any start by walking downhill while h decreases
// (on integers a convex sequence that stops decreasing never decreases again) and then
// widening. An input that was lowered from old to v at i replaces p_i by a parabola below it
// everywhere, so the new output is min(o, (q - i)^2 + v): it changes exactly on the interval
// where h = (q - i)^2 + v - o < 0, which is written; lowered inputs are applied one after
// another (min is associative). An input that was raised matters only where its old parabola
// was the output: the zeros of h = p_old - o >= 0, an interval; if o is below the clip somewhere
// on it, the raise "held the envelope" there, else it changes nothing. Without truncation a
// line with such a raise is recomputed whole. With truncation T (and no outside of sites) only
// the union W of the intervals the raises held is recomputed, after the lowered inputs were
// applied as above: at q outside W no raised parabola attained o (a tie would put q in W), so
// the new output there is min(o, the lowered parabolas), which the walks wrote; the outputs in
// W are recomputed from the current inputs within r = T - 1 of them (see Shifts: nothing else
// reaches them), [min W - r, max W + r), which is exact whatever was written there before. A
// line with many changes (more than n / 8) recomputes, with truncation, the outputs within r of
// them, the only ones they reach. A line whose window spans most of it, with many changes and
// no truncation, or whose partial updates read more than 4 n values, is recomputed whole: that
// reads only the input, so it is exact whatever partial writes came before. The old value
// recorded for a position is its first one in the update, the one the next pass's stored output
// was computed from.
//
// Shifts. With truncation T (and no outside of sites), an output at q depends only on the
// inputs q' of its line with |q - q'| <= T - 1 = r (every other term is >= T^2, the clip), and
// only on those inside the box. Per axis, shift() keeps the counts a and b of logical positions
// at the low and high ends whose inputs may differ from those the stored outputs were computed
// from (the slabs that entered; a shift by +m moves them down by m, dropping what leaves, and
// adds the m entering ones at the top: a' = max(0, a - m), b' = b + m; -m the other way round).
// An output at q in [a + r, n - b - r) has all its inputs within r at positions that were in the
// box before and after, unchanged, and none beyond the box either time (it is at least r from
// both ends then and now); so its input set is the same and the stored value is right unless an
// input near it changed otherwise, which the change lists carry as before. The end runs [0,
// a + r) and [n - b - r, n) are recomputed from the inputs [0, a + 2r) and [n - b - 2r, n), which
// hold every input within r of them. Changes of the previous pass inside the dirty ends are
// not listed: the end runs read them. A line's partial update then works on the middle
// [a + r, n - b - r) only, where the stored outputs are exact envelopes of the old inputs (a
// convex sequence restricted to an interval is convex, so the walks stay valid); the end runs
// follow it. Where the runs meet, or without truncation, the lines are recomputed whole.
// The x rows need less: their input is the sites, and the entering voxels hold none (an
// entering site, or a site in a slab that leaves, marks its row whole in shift()). A row left
// unmarked then has, within reach of each voxel that stayed, the same sites before and after
// (none left, none entered), so only the outputs of the voxels that entered, [0, a) and
// [n - b, n), are recomputed, from the inputs [0, a + r) and [n - b - r, n).
//
// Rows. With truncation, an x row whose sites changed at logical x in [lo, hi] (setSite keeps
// the span; a row marked by a shift, or any row after a move along x, is taken whole) changes
// only at outputs within r of them, [lo - r, hi + r], which are recomputed from the inputs within
// r of those.
//
// Truncation: clipping every pass's output at T^2
// gives min(d^2, T^2), because min over q' of [min(in(q'), T^2) + (q - q')^2] =
// min(out(q), T^2) (the q' = q term bounds it by T^2, and every other term is at least the
// unclipped one or above T^2); clipped values stop changing beyond T, so changes die out there.
// The oracle test (tests/voxel/incremental_edt_test.cpp) compares with a from-scratch transform
// after seeded random sequences of site changes and shifts, with and without truncation and an
// outside of sites.
//
// Cost. Per update: nx per x row recomputed whole, and with truncation about hi - lo + 4 T per
// row whose sites changed in [lo, hi] (Rows); per y column or z line updated in part, the values
// its walks read (about the outputs that change, plus the walk to them), and with truncation
// |W| + 2 T for its raises that held the envelope; ny or nz per line recomputed whole (such a
// raise without truncation, a shift without truncation); 2 (a + b) + 4 T
// per line along an axis the box moved along with truncation T (a + b + 2 T per x row, and a
// whole row for each site that left or entered); and a change reaches only the
// lines within T of it. When more values change in one pass than an eighth of the
// voxels (a first scan, a large move), the next pass is done whole, which is cheaper than
// sorting that many changes. Memory: 13 bytes a voxel (sites, g1, g2, d) plus a byte per line
// and per voxel for marks, 4 bytes per x row for its span, and the change lists.
#include "voxprm/voxel/incremental_edt.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <limits>
#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/voxel/distance.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(VOXPRM_EDT_NO_SIMD)
#include <immintrin.h>
#define VOXPRM_IEDT_AVX512 1
// Only the block gather and scatter use AVX-512 (F, BW, VL); they run only with the AVX-512
// envelope (LineEnvelopes::available(), a runtime check of the CPU).
#define VOXPRM_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl")))
#else
#define VOXPRM_IEDT_AVX512 0
#endif

namespace voxprm {
namespace {

constexpr std::uint32_t kInf = kNoSiteSquared;

/// {q in [first, last) : h(q) < t} for h convex on the integers of [first, last), as [lo, hi)
/// (empty: lo == hi): from q0 (clamped into the range), walks downhill while h decreases (a
/// convex sequence that stops decreasing never decreases again), then widens the interval both
/// ways. @pre first < last
template <class H>
std::pair<int, int> sublevel(int first, int last, int q0, H&& h, std::int64_t t) {
  constexpr std::int64_t kOff = std::numeric_limits<std::int64_t>::max();
  q0 = std::clamp(q0, first, last - 1);
  int q = q0;
  std::int64_t hq = h(q0);
  if (hq >= t) {
    const std::int64_t hl = q0 > first ? h(q0 - 1) : kOff;
    const std::int64_t hr = q0 + 1 < last ? h(q0 + 1) : kOff;
    const int dir = hl < hr ? -1 : 1;
    for (std::int64_t hn = dir < 0 ? hl : hr; hq >= t; hn = h(q + dir)) {
      if (hn >= hq) return {0, 0};
      q += dir;
      hq = hn;
      if (hq < t) break;
      if (q + dir < first || q + dir >= last) return {0, 0};
    }
  }
  int lo = q, hi = q + 1;
  while (lo > first && h(lo - 1) < t) --lo;
  while (hi < last && h(hi) < t) ++hi;
  return {lo, hi};
}

#if VOXPRM_IEDT_AVX512
/// One row of the envelope's block from w <= 32 values of `row`: to[b] = row[b] as a float
/// (exact below 2^24), kInf as +inf; lanes from w on are left as they are.
VOXPRM_TARGET_AVX512 void gatherRow32(const std::uint32_t* row, float* to, int w) {
  const __m512 inf = _mm512_set1_ps(std::numeric_limits<float>::infinity());
  const __m512i none = _mm512_set1_epi32(-1);
  for (int h = 0; h < 2; ++h) {
    const int wh = std::clamp(w - 16 * h, 0, 16);
    if (wh == 0) break;
    const __mmask16 m = static_cast<__mmask16>(wh == 16 ? 0xFFFF : (1u << wh) - 1u);
    const __m512i v = _mm512_maskz_loadu_epi32(m, row + 16 * h);
    const __m512 f = _mm512_mask_mov_ps(_mm512_maskz_cvtepu32_ps(0xFFFF, v),
                                        _mm512_cmpeq_epi32_mask(v, none), inf);
    _mm512_mask_storeu_ps(to + 16 * h, m, f);
  }
}

/// The block's row `from` back into w <= 32 values of `row`: min(value, clip) as an integer
/// (clip_u where the float is at or above clip); old[b] gets the replaced values. @return the
/// lanes that changed (bit b: row[b])
VOXPRM_TARGET_AVX512 std::uint32_t scatterRow32(const float* from, std::uint32_t* row, int w,
                                                float clip, std::uint32_t clip_u,
                                                std::uint32_t* old) {
  std::uint32_t changed = 0;
  const __m512 clipf = _mm512_set1_ps(clip);
  const __m512i clipi = _mm512_set1_epi32(static_cast<int>(clip_u));
  for (int h = 0; h < 2; ++h) {
    const int wh = std::clamp(w - 16 * h, 0, 16);
    if (wh == 0) break;
    const __mmask16 m = static_cast<__mmask16>(wh == 16 ? 0xFFFF : (1u << wh) - 1u);
    const __m512 f = _mm512_maskz_loadu_ps(m, from + 16 * h);
    const __mmask16 high = _mm512_cmp_ps_mask(f, clipf, _CMP_GE_OQ);
    const __m512i v = _mm512_mask_mov_epi32(
        _mm512_maskz_cvttps_epu32(static_cast<__mmask16>(~high), f), high, clipi);
    const __m512i o = _mm512_maskz_loadu_epi32(m, row + 16 * h);
    const __mmask16 diff = _mm512_mask_cmpneq_epi32_mask(m, v, o);
    if (diff == 0) continue;
    _mm512_mask_storeu_epi32(old + 16 * h, diff, o);
    _mm512_mask_storeu_epi32(row + 16 * h, diff, v);
    changed |= static_cast<std::uint32_t>(diff) << (16 * h);
  }
  return changed;
}
#endif

/// Floor of a / b for b > 0.
std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

/// Per-update scratch for one line: its input and output in logical order, and the envelope.
struct IncrementalEdt::Scratch {
  explicit Scratch(int n)
      : in(static_cast<std::size_t>(n) * kBlock),
        out(static_cast<std::size_t>(n) * kBlock),
        v(static_cast<std::size_t>(n) + 2),
        F(static_cast<std::size_t>(n) + 2),
        f(static_cast<std::size_t>(n) + 2),
        start(static_cast<std::size_t>(n) + 3) {}
  /// Lines gathered at once by the y and z passes: adjacent lines share cache lines, so a block
  /// of 16 reads each 64-byte line of the grid once instead of 16 times.
  static constexpr int kBlock = 16;
  std::vector<std::uint32_t> in, out;
  std::vector<std::int64_t> v, F, f;
  std::vector<std::int64_t> start;

  /// out = the lower envelope of (q - q')^2 + in[q'] over q' in [0, n), with border parabolas
  /// of value 0 at -1 and n when `border`; clipped at `clip`.
  void envelope(const std::uint32_t* in, std::uint32_t* out, int n, bool border,
                std::uint32_t clip) {
    int k = -1;
    auto push = [&](std::int64_t q, std::int64_t fq) {
      const std::int64_t Fq = fq + q * q;
      // Pop while the new parabola's intersection with the top lies at or left of the top's own
      // left boundary: (Fq - F[k]) / (q - v[k]) <= (F[k] - F[k-1]) / (v[k] - v[k-1]), both
      // denominators positive. |F| < 2^33 and |v| < 2^13: the products fit in 64 bits.
      while (k > 0 && (Fq - F[k]) * (v[k] - v[k - 1]) <= (F[k] - F[k - 1]) * (q - v[k])) --k;
      ++k;
      v[k] = q;
      F[k] = Fq;
      f[k] = fq;
    };
    if (border) push(-1, 0);
    for (int q = 0; q < n; ++q)
      if (in[q] != kInf) push(q, in[q]);
    if (border) push(n, 0);
    if (k < 0) {
      std::fill(out, out + n, clip);
      return;
    }
    // Parabola m is the lowest for q > (F[m] - F[m-1]) / (2 (v[m] - v[m-1])).
    start[0] = 0;
    for (int m = 1; m <= k; ++m)
      start[m] =
          std::clamp<std::int64_t>(floorDiv(F[m] - F[m - 1], 2 * (v[m] - v[m - 1])) + 1, 0, n);
    start[k + 1] = n;
    for (int m = 0; m <= k; ++m) {
      for (std::int64_t q = start[m]; q < start[m + 1]; ++q) {
        const std::int64_t dq = q - v[m];
        const std::int64_t value = dq * dq + f[m];
        out[q] = value >= clip ? clip : static_cast<std::uint32_t>(value);
      }
    }
  }
};

IncrementalEdt::IncrementalEdt(const Vec3i& dims, IncrementalEdtOptions options)
    : dims_(dims), options_(options) {
  for (int a = 0; a < 3; ++a)
    VOXPRM_DEMAND(dims[a] >= 1 && dims[a] <= 4096, "IncrementalEdt: 1 <= n <= 4096 per axis");
  const std::uint64_t n = static_cast<std::uint64_t>(dims.x()) * dims.y() * dims.z();
  VOXPRM_DEMAND(n < (std::uint64_t{1} << 32), "IncrementalEdt: fewer than 2^32 voxels");
  VOXPRM_DEMAND(options.truncation < 65536, "IncrementalEdt: truncation below 65536 voxels");
  clip_ = options.truncation > 0 ? options.truncation * options.truncation : kInf;
  ends_ok_ = options.truncation > 0 && !options.outside_is_site;
  sites_.assign(n, 0);
  // No sites yet: every pass gives +inf (clipped), or the border's distances when the outside is
  // sites; one update over every line establishes the invariant.
  g1_.assign(n, clip_);
  g2_.assign(n, clip_);
  d_.assign(n, clip_);
  xmark_.assign(static_cast<std::size_t>(dims.y()) * dims.z(), 0);
  xspan_lo_.assign(xmark_.size(), kNoSpan);
  xspan_hi_.assign(xmark_.size(), 0);
  ymark_.assign(static_cast<std::size_t>(dims.x()) * dims.z(), 0);
  zmark_.assign(static_cast<std::size_t>(dims.x()) * dims.y(), 0);
  changed_mark_.assign(n, 0);
  // The y and z passes' whole lines by the AVX-512 envelope where the CPU has it, when every
  // value is an exact float integer below 2^24 and there is no outside of sites (the kernel
  // has no border parabolas).
  const std::uint64_t largest = std::uint64_t(dims.x() - 1) * (dims.x() - 1) +
                                std::uint64_t(dims.y() - 1) * (dims.y() - 1) +
                                std::uint64_t(dims.z() - 1) * (dims.z() - 1);
  if (options.simd && !options.outside_is_site && largest < (std::uint64_t{1} << 24)) {
    const int longest = dims.maxCoeff();
    simd_env_ = std::make_unique<detail::LineEnvelopes>(longest);
    if (simd_env_->available())
      simd_block_.resize(static_cast<std::size_t>(longest) * detail::LineEnvelopes::kLines);
    else
      simd_env_.reset();
  }
  markAll(xmark_, xlist_);
  markAll(ymark_, ylist_);
  markAll(zmark_, zlist_);
  (void)update();
}

std::uint32_t IncrementalEdt::physical(const Vec3i& v) const {
  const auto wrap = [&](int a) {
    const int p = v[a] + offset_[a];
    return p >= dims_[a] ? p - dims_[a] : p;
  };
  return static_cast<std::uint32_t>(wrap(0) + dims_.x() * (wrap(1) + dims_.y() * wrap(2)));
}

Vec3i IncrementalEdt::logical(std::uint32_t p) const {
  const int px = static_cast<int>(p % static_cast<std::uint32_t>(dims_.x()));
  const std::uint32_t r = p / static_cast<std::uint32_t>(dims_.x());
  const int py = static_cast<int>(r % static_cast<std::uint32_t>(dims_.y()));
  const int pz = static_cast<int>(r / static_cast<std::uint32_t>(dims_.y()));
  const Vec3i phys{px, py, pz};
  Vec3i v;
  for (int a = 0; a < 3; ++a) {
    const int l = phys[a] - offset_[a];
    v[a] = l < 0 ? l + dims_[a] : l;
  }
  return v;
}

void IncrementalEdt::mark(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list,
                          std::uint32_t line) {
  if (marks[line] != 0) return;
  marks[line] = 1;
  list.push_back(line);
}

void IncrementalEdt::markAll(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list) {
  for (std::uint32_t l = 0; l < marks.size(); ++l) mark(marks, list, l);
}

void IncrementalEdt::markChanged(std::uint32_t p) {
  if (changed_mark_[p] == changed_stamp_) return;
  changed_mark_[p] = changed_stamp_;
  changed_.push_back(p);
}

void IncrementalEdt::setSite(const Vec3i& v, bool site) {
  const std::uint32_t p = physical(v);
  const std::uint8_t s = site ? 1 : 0;
  if (sites_[p] == s) return;
  sites_[p] = s;
  if (s != 0)
    ++site_count_;
  else
    --site_count_;
  const std::uint32_t nx = static_cast<std::uint32_t>(dims_.x());
  const std::uint32_t row = p / nx;  // the row (py, pz)
  mark(xmark_, xlist_, row);
  xspan_lo_[row] = std::min(xspan_lo_[row], static_cast<std::uint16_t>(v.x()));
  xspan_hi_[row] = std::max(xspan_hi_[row], static_cast<std::uint16_t>(v.x()));
}

std::vector<std::uint32_t> IncrementalEdt::shift(const Vec3i& by, bool entering_site) {
  const std::uint8_t s = entering_site ? 1 : 0;
  const int nx = dims_.x(), ny = dims_.y();
  std::vector<std::uint32_t> entered;
  // Per axis, whether each physical coordinate is in a slab that leaves: a slot in the slabs of
  // two axes is taken once, by the first.
  std::vector<std::uint8_t> in_slab[3];
  // Whether the lines along each axis keep their stored values away from their ends (see
  // "Shifts" in the opening comment) or are recomputed whole.
  bool by_ends[3] = {false, false, false};
  if (by.x() != 0) x_moved_ = true;
  for (int a = 0; a < 3; ++a) {
    in_slab[a].assign(static_cast<std::size_t>(dims_[a]), 0);
    if (by[a] == 0) continue;
    const int n = dims_[a];
    const int count = std::min(n, std::abs(by[a]));
    if (ends_ok_ && count < n) {
      by_ends[a] = true;
      shifted_[a] = true;
      // A positive shift moves the dirty runs down by `count`: the low one shrinks, the high one
      // grows by the entering slab; a negative shift the other way round.
      if (by[a] > 0) {
        in_lo_[a] = std::max(0, in_lo_[a] - count);
        in_hi_[a] = std::min(n, in_hi_[a] + count);
      } else {
        in_hi_[a] = std::max(0, in_hi_[a] - count);
        in_lo_[a] = std::min(n, in_lo_[a] + count);
      }
    }
    // The slots of the slabs that leave: logical [0, count) for a positive shift, [n - count, n)
    // for a negative one; they become the entering slabs under the new offset.
    const int first_logical = by[a] > 0 ? 0 : n - count;
    for (int t = 0; t < count; ++t)
      in_slab[a][static_cast<std::size_t>((first_logical + t + offset_[a]) % n)] = 1;
  }
  for (int a = 0; a < 3; ++a) {
    if (by[a] == 0) continue;
    const int n = dims_[a];
    offset_[a] = static_cast<int>(((offset_[a] + by[a]) % n + n) % n);
    // Only the slab's voxels: the two other axes in full, axis a over the slab.
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    int at[3];
    for (at[a] = 0; at[a] < n; ++at[a]) {
      if (in_slab[a][static_cast<std::size_t>(at[a])] == 0) continue;
      for (at[c] = 0; at[c] < dims_[c]; ++at[c])
        for (at[b] = 0; at[b] < dims_[b]; ++at[b]) {
          bool earlier = false;
          for (int e = 0; e < a; ++e)
            earlier = earlier || in_slab[e][static_cast<std::size_t>(at[e])];
          if (earlier) continue;
          const int px = at[0], py = at[1], pz = at[2];
          const std::uint32_t p = static_cast<std::uint32_t>(px + nx * (py + ny * pz));
          const bool site_left = sites_[p] != 0;
          site_count_ = site_count_ - sites_[p] + s;
          sites_[p] = s;
          entered_.push_back(p);
          entered.push_back(p);
          // The line along a through an entering slot of a's slab is covered by its end run; an
          // x row that loses a site (or gains one) at its end is recomputed whole instead, since
          // its end runs are only the entering voxels (see "Shifts").
          if (a != 0 || !by_ends[0] || site_left || s != 0) {
            const std::uint32_t row = static_cast<std::uint32_t>(py + ny * pz);
            mark(xmark_, xlist_, row);
            xspan_lo_[row] = 0;  // the whole row
            xspan_hi_[row] = static_cast<std::uint16_t>(nx - 1);
          }
          if (a != 1 || !by_ends[1]) mark(ymark_, ylist_, static_cast<std::uint32_t>(px + nx * pz));
          if (a != 2 || !by_ends[2]) mark(zmark_, zlist_, static_cast<std::uint32_t>(px + nx * py));
        }
    }
    // The logical order along a changed for every line along a.
    if (!by_ends[a])
      markAll(a == 0   ? xmark_
              : a == 1 ? ymark_
                       : zmark_,
              a == 0   ? xlist_
              : a == 1 ? ylist_
                       : zlist_);
  }
  return entered;
}

const std::vector<std::uint32_t>& IncrementalEdt::update() {
  // A new stamp instead of clearing the last update's marks (a random write per change); the
  // marks are cleared once every 255 updates.
  if (++changed_stamp_ == 0) {
    std::fill(changed_mark_.begin(), changed_mark_.end(), 0);
    changed_stamp_ = 1;
  }
  changed_.clear();
  work_ = {};
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * ny;
  const bool border = options_.outside_is_site;
  Scratch sc(std::max({nx, ny, nz}));
  detail::LineEnvelopes* simd_env = simd_env_.get();
  const bool simd = simd_env != nullptr;
  // Logical q along an axis of n voxels with offset o is physical q + o, wrapped once.
  const auto phys = [](int q, int o, int n) { return q + o < n ? q + o : q + o - n; };

  // Logical position of physical coordinate p along an axis of n voxels with offset o.
  const auto logi = [](int p, int o, int n) { return p >= o ? p - o : p - o + n; };

  // More changes than this in one pass (an eighth of the voxels: a first scan, a large move)
  // recompute the next pass whole.
  const std::size_t many = d_.size() / 8;
  bool y_all = false, z_all = false;

  // The end runs of the axes the box moved along (see "Shifts" in the opening comment): outputs
  // [0, lo) and [n - hi, n) of every line along the axis, or the whole line where they meet.
  const int reach = static_cast<int>(options_.truncation) - 1;  // an input's reach, T - 1
  // Raises that held the envelope recompute a window of their line instead of all of it.
  const bool windows = ends_ok_;
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool ends[3] = {false, false, false};
  std::vector<std::uint8_t>* marks_of[3] = {&xmark_, &ymark_, &zmark_};
  std::vector<std::uint32_t>* list_of[3] = {&xlist_, &ylist_, &zlist_};
  for (int a = 0; a < 3; ++a) {
    if (!shifted_[a]) continue;
    // x rows: only the voxels that entered (a row whose sites changed otherwise is marked).
    lo[a] = in_lo_[a] + (a == 0 ? 0 : reach);
    hi[a] = in_hi_[a] + (a == 0 ? 0 : reach);
    if (lo[a] + hi[a] < dims_[a])
      ends[a] = true;
    else
      markAll(*marks_of[a], *list_of[a]);
  }
  // Whether logical q along axis a lies in an end run of inputs that may differ: a change there
  // is covered by the end runs' recompute and is not recorded for a partial update.
  const auto dirty = [&](int a, std::uint32_t q) {
    return ends[a] &&
           (static_cast<int>(q) < in_lo_[a] || static_cast<int>(q) >= dims_[a] - in_hi_[a]);
  };

  // x pass: rows (py, pz), contiguous in memory. The row's input is 0 at sites and +inf
  // elsewhere, so its envelope is the squared distance to the nearest site along the row: one
  // sweep each way over the inputs [s, e) (the border's sites at -1 and nx), outputs [os, oe)
  // into sc.out.
  const auto sweep = [&](std::size_t base, int s, int e, int os, int oe) {
    constexpr std::int64_t kFar = std::int64_t{1} << 40;
    std::int64_t last = border && s == 0 ? -1 : -kFar;
    for (int q = s; q < e; ++q) {
      if (sites_[base + phys(q, offset_.x(), nx)] != 0) last = q;
      sc.v[q] = q - last;
    }
    last = border && e == nx ? nx : kFar;
    for (int q = e - 1; q >= os; --q) {
      if (sc.v[q] == 0) last = q;
      if (q >= oe) continue;
      const std::int64_t d = std::min<std::int64_t>(sc.v[q], last - q);
      const std::int64_t d2 = d >= 65536 ? kFar : d * d;
      sc.out[q] = d2 >= clip_ ? clip_ : static_cast<std::uint32_t>(d2);
    }
  };
  // Writes sc.out's [os, oe) into the row; each value that changes is a change of its y
  // column's input.
  const auto emitRow = [&](std::uint32_t row, int os, int oe) {
    const std::size_t base = static_cast<std::size_t>(row) * sy;
    const std::uint32_t py = row % static_cast<std::uint32_t>(ny);
    const std::uint32_t pz = row / static_cast<std::uint32_t>(ny);
    const std::uint32_t qy =
        static_cast<std::uint32_t>(logi(static_cast<int>(py), offset_.y(), ny));
    const bool record = !dirty(1, qy);
    for (int q = os; q < oe; ++q) {
      const int px = phys(q, offset_.x(), nx);
      std::uint32_t& g = g1_[base + px];
      if (g == sc.out[q]) continue;
      const std::uint32_t col =
          static_cast<std::uint32_t>(px) + static_cast<std::uint32_t>(nx) * pz;
      if (!y_all && record && ymark_[col] == 0) {
        ychanges_.push_back({col, qy, g});
        if (ychanges_.size() > many) {  // the whole pass is cheaper than sorting the changes
          y_all = true;
          ychanges_.clear();
          markAll(ymark_, ylist_);
        }
      }
      g = sc.out[q];
    }
  };
  if (ends[0]) {
    const std::uint32_t rows = static_cast<std::uint32_t>(ny) * static_cast<std::uint32_t>(nz);
    for (std::uint32_t row = 0; row < rows; ++row) {
      if (xmark_[row] != 0) continue;  // recomputed whole below
      ++work_.end_lines;
      const std::size_t base = static_cast<std::size_t>(row) * sy;
      if (lo[0] > 0) {
        sweep(base, 0, std::min(nx, lo[0] + reach), 0, lo[0]);
        emitRow(row, 0, lo[0]);
      }
      if (hi[0] > 0) {
        sweep(base, std::max(0, nx - hi[0] - reach), nx, nx - hi[0], nx);
        emitRow(row, nx - hi[0], nx);
      }
    }
  }
  // With truncation and no move along x since the last update, a row whose sites changed in
  // logical [lo, hi] recomputes only the outputs within reach of them (see "Rows").
  const bool spans = options_.truncation > 0 && !x_moved_;
  for (std::uint32_t row : xlist_) {
    xmark_[row] = 0;
    const int slo = xspan_lo_[row], shi = xspan_hi_[row];
    xspan_lo_[row] = kNoSpan;
    xspan_hi_[row] = 0;
    if (spans && slo <= shi) {
      const int os = std::max(0, slo - reach), oe = std::min(nx, shi + reach + 1);
      sweep(static_cast<std::size_t>(row) * sy, std::max(0, os - reach), std::min(nx, oe + reach),
            os, oe);
      emitRow(row, os, oe);
      continue;
    }
    sweep(static_cast<std::size_t>(row) * sy, 0, nx, 0, nx);
    emitRow(row, 0, nx);
  }
  work_.x_lines = xlist_.size();
  xlist_.clear();

  // Lines a block of the y and z passes takes at once.
  const int kMax = simd ? detail::LineEnvelopes::kLines : Scratch::kBlock;
#if VOXPRM_IEDT_AVX512
  // The AVX-512 envelope's block (only with simd, which needs an AVX-512 build and CPU:
  // LineEnvelopes::available()): logical [s, e) of w lines adjacent in memory from b0 (`step`
  // apart element to element), value q of line b at (q - s) * kLines + b, as floats (exact: the
  // values are below 2^24), kInf as +inf; with truncation no value is kInf. The gather and the
  // scatter convert a row of the block at a time.
  constexpr std::size_t kLd = detail::LineEnvelopes::kLines;
  constexpr int kAhead = 8;  // rows prefetched ahead by the gather and the scatter
  std::vector<float>& simd_block = simd_block_;
  const auto gatherBlock = [&](const std::vector<std::uint32_t>& src, std::size_t b0, int s, int e,
                               int n, int offset, std::size_t step, int w) {
    float* blk = simd_block.data();
    for (int q = s; q < e; ++q) {
      const std::uint32_t* row = src.data() + b0 + phys(q, offset, n) * step;
      float* to = blk + static_cast<std::size_t>(q - s) * kLd;
      // Rows are a grid row or slab apart: no hardware prefetcher follows that stride.
      if (q + kAhead < e) {
        const std::uint32_t* ahead = src.data() + b0 + phys(q + kAhead, offset, n) * step;
        __builtin_prefetch(ahead);
        __builtin_prefetch(ahead + 16);
      }
      gatherRow32(row, to, w);
    }
  };
  // Writes the block's outputs [os, oe) (clipped) into dst; on_change(line0 + b, q, physical
  // index, old value) for each that changes.
  const auto scatterBlock = [&](std::vector<std::uint32_t>& dst, std::uint32_t line0,
                                std::size_t b0, int s, int os, int oe, int n, int offset,
                                std::size_t step, int w, auto&& on_change) {
    const float* blk = simd_block.data();
    const float clip = static_cast<float>(clip_);
    std::uint32_t vals[kLd];
    for (int q = os; q < oe; ++q) {
      const int pq = phys(q, offset, n);
      std::uint32_t* row = dst.data() + b0 + static_cast<std::size_t>(pq) * step;
      const float* from = blk + static_cast<std::size_t>(q - s) * kLd;
      if (q + kAhead < oe) {
        std::uint32_t* ahead = dst.data() + b0 + phys(q + kAhead, offset, n) * step;
        __builtin_prefetch(ahead, 1);
        __builtin_prefetch(ahead + 16, 1);
      }
      for (std::uint32_t bits = scatterRow32(from, row, w, clip, clip_, vals); bits != 0;
           bits &= bits - 1) {
        const int b = std::countr_zero(bits);
        on_change(line0 + static_cast<std::uint32_t>(b), q,
                  b0 + static_cast<std::size_t>(b) + static_cast<std::size_t>(pq) * step, vals[b]);
      }
    }
  };
#endif

  // Outputs [os, oe) of the w lines line0, line0 + 1, ... of a block stored from b0 (line b at
  // b0 + b), recomputed from the inputs [s, e) of each, which must hold every input within reach
  // of them (the border's parabolas count only for a whole line: with end runs or windows there
  // is no outside of sites): by the AVX-512 envelope, else the scalar one; on_change(line, logical
  // q, physical index, old value) for every output that changes.
  const auto span = [&](const std::vector<std::uint32_t>& src, std::vector<std::uint32_t>& dst,
                        std::uint32_t line0, std::size_t b0, int w, int s, int e, int os, int oe,
                        int n, int offset, std::size_t step, auto&& on_change) {
#if VOXPRM_IEDT_AVX512
    if (simd) {
      gatherBlock(src, b0, s, e, n, offset, step, w);
      simd_env->run(simd_block.data(), kLd, e - s, w);
      scatterBlock(dst, line0, b0, s, os, oe, n, offset, step, w, on_change);
      return;
    }
#endif
    for (int q = s; q < e; ++q) {
      const std::uint32_t* row = src.data() + b0 + phys(q, offset, n) * step;
      for (int b = 0; b < w; ++b) sc.in[static_cast<std::size_t>(b) * n + (q - s)] = row[b];
    }
    for (int b = 0; b < w; ++b) {
      const std::size_t at = static_cast<std::size_t>(b) * n;
      sc.envelope(sc.in.data() + at, sc.out.data() + at, e - s, border, clip_);
    }
    for (int q = os; q < oe; ++q) {
      const int pq = phys(q, offset, n);
      std::uint32_t* row = dst.data() + b0 + pq * step;
      for (int b = 0; b < w; ++b) {
        const std::uint32_t value = sc.out[static_cast<std::size_t>(b) * n + (q - s)];
        if (row[b] == value) continue;
        on_change(line0 + static_cast<std::uint32_t>(b), q, b0 + b + pq * step, row[b]);
        row[b] = value;
      }
    }
  };

  // Whole lines of the y and z passes: `step` apart element to element, taken in sorted order
  // in blocks of up to kMax lines adjacent in memory (line l + b starts at base(l) + b).
  const auto whole = [&](std::vector<std::uint32_t>& list, int n, int offset, std::size_t step,
                         const std::vector<std::uint32_t>& src, std::vector<std::uint32_t>& dst,
                         auto&& base_of, auto&& on_change) {
    std::sort(list.begin(), list.end());
    for (std::size_t i = 0; i < list.size();) {
      const std::size_t b0 = base_of(list[i]);
      int w = 1;
      while (i + w < list.size() && w < kMax && list[i + w] == list[i] + w &&
             base_of(list[i + w]) == b0 + w)
        ++w;
      span(src, dst, list[i], b0, w, 0, n, 0, n, n, offset, step, on_change);
      i += static_cast<std::size_t>(w);
    }
  };

  // The end runs of every unmarked line of a pass along an axis the box moved along: outputs
  // [0, lo) from the inputs [0, lo + reach) and [n - hi, n) from [n - hi - reach, n), which are
  // all the inputs within reach of them; blocks of lines adjacent in memory as in `whole`.
  const auto endRuns = [&](std::uint32_t lines, int a, int n, int offset, std::size_t step,
                           const std::vector<std::uint32_t>& src, std::vector<std::uint32_t>& dst,
                           const std::vector<std::uint8_t>& marks, auto&& base_of,
                           auto&& on_change) {
    const int segs[2][4] = {{0, std::min(n, lo[a] + reach), 0, lo[a]},
                            {std::max(0, n - hi[a] - reach), n, n - hi[a], n}};
    for (std::uint32_t l = 0; l < lines;) {
      if (marks[l] != 0) {
        ++l;
        continue;
      }
      const std::size_t b0 = base_of(l);
      int w = 1;
      while (l + w < lines && w < kMax && marks[l + w] == 0 && base_of(l + w) == b0 + w) ++w;
      work_.end_lines += static_cast<std::uint64_t>(w);
      for (const auto& sg : segs) {
        const int s = sg[0], e = sg[1], os = sg[2], oe = sg[3];
        if (os < oe) span(src, dst, l, b0, w, s, e, os, oe, n, offset, step, on_change);
      }
      l += static_cast<std::uint32_t>(w);
    }
  };

  // Outputs [lo, hi) of lines updated in part whose raised inputs held the envelope there
  // (with truncation: see "Partial lines"), recomputed from the inputs within reach of them,
  // [lo - r, hi + r); blocks of lines adjacent in memory as in `whole`, each block over the
  // union of its lines' windows (any output recomputed from every input within reach is exact).
  const auto windowed = [&](std::vector<Window>& wins, int n, int offset, std::size_t step,
                            const std::vector<std::uint32_t>& src, std::vector<std::uint32_t>& dst,
                            auto&& base_of, auto&& on_change) {
    for (std::size_t i = 0; i < wins.size();) {
      const std::size_t b0 = base_of(wins[i].line);
      int w = 1;
      int os = wins[i].lo, oe = wins[i].hi;
      while (i + w < wins.size() && w < kMax && wins[i + w].line == wins[i].line + w &&
             base_of(wins[i + w].line) == b0 + w) {
        os = std::min(os, wins[i + w].lo);
        oe = std::max(oe, wins[i + w].hi);
        ++w;
      }
      const std::uint32_t line0 = wins[i].line;
      i += static_cast<std::size_t>(w);
      const int s = std::max(0, os - reach), e = std::min(n, oe + reach);
      span(src, dst, line0, b0, w, s, e, os, oe, n, offset, step, on_change);
    }
    wins.clear();
  };

  // Lines not recomputed whole, from their changed inputs (see the file's opening comment):
  // every change of a line raised to a value whose old parabola was on the envelope (its win
  // region holds a value below the clip) sends the line to `refull`, or with truncation its win
  // region to `rewin` (as do many changes, with the outputs they reach); otherwise each lowered
  // input q' of new value v lowers the output to (q - q')^2 + v on the interval where that is
  // below the output, found by walking the convex h(q) = (q - q')^2 + v - out(q) downhill.
  const auto partial = [&](std::vector<Change>& changes, const std::vector<std::uint8_t>& marks,
                           int a, int n, int offset, std::size_t step,
                           const std::vector<std::uint32_t>& src, std::vector<std::uint32_t>& dst,
                           auto&& base_of, auto&& on_change, std::vector<std::uint32_t>& refull,
                           std::vector<Window>& rewin) -> std::uint64_t {
    // With end runs, only the outputs between them, which no input in them reaches; the runs
    // are recomputed from the inputs afterwards.
    const int first = ends[a] ? lo[a] : 0, last = ends[a] ? n - hi[a] : n;
    // Sorted by (line, q), equal ones in the order recorded: a counting sort by line into a
    // kept buffer (no allocation per update, unlike a stable sort's), then an insertion sort by
    // q of each line's run that will be updated in part (a longer run is recomputed whole).
    bucket_.assign(marks.size() + 1, 0);
    for (const Change& c : changes) ++bucket_[c.line + 1];
    for (std::size_t l = 1; l < bucket_.size(); ++l) bucket_[l] += bucket_[l - 1];
    sorted_.resize(changes.size());
    for (const Change& c : changes) sorted_[bucket_[c.line]++] = c;
    changes.swap(sorted_);
    for (std::size_t i = 0; i < changes.size();) {
      std::size_t j = i;
      while (j < changes.size() && changes[j].line == changes[i].line) ++j;
      if (j - i <= static_cast<std::size_t>(n) / 8)
        for (std::size_t a = i + 1; a < j; ++a)
          for (std::size_t b = a; b > i && changes[b - 1].q > changes[b].q; --b)
            std::swap(changes[b - 1], changes[b]);
      i = j;
    }
    std::uint64_t lines = 0;
    for (std::size_t i = 0; i < changes.size();) {
      std::size_t j = i;
      while (j < changes.size() && changes[j].line == changes[i].line) ++j;
      const std::uint32_t line = changes[i].line;
      if (marks[line] != 0) {  // recomputed whole already
        i = j;
        continue;
      }
      ++lines;
      const std::size_t b0 = base_of(line);
      const auto at = [&](int q) { return b0 + phys(q, offset, n) * step; };
      const auto out = [&](int q) -> std::int64_t {
        ++work_.partial_reads;
        return dst[at(q)];
      };
      // A line whose partial updates read more than a few times its length is cheaper whole
      // (many changes, or wide intervals: a first scan of a region); recomputing it whole
      // after some partial writes is still exact, since it reads only the input.
      const std::uint64_t budget = work_.partial_reads + 4 * static_cast<std::uint64_t>(n);
      bool whole_line = j - i > static_cast<std::size_t>(n) / 8;
      if (whole_line && windows) {
        // Many changes: with truncation only the outputs within reach of them can change.
        int qlo = n, qhi = -1;
        for (std::size_t c = i; c < j; ++c) {
          qlo = std::min(qlo, static_cast<int>(changes[c].q));
          qhi = std::max(qhi, static_cast<int>(changes[c].q));
        }
        const int wlo = std::max(first, qlo - reach), whi = std::min(last, qhi + reach + 1);
        if ((whi - wlo) + 2 * reach < n) {
          if (wlo < whi) rewin.push_back({line, wlo, whi});
          i = j;
          continue;
        }
      }
      int rlo = last, rhi = first;  // with truncation: the raised win regions to recompute
      for (std::size_t c = i; c < j && !whole_line; ++c) {
        if (c > i && changes[c].q == changes[c - 1].q) continue;  // first old value counts
        const int q0 = static_cast<int>(changes[c].q);
        const std::uint32_t now = src[at(q0)];
        if (now <= changes[c].old || changes[c].old == kInf) continue;
        const std::int64_t old = changes[c].old;
        const auto h = [&](int q) {
          const std::int64_t dq = q - q0;
          return dq * dq + old - out(q);
        };
        // h >= 0: its zeros, the old win region
        const auto [zlo, zhi] = sublevel(first, last, q0, h, 1);
        bool held = false;
        for (int q = zlo; q < zhi && !held; ++q)
          if (out(q) < clip_) held = true;
        if (held && windows) {
          rlo = std::min(rlo, zlo);
          rhi = std::max(rhi, zhi);
        } else if (held) {
          whole_line = true;
        }
        if (work_.partial_reads > budget) whole_line = true;
      }
      // A window that reads most of the line: the whole line.
      if (rlo < rhi && (rhi - rlo) + 2 * reach >= n) whole_line = true;
      if (whole_line) {
        refull.push_back(line);
        i = j;
        continue;
      }
      bool sent_whole = false;
      for (std::size_t c = i; c < j; ++c) {
        if (work_.partial_reads > budget) {
          refull.push_back(line);
          sent_whole = true;
          break;
        }
        if (c > i && changes[c].q == changes[c - 1].q) continue;
        const int q0 = static_cast<int>(changes[c].q);
        const std::uint32_t now = src[at(q0)];
        if (now >= changes[c].old || now == kInf) continue;
        const std::int64_t v = now;
        const auto h = [&](int q) {
          const std::int64_t dq = q - q0;
          return dq * dq + v - out(q);
        };
        const auto [wlo, whi] = sublevel(first, last, q0, h, 0);
        for (int q = wlo; q < whi; ++q) {
          const std::int64_t dq = q - q0;
          const std::size_t p = at(q);
          const std::uint32_t old_out = dst[p];
          dst[p] = static_cast<std::uint32_t>(dq * dq + v);
          on_change(line, q, p, old_out);
        }
      }
      if (rlo < rhi && !sent_whole) rewin.push_back({line, rlo, rhi});
      i = j;
    }
    changes.clear();
    return lines;
  };

  // y pass: columns (px, pz), column px + nx pz starting at px + pz nx ny; a changed value at
  // (px, py, pz) is a change of z line px + nx py at logical z of pz.
  const auto ybase = [&](std::uint32_t col) { return col % sy + (col / sy) * sz; };
  const auto ychange = [&](std::uint32_t col, int q, std::size_t, std::uint32_t old) {
    const std::uint32_t pz = col / static_cast<std::uint32_t>(nx);
    const std::uint32_t py = static_cast<std::uint32_t>(phys(q, offset_.y(), ny));
    if (z_all) return;
    const std::uint32_t line = static_cast<std::uint32_t>(col % sy + sy * py);
    const std::uint32_t qz =
        static_cast<std::uint32_t>(logi(static_cast<int>(pz), offset_.z(), nz));
    if (zmark_[line] != 0 || dirty(2, qz)) return;  // recomputed whole, or in an end run
    zchanges_.push_back({line, qz, old});
    if (zchanges_.size() > many) {
      z_all = true;
      zchanges_.clear();
      markAll(zmark_, zlist_);
    }
  };
  whole(ylist_, ny, offset_.y(), sy, g1_, g2_, ybase, ychange);
  std::vector<std::uint32_t> refull;
  std::vector<Window> rewin;
  work_.y_partial =
      partial(ychanges_, ymark_, 1, ny, offset_.y(), sy, g1_, g2_, ybase, ychange, refull, rewin);
  whole(refull, ny, offset_.y(), sy, g1_, g2_, ybase, ychange);
  work_.y_windows = rewin.size();
  windowed(rewin, ny, offset_.y(), sy, g1_, g2_, ybase, ychange);
  if (ends[1]) {
    for (std::uint32_t col : refull) ymark_[col] = 1;
    endRuns(static_cast<std::uint32_t>(ymark_.size()), 1, ny, offset_.y(), sy, g1_, g2_, ymark_,
            ybase, ychange);
    for (std::uint32_t col : refull) ymark_[col] = 0;
  }
  for (std::uint32_t col : ylist_) ymark_[col] = 0;
  work_.y_lines = ylist_.size() + refull.size();
  ylist_.clear();
  refull.clear();

  // z pass: lines (px, py), line px + nx py starting there.
  const auto zbase = [](std::uint32_t line) { return static_cast<std::size_t>(line); };
  const auto zchange = [&](std::uint32_t, int, std::size_t p, std::uint32_t) {
    markChanged(static_cast<std::uint32_t>(p));
  };
  whole(zlist_, nz, offset_.z(), sz, g2_, d_, zbase, zchange);
  work_.z_partial =
      partial(zchanges_, zmark_, 2, nz, offset_.z(), sz, g2_, d_, zbase, zchange, refull, rewin);
  whole(refull, nz, offset_.z(), sz, g2_, d_, zbase, zchange);
  work_.z_windows = rewin.size();
  windowed(rewin, nz, offset_.z(), sz, g2_, d_, zbase, zchange);
  if (ends[2]) {
    for (std::uint32_t line : refull) zmark_[line] = 1;
    endRuns(static_cast<std::uint32_t>(zmark_.size()), 2, nz, offset_.z(), sz, g2_, d_, zmark_,
            zbase, zchange);
    for (std::uint32_t line : refull) zmark_[line] = 0;
  }
  for (std::uint32_t line : zlist_) zmark_[line] = 0;
  work_.z_lines = zlist_.size() + refull.size();
  zlist_.clear();

  for (std::uint32_t p : entered_) markChanged(p);
  entered_.clear();
  for (int a = 0; a < 3; ++a) {
    shifted_[a] = false;
    in_lo_[a] = in_hi_[a] = 0;
  }
  x_moved_ = false;
  return changed_;
}

std::vector<std::uint32_t> IncrementalEdt::logicalField() const {
  std::vector<std::uint32_t> out(d_.size());
  std::size_t i = 0;
  for (int z = 0; z < dims_.z(); ++z)
    for (int y = 0; y < dims_.y(); ++y)
      for (int x = 0; x < dims_.x(); ++x) out[i++] = d_[physical({x, y, z})];
  return out;
}

}  // namespace voxprm
