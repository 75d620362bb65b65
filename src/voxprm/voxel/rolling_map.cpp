// Rolling occupancy map with an incremental distance field; see rolling_map.h for the model.
// Cost of a scan: the cells its rays walk (each ray clipped to the window) plus one update per
// distinct voxel touched; the distance field's update is IncrementalEdt's.
#include "voxprm/voxel/rolling_map.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/ray_walk.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(VOXPRM_EDT_NO_SIMD)
#include <immintrin.h>
#define VOXPRM_ROLLING_AVX512 1
// Only the functions marked VOXPRM_TARGET_AVX512 use AVX-512 (F, BW, VL); they run after a
// runtime check of the CPU (edtKernelAvailable).
#define VOXPRM_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl")))
#else
#define VOXPRM_ROLLING_AVX512 0
#endif

namespace voxprm {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

/// Clips the segment a -> b (index space) to the box [lo, hi) shrunk by a hair, so that the
/// clipped ends' floors stay inside: Liang-Barsky. @return false when it misses the box
bool clipSegment(Vec3& a, Vec3& b, const Vec3& lo, const Vec3& hi, bool& end_clipped) {
  constexpr double kHair = 1e-9;
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    const double l = lo[i], h = hi[i] - kHair * std::max(1.0, std::abs(hi[i]));
    if (d[i] == 0.0) {
      if (a[i] < l || a[i] > h) return false;
      continue;
    }
    double s0 = (l - a[i]) / d[i], s1 = (h - a[i]) / d[i];
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
    if (t0 > t1) return false;
  }
  end_clipped = t1 < 1.0;
  const Vec3 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  // Rounding can leave an end a hair outside: both ends' cells must be in the box, and a walk
  // between them stays in the box of their cells.
  for (int i = 0; i < 3; ++i) {
    const double l = lo[i], h = hi[i] - kHair * std::max(1.0, std::abs(hi[i]));
    a[i] = std::clamp(a[i], l, h);
    b[i] = std::clamp(b[i], l, h);
  }
  return true;
}

/// Logical voxel -> physical slot of IncrementalEdt's circular layout, by one table per axis
/// (the same index as IncrementalEdt::physical, without its call and wraps in the inner loops).
class SlotTable {
 public:
  SlotTable(const Vec3i& dims, const Vec3i& offset) {
    std::uint32_t stride = 1;
    for (int a = 0; a < 3; ++a) {
      t_[a].resize(static_cast<std::size_t>(dims[a]));
      for (int l = 0; l < dims[a]; ++l) {
        const int p = l + offset[a] < dims[a] ? l + offset[a] : l + offset[a] - dims[a];
        t_[a][static_cast<std::size_t>(l)] = static_cast<std::uint32_t>(p) * stride;
      }
      stride *= static_cast<std::uint32_t>(dims[a]);
    }
  }
  [[nodiscard]] std::uint32_t operator()(int x, int y, int z) const {
    return t_[0][static_cast<std::size_t>(x)] + t_[1][static_cast<std::size_t>(y)] +
           t_[2][static_cast<std::size_t>(z)];
  }
  [[nodiscard]] std::uint32_t operator()(const Vec3i& v) const {
    return (*this)(v.x(), v.y(), v.z());
  }

 private:
  std::vector<std::uint32_t> t_[3];
};

/// The medial test (RollingMap::medialAt's) of the len <= 16 voxels at physical x [x0, x0 + len)
/// of a physical row, as a bit mask: rows[3 (dz + 1) + dy + 1] is the physical row of the
/// neighbour row (dy, dz) (null: outside the window), rows[4] the row itself; x neighbours are
/// the physical ones, cyclic, except that the voxel at seam_l (a bit) has no left neighbour
/// and the one at seam_r no right one (the window's logical ends along x).
std::uint32_t medialChunk(const std::uint32_t* const rows[9], std::uint32_t x0, std::uint32_t len,
                          std::uint32_t nx, std::uint32_t seam_l, std::uint32_t seam_r,
                          int relaxation) {
  std::uint32_t flags = 0;
  for (std::uint32_t b = 0; b < len; ++b) {
    const std::uint32_t x = x0 + b;
    const std::uint32_t d = rows[4][x];
    if (d == 0 || d == kNoSiteSquared) continue;
    const bool has_l = (seam_l >> b & 1u) == 0, has_h = (seam_r >> b & 1u) == 0;
    const std::uint32_t xl = x == 0 ? nx - 1 : x - 1, xh = x + 1 == nx ? 0 : x + 1;
    int uphill = -1;  // the voxel itself is counted below
    for (int r = 0; r < 9; ++r) {
      const std::uint32_t* row = rows[r];
      if (row == nullptr) continue;
      uphill +=
          (row[x] >= d ? 1 : 0) + (has_l && row[xl] >= d ? 1 : 0) + (has_h && row[xh] >= d ? 1 : 0);
    }
    if (uphill <= relaxation) flags |= 1u << b;
  }
  return flags;
}

#if VOXPRM_ROLLING_AVX512
// Loads of 16 values of a physical row r at x0 and of their left and right neighbours, cyclic
// along the row (nx a multiple of 16). The alignr forms are the maskz ones with all lanes on:
// GCC 12's plain forms trip -Wmaybe-uninitialized (GCC bug 105593).
VOXPRM_TARGET_AVX512 inline __m512i at16(const std::uint32_t* r, std::uint32_t x0) {
  return _mm512_loadu_si512(r + x0);
}
VOXPRM_TARGET_AVX512 inline __m512i left16(const std::uint32_t* r, std::uint32_t x0,
                                           std::uint32_t nx) {
  return x0 > 0 ? _mm512_loadu_si512(r + x0 - 1)
                : _mm512_maskz_alignr_epi32(0xFFFF, _mm512_loadu_si512(r),
                                            _mm512_loadu_si512(r + nx - 16), 15);
}
VOXPRM_TARGET_AVX512 inline __m512i right16(const std::uint32_t* r, std::uint32_t x0,
                                            std::uint32_t nx) {
  return x0 + 16 < nx ? _mm512_loadu_si512(r + x0 + 1)
                      : _mm512_maskz_alignr_epi32(0xFFFF, _mm512_loadu_si512(r),
                                                  _mm512_loadu_si512(r + x0), 1);
}

/// medialChunk for len = 16 with AVX-512, nx a multiple of 16: the 6 face neighbours first
/// (most voxels of a smooth field have more than `relaxation` of them uphill), the other 20
/// only for a chunk with a voxel left undecided. The same counts, so the same flags.
VOXPRM_TARGET_AVX512 std::uint32_t medialChunk16(const std::uint32_t* const rows[9],
                                                 std::uint32_t x0, std::uint32_t nx,
                                                 std::uint32_t seam_l, std::uint32_t seam_r,
                                                 int relaxation) {
  constexpr __mmask16 kAll = 0xFFFF;
  const __m512i d = at16(rows[4], x0);
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi32(1);
  const __mmask16 valid =
      _mm512_cmpneq_epu32_mask(d, zero) & _mm512_cmpneq_epu32_mask(d, _mm512_set1_epi32(-1));
  if (valid == 0) return 0;
  const __mmask16 has_l = static_cast<__mmask16>(~seam_l), has_h = static_cast<__mmask16>(~seam_r);
  __m512i up = zero;
#define VOXPRM_COUNT16(keep, v) \
  up = _mm512_mask_add_epi32(up, _mm512_mask_cmpge_epu32_mask(keep, v, d), up, one)
  VOXPRM_COUNT16(has_l, left16(rows[4], x0, nx));
  VOXPRM_COUNT16(has_h, right16(rows[4], x0, nx));
  constexpr int kFaces[4] = {1, 3, 5, 7}, kCorners[4] = {0, 2, 6, 8};
  for (int r : kFaces)
    if (rows[r] != nullptr) VOXPRM_COUNT16(kAll, at16(rows[r], x0));
  const __m512i k = _mm512_set1_epi32(relaxation);
  const __mmask16 open = valid & _mm512_cmple_epi32_mask(up, k);
  if (open == 0) return 0;
  for (int r : kFaces)
    if (rows[r] != nullptr) {
      VOXPRM_COUNT16(has_l, left16(rows[r], x0, nx));
      VOXPRM_COUNT16(has_h, right16(rows[r], x0, nx));
    }
  for (int r : kCorners)
    if (rows[r] != nullptr) {
      VOXPRM_COUNT16(kAll, at16(rows[r], x0));
      VOXPRM_COUNT16(has_l, left16(rows[r], x0, nx));
      VOXPRM_COUNT16(has_h, right16(rows[r], x0, nx));
    }
#undef VOXPRM_COUNT16
  return open & _mm512_cmple_epi32_mask(up, k);
}

/// Bit b: flag byte f[b] is nonzero, for 16 bytes.
VOXPRM_TARGET_AVX512 std::uint32_t flags16(const std::uint8_t* f) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(f));
  return _mm_test_epi8_mask(v, v);
}

/// integrate's update of 64 voxels from their marks (1 passed, 2 hit, 0 untouched), as its
/// scalar apply: the same float operations (std::min and std::max's choices, not vminps's), so
/// the same log-odds. Clears the marks; counts hits and passes. @return the voxels whose site
/// flag (siteOf) changed
VOXPRM_TARGET_AVX512 std::uint64_t applyMarks64(std::uint8_t* mark, float* odds,
                                                const RollingMapConfig& c, std::uint64_t& hits,
                                                std::uint64_t& passes) {
  const __m512i m = _mm512_loadu_si512(mark);
  const __mmask64 touched = _mm512_test_epi8_mask(m, m);
  if (touched == 0) return 0;
  const __mmask64 hit = _mm512_mask_cmpeq_epi8_mask(touched, m, _mm512_set1_epi8(2));
  hits += static_cast<std::uint64_t>(std::popcount(hit));
  passes += static_cast<std::uint64_t>(std::popcount(touched & ~hit));
  _mm512_storeu_si512(mark, _mm512_setzero_si512());
  const __m512 add_hit = _mm512_set1_ps(c.hit), add_miss = _mm512_set1_ps(c.miss);
  const __m512 cmax = _mm512_set1_ps(c.clamp_max), cmin = _mm512_set1_ps(c.clamp_min);
  const __m512 above = _mm512_set1_ps(c.occupied_above);
  const __mmask16 unknown_site = c.unknown_is_occupied ? 0xFFFF : 0;
  std::uint64_t flips = 0;
  for (int k = 0; k < 4; ++k) {
    const __mmask16 t = static_cast<__mmask16>(touched >> (16 * k));
    if (t == 0) continue;
    const __mmask16 h = static_cast<__mmask16>(hit >> (16 * k));
    float* o = odds + 16 * k;
    const __m512 v = _mm512_loadu_ps(o);
    const __mmask16 nan = _mm512_cmp_ps_mask(v, v, _CMP_UNORD_Q);
    const __mmask16 was = (nan & unknown_site) | _mm512_cmp_ps_mask(v, above, _CMP_GT_OQ);
    const __m512 base = _mm512_mask_mov_ps(v, nan, _mm512_setzero_ps());
    // Hit: std::min(base + hit, clamp_max); passed: std::max(base + miss, clamp_min).
    const __m512 up = _mm512_add_ps(base, add_hit), down = _mm512_add_ps(base, add_miss);
    const __m512 hv = _mm512_mask_mov_ps(up, _mm512_cmp_ps_mask(cmax, up, _CMP_LT_OQ), cmax);
    const __m512 pv = _mm512_mask_mov_ps(down, _mm512_cmp_ps_mask(down, cmin, _CMP_LT_OQ), cmin);
    const __m512 nv = _mm512_mask_mov_ps(pv, h, hv);
    _mm512_mask_storeu_ps(o, t, nv);
    const __mmask16 is = _mm512_cmp_ps_mask(nv, above, _CMP_GT_OQ);
    flips |= static_cast<std::uint64_t>(static_cast<__mmask16>((was ^ is) & t)) << (16 * k);
  }
  return flips;
}
#endif

/// Amanatides and Woo's walk from a's cell to b's (index space, both cells in the window of
/// lattice voxels lo + [0, n)), as walkSegment: the same t_max arithmetic, the same tie order
/// (x, y, z), so the same cells. A specialisation, not a walkSegment callback, because it is
/// the scan's inner loop: a callback that rebuilt the slot from the cell, or one told the axis
/// stepped (t_max in arrays), made integrate 1.7x and 2.4x slower (Apartment, 256^3: 133 and
/// 189 ms a scan against 80). visit(slot) gets each cell's physical slot of the
/// circular layout (phys_of: logical -> physical coordinate per axis). @return the cells visited
template <class Visit>
std::uint64_t walkSlots(const Vec3& a, const Vec3& b, const Vec3i& lo, const Vec3i& n,
                        const std::vector<int> (&phys_of)[3], Visit&& visit,
                        std::uint32_t& last_slot) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int cell[3], remaining[3], pc[3];
  double t_max[3], t_delta[3];
  bool up[3];
  for (int i = 0; i < 3; ++i) {
    cell[i] = static_cast<int>(std::floor(a[i]));
    const int last = static_cast<int>(std::floor(b[i]));
    const double d = b[i] - a[i];
    up[i] = d > 0;
    if (d > 0) {
      t_delta[i] = 1.0 / d;
      t_max[i] = (cell[i] + 1 - a[i]) / d;
    } else if (d < 0) {
      t_delta[i] = -1.0 / d;
      t_max[i] = (cell[i] - a[i]) / d;
    } else {
      t_delta[i] = kInf;
      t_max[i] = kInf;
    }
    remaining[i] = std::abs(last - cell[i]);
    if (remaining[i] == 0) t_max[i] = kInf;
    pc[i] = phys_of[i][static_cast<std::size_t>(cell[i] - lo[i])];
  }
  const std::int64_t unit[3] = {1, n.x(), std::int64_t{n.x()} * n.y()};
  std::int64_t slot = pc[0] + unit[1] * pc[1] + unit[2] * pc[2];
  visit(static_cast<std::uint32_t>(slot));
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  int rx = remaining[0], ry = remaining[1], rz = remaining[2];
  const std::uint64_t cells = 1 + static_cast<std::uint64_t>(rx + ry + rz);
  // One axis's step: the coordinate and the slot move by one, wrapping at the physical end.
  const auto step = [&](int i) {
    if (up[i]) {
      if (++pc[i] == n[i]) {
        pc[i] = 0;
        slot -= (n[i] - 1) * unit[i];
      } else {
        slot += unit[i];
      }
    } else {
      if (--pc[i] < 0) {
        pc[i] = n[i] - 1;
        slot += (n[i] - 1) * unit[i];
      } else {
        slot -= unit[i];
      }
    }
  };
  for (std::uint64_t left = cells - 1; left > 0; --left) {
    if (!(ty < tx) && !(tz < tx)) {
      step(0);
      tx = --rx == 0 ? kInf : tx + t_delta[0];
    } else if (!(tz < ty)) {
      step(1);
      ty = --ry == 0 ? kInf : ty + t_delta[1];
    } else {
      step(2);
      tz = --rz == 0 ? kInf : tz + t_delta[2];
    }
    visit(static_cast<std::uint32_t>(slot));
  }
  last_slot = static_cast<std::uint32_t>(slot);
  return cells;
}

}  // namespace

RollingMap::RollingMap(const RollingMapConfig& config, const Vec3& centre_world)
    : config_(config),
      lo_(latticeVoxel(centre_world) - config.dims / 2),
      grid_(config.lattice_origin + lo_.cast<double>() * config.voxel_size, config.voxel_size,
            config.dims),
      edt_(config.dims,
           {.truncation = config.truncation, .outside_is_site = config.unknown_is_occupied}) {
  VOXPRM_DEMAND(config.voxel_size > 0 && std::isfinite(config.voxel_size),
                "RollingMap: positive voxel size");
  VOXPRM_DEMAND(config.relaxation >= 0 && config.relaxation <= 26, "RollingMap: relaxation 0..26");
  const std::size_t n = static_cast<std::size_t>(config.dims.prod());
  odds_.assign(n, kUnknown);
  mark_.assign(n, 0);
  medial_.assign(n, 0);
  if (config.medial_distance) medial_edt_.emplace(config.dims);
  if (config.unknown_is_occupied)
    for (int k = 0; k < config.dims.z(); ++k)
      for (int j = 0; j < config.dims.y(); ++j)
        for (int i = 0; i < config.dims.x(); ++i) edt_.setSite({i, j, k}, true);
  (void)updateDistance();
}

Vec3i RollingMap::latticeVoxel(const Vec3& p_world) const {
  const Vec3 x = (p_world - config_.lattice_origin) / config_.voxel_size;
  return {static_cast<int>(std::floor(x.x())), static_cast<int>(std::floor(x.y())),
          static_cast<int>(std::floor(x.z()))};
}

Vec3 RollingMap::centre(const Vec3i& c) const {
  return config_.lattice_origin + (c.cast<double>() + Vec3::Constant(0.5)) * config_.voxel_size;
}

bool RollingMap::inWindow(const Vec3i& c) const {
  const Vec3i v = c - lo_;
  return (v.array() >= 0).all() && (v.array() < config_.dims.array()).all();
}

Vec3i RollingMap::moveTo(const Vec3& centre_world) {
  const Vec3i lo = latticeVoxel(centre_world) - config_.dims / 2;
  const Vec3i by = lo - lo_;
  if (by == Vec3i::Zero()) return by;
  // Entering slots come in unknown and not medial (updateDistance decides); the medial field
  // resets them to "no site" the same way.
  for (std::uint32_t p : edt_.shift(by, config_.unknown_is_occupied)) {
    odds_[p] = kUnknown;
    if (medial_[p] != 0) --medial_count_;
    medial_[p] = 0;
  }
  if (medial_edt_) (void)medial_edt_->shift(by, false);
  lo_ = lo;
  grid_ = GridGeometry(config_.lattice_origin + lo_.cast<double>() * config_.voxel_size,
                       config_.voxel_size, config_.dims);
  // The faces on the side the window moved from hold voxels whose neighbours left.
  const Vec3i& n = config_.dims;
  for (int a = 0; a < 3; ++a) {
    if (by[a] == 0) continue;
    const int face = by[a] > 0 ? 0 : n[a] - 1;
    Vec3i v;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    v[a] = face;
    for (v[c] = 0; v[c] < n[c]; ++v[c])
      for (v[b] = 0; v[b] < n[b]; ++v[b]) face_slots_.push_back(edt_.physical(v));
  }
  return by;
}

Vec3i RollingMap::moveTo(const Vec3& centre_world, int slack) {
  VOXPRM_DEMAND(slack >= 0, "RollingMap::moveTo: slack >= 0");
  const Vec3i off = latticeVoxel(centre_world) - (lo_ + config_.dims / 2);
  if (off.cwiseAbs().maxCoeff() <= slack) return Vec3i::Zero();
  return moveTo(centre_world);
}

template <class F>
void RollingMap::forEachNeighbour(const Vec3i& v, F&& f) const {
  const Vec3i& n = config_.dims;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        const Vec3i u = v + Vec3i(di, dj, dk);
        if ((u.array() >= 0).all() && (u.array() < n.array()).all()) f(u);
      }
}

bool RollingMap::medialAt(const Vec3i& v) const {
  const std::uint32_t d = edt_.squared(v);
  if (d == 0 || d == kNoSiteSquared) return false;
  // Outside the window counts as an obstacle (distance 0), as markMedial's border: skipped.
  int uphill = 0;
  forEachNeighbour(v, [&](const Vec3i& u) { uphill += edt_.squared(u) >= d ? 1 : 0; });
  return uphill <= config_.relaxation;
}

const std::vector<std::uint32_t>& RollingMap::updateDistance() {
  const std::vector<std::uint32_t>& changed = edt_.update();
  // The medial flag is re-tested for the voxels whose distance changed, the faces the window
  // left, and their 26 neighbours. With few changes they are listed once each (mark_'s scan
  // bits are 0 between scans, so an upper bit marks the listed ones), with the neighbours' slots
  // from per-axis tables; with many, by chunks of 16 voxels of a row (retestChunks). The test is
  // medialAt's either way.
  const Vec3i& n = config_.dims;
  const SlotTable slot_of(n, edt_.offset());
  const auto retest = [&](std::uint32_t q, const Vec3i& u) {
    // medialAt(u): a positive, finite distance with at most `relaxation` neighbours in the
    // window at least as far (the outside counts as an obstacle).
    std::uint8_t m = 0;
    const std::uint32_t d = edt_.squaredAt(q);
    if (d != 0 && d != kNoSiteSquared) {
      int uphill = -1;  // the voxel itself is counted below
      const int z0 = std::max(u.z() - 1, 0), z1 = std::min(u.z() + 1, n.z() - 1);
      const int y0 = std::max(u.y() - 1, 0), y1 = std::min(u.y() + 1, n.y() - 1);
      const int x0 = std::max(u.x() - 1, 0), x1 = std::min(u.x() + 1, n.x() - 1);
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) uphill += edt_.squaredAt(slot_of(x, y, z)) >= d ? 1 : 0;
      m = uphill <= config_.relaxation ? 1 : 0;
    }
    setMedial(q, u, m);
  };
  const std::size_t voxels = mark_.size();
  if ((changed.size() + face_slots_.size()) * 64 < voxels) {
    // Few changes: a list of the voxels to re-test, built from each change's 3 x 3 x 3 block.
    constexpr std::uint8_t kListed = 4;
    retest_.clear();
    retest_at_.clear();
    const auto around = [&](std::uint32_t p) {
      const Vec3i v = edt_.logical(p);
      const int z0 = std::max(v.z() - 1, 0), z1 = std::min(v.z() + 1, n.z() - 1);
      const int y0 = std::max(v.y() - 1, 0), y1 = std::min(v.y() + 1, n.y() - 1);
      const int x0 = std::max(v.x() - 1, 0), x1 = std::min(v.x() + 1, n.x() - 1);
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const std::uint32_t q = slot_of(x, y, z);
            if ((mark_[q] & kListed) != 0) continue;
            mark_[q] |= kListed;
            retest_.push_back(q);
            retest_at_.emplace_back(x, y, z);
          }
    };
    for (std::uint32_t p : changed) around(p);
    for (std::uint32_t p : face_slots_) around(p);
    for (std::size_t t = 0; t < retest_.size(); ++t) {
      mark_[retest_[t]] = 0;
      retest(retest_[t], retest_at_[t]);
    }
  } else {
    // Many changes (a move, a noisy scan): the voxels to re-test in chunks of 16 along a
    // physical row. A change marks the chunks of its slot and of its two x neighbours in the
    // physical layout; the marks are dilated over the 3 x 3 neighbour rows (y, z), and every
    // voxel of a marked chunk is re-tested (medialChunk). The dilation wraps around the physical
    // ends, so it also marks across the window's seam (logical 0 next to n - 1): a superset of
    // the 3 x 3 x 3 blocks, and re-testing a voxel whose neighbourhood did not change leaves its
    // flag as it was. The faces the window left are re-tested themselves, undilated.
    retestChunks(changed);
  }
  face_slots_.clear();
  if (medial_edt_) (void)medial_edt_->update();
  return changed;
}

void RollingMap::setMedial(std::uint32_t q, const Vec3i& u, std::uint8_t m) {
  if (medial_[q] == m) return;
  medial_[q] = m;
  if (m != 0)
    ++medial_count_;
  else
    --medial_count_;
  if (medial_edt_) medial_edt_->setSite(u, m != 0);
}

void RollingMap::retestChunks(const std::vector<std::uint32_t>& changed) {
  const Vec3i& n = config_.dims;
  const std::uint32_t nx = static_cast<std::uint32_t>(n.x());
  const std::size_t ny = static_cast<std::size_t>(n.y()), nz = static_cast<std::size_t>(n.z());
  const std::size_t words = (static_cast<std::size_t>(nx) + 16 * 64 - 1) / (16 * 64);
  chunk_marks_.assign(ny * nz * words, 0);
  chunk_dilated_.resize(ny * nz * words);  // every word written below
  std::uint64_t* cm = chunk_marks_.data();
  std::uint64_t* cd = chunk_dilated_.data();
  // The row p / nx by a double reciprocal: (p + 1/2) / nx is at least 1 / (2 nx) >= 2^-13 from
  // an integer and the product's error below 2^-20, so the floor is exact.
  const double inv = 1.0 / nx;
  const auto set = [&](std::uint64_t* m, std::size_t row, std::uint32_t px) {
    m[row * words + (px >> 10)] |= std::uint64_t{1} << ((px >> 4) & 63);
  };
  for (std::uint32_t p : changed) {
    const std::uint32_t row = static_cast<std::uint32_t>((p + 0.5) * inv);
    const std::uint32_t px = p - row * nx;
    set(cm, row, px);
    set(cm, row, px == 0 ? nx - 1 : px - 1);
    set(cm, row, px + 1 == nx ? 0 : px + 1);
  }
  // Dilation over the rows, y then z (cyclic in the physical layout).
  for (std::size_t pz = 0; pz < nz; ++pz)
    for (std::size_t py = 0; py < ny; ++py) {
      const std::size_t r = py + ny * pz;
      const std::size_t rl = (py == 0 ? ny - 1 : py - 1) + ny * pz;
      const std::size_t rh = (py + 1 == ny ? 0 : py + 1) + ny * pz;
      for (std::size_t w = 0; w < words; ++w)
        cd[r * words + w] = cm[rl * words + w] | cm[r * words + w] | cm[rh * words + w];
    }
  const std::size_t slab = ny * words;
  for (std::size_t pz = 0; pz < nz; ++pz) {
    const std::uint64_t* l = cd + (pz == 0 ? nz - 1 : pz - 1) * slab;
    const std::uint64_t* c = cd + pz * slab;
    const std::uint64_t* h = cd + (pz + 1 == nz ? 0 : pz + 1) * slab;
    std::uint64_t* out = cm + pz * slab;
    for (std::size_t i = 0; i < slab; ++i) out[i] = l[i] | c[i] | h[i];
  }
  for (std::uint32_t p : face_slots_) {
    const std::uint32_t row = static_cast<std::uint32_t>((p + 0.5) * inv);
    set(cm, row, p - row * nx);
  }
  // The sweep: each marked chunk's 16 voxels, from the physical rows of the row's (up to) 9
  // neighbour rows in the window.
  const std::uint32_t* D = edt_.squaredData();
#if VOXPRM_ROLLING_AVX512
  const bool simd = nx % 16 == 0 && detail::edtKernelAvailable(detail::EdtKernel::avx512);
#endif
  // The physical x of logical x 0 and of logical nx - 1.
  const std::uint32_t seam_l = static_cast<std::uint32_t>(edt_.offset().x());
  const std::uint32_t seam_r = (seam_l + nx - 1) % nx;
  const std::uint32_t* rows[9];
  for (std::size_t r = 0; r < ny * nz; ++r) {
    const std::uint64_t* w = cm + r * words;
    bool any = false;
    for (std::size_t i = 0; i < words; ++i) any = any || w[i] != 0;
    if (!any) continue;
    const Vec3i at = edt_.logical(static_cast<std::uint32_t>(r * nx));  // y and z of the row
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = at.y() + dy, z = at.z() + dz;
        rows[(dz + 1) * 3 + dy + 1] = y < 0 || y >= n.y() || z < 0 || z >= n.z()
                                          ? nullptr
                                          : D + (edt_.physical(Vec3i(0, y, z)) - seam_l);
      }
    for (std::size_t i = 0; i < words; ++i)
      for (std::uint64_t bits = w[i]; bits != 0; bits &= bits - 1) {
        const std::uint32_t x0 = static_cast<std::uint32_t>(
            16 * (64 * i + static_cast<std::size_t>(std::countr_zero(bits))));
        const std::uint32_t len = std::min<std::uint32_t>(16, nx - x0);
        const std::uint32_t sl = seam_l - x0 < len ? 1u << (seam_l - x0) : 0;
        const std::uint32_t sr = seam_r - x0 < len ? 1u << (seam_r - x0) : 0;
        const std::uint32_t q0 = static_cast<std::uint32_t>(r * nx + x0);
        const std::uint8_t* f = medial_.data() + q0;
        std::uint32_t flags = 0, now = 0;  // the chunk's new and current medial flags
#if VOXPRM_ROLLING_AVX512
        if (simd) {
          flags = medialChunk16(rows, x0, nx, sl, sr, config_.relaxation);
          now = flags16(f);
        } else
#endif
        {
          flags = medialChunk(rows, x0, len, nx, sl, sr, config_.relaxation);
          for (std::uint32_t b = 0; b < len; ++b) now |= (f[b] != 0 ? 1u : 0u) << b;
        }
        for (std::uint32_t diff = flags ^ now; diff != 0; diff &= diff - 1) {
          const std::uint32_t b = static_cast<std::uint32_t>(std::countr_zero(diff));
          setMedial(q0 + b, edt_.logical(q0 + b), static_cast<std::uint8_t>((flags >> b) & 1u));
        }
      }
  }
}

void RollingMap::setLogOdds(const Vec3i& c, float log_odds) {
  const std::uint32_t p = slot(c);
  odds_[p] = log_odds;
  const bool site = siteOf(log_odds);
  if (site != edt_.siteAt(p)) edt_.setSite(c - lo_, site);
}

std::uint32_t RollingMap::slotOf(std::size_t id) const {
  const std::size_t nx = static_cast<std::size_t>(config_.dims.x());
  const std::size_t ny = static_cast<std::size_t>(config_.dims.y());
  return edt_.physical({static_cast<int>(id % nx), static_cast<int>((id / nx) % ny),
                        static_cast<int>(id / (nx * ny))});
}

double RollingMap::metres(std::uint32_t squared) const {
  if (squared == kNoSiteSquared) return std::numeric_limits<double>::infinity();
  // The same float operations as distanceTransform's last step, so that the values are equal
  // to a dense VoxelMap's bit for bit.
  return std::sqrt(static_cast<float>(squared)) * static_cast<float>(config_.voxel_size);
}

bool RollingMap::occupied(std::size_t id) const { return edt_.siteAt(slotOf(id)); }
bool RollingMap::medial(std::size_t id) const { return medial_[slotOf(id)] != 0; }
double RollingMap::voxelDistance(std::size_t id) const {
  return metres(edt_.squaredAt(slotOf(id)));
}
double RollingMap::voxelMedialDistance(std::size_t id) const {
  VOXPRM_DEMAND(medial_edt_.has_value(), "RollingMap: built without the medial distance");
  return metres(medial_edt_->squaredAt(slotOf(id)));
}
std::size_t RollingMap::freeVoxelCount() const {
  return static_cast<std::size_t>(config_.dims.prod()) - edt_.siteCount();
}

std::vector<std::size_t> RollingMap::select(const VoxelQuery& q) const {
  VOXPRM_DEMAND(medial_edt_.has_value() || !std::isfinite(q.max_medial_distance_m),
                "RollingMap::select: a medial band needs the medial distance");
  std::vector<std::size_t> out;
  const std::size_t n = grid_.voxelCount();
  for (std::size_t id = 0; id < n; ++id) {
    const std::uint32_t p = slotOf(id);
    if (q.free_only && edt_.siteAt(p)) continue;
    if (q.medial_only && medial_[p] == 0) continue;
    const double d = metres(edt_.squaredAt(p));
    if (d < q.min_clearance_m || d > q.max_clearance_m) continue;
    if (medial_edt_ && !(metres(medial_edt_->squaredAt(p)) <= q.max_medial_distance_m)) continue;
    if (q.box_world && !q.box_world->contains(grid_.centre(id))) continue;
    out.push_back(id);
  }
  return out;
}

ScanStats RollingMap::integrate(const Pose& sensor, std::span<const Vec3> points_sensor) {
  ScanStats st;
  st.points = points_sensor.size();
  const double h = config_.voxel_size;
  const Vec3 lo = lo_.cast<double>(), hi = (lo_ + config_.dims).cast<double>();
  const Vec3 origin_index = (sensor.p - config_.lattice_origin) / h;
  hits_.clear();
  // Per axis: the physical coordinate of each logical one, the slot step of one voxel, and the
  // slot step from the physical end back to 0 (negated: from 0 to the end).
  const Vec3i& n = config_.dims;
  std::vector<int> phys_of[3];
  for (int i = 0; i < 3; ++i)
    for (int l = 0; l < n[i]; ++l) phys_of[i].push_back((l + edt_.offset()[i]) % n[i]);
  std::uint32_t last_slot = 0;
  for (const Vec3& ps : points_sensor) {
    if (!ps.allFinite()) {
      ++st.dropped_invalid;
      continue;
    }
    const double range = ps.norm();
    if (range < config_.min_range) {
      ++st.dropped_near;
      continue;
    }
    bool hit = true;
    Vec3 pw = sensor.apply(ps);
    if (range > config_.max_range) {
      pw = sensor.p + (pw - sensor.p) * (config_.max_range / range);
      hit = false;
      ++st.max_range_rays;
    }
    Vec3 a = origin_index, b = (pw - config_.lattice_origin) / h;
    bool end_clipped = false;
    if (!clipSegment(a, b, lo, hi, end_clipped)) continue;
    if (end_clipped) hit = false;  // the hit lies outside the window
    // walkSegment's walk (ray_walk.h: the same arithmetic, so the same cells), with the cell's
    // physical slot kept by steps of +-1 voxel along the axis stepped, wrapping at the physical
    // ends, and t_max in registers. The clipped ends' cells are in the window (clipSegment), and
    // a walk stays in the box of its two end cells.
    // Marks only (a store, no load): which voxels a scan touched is found by the sweep below,
    // and the hits are marked after every walk, so that a later ray passing through a hit
    // voxel does not undo it.
    st.cells_walked += walkSlots(
        a, b, lo_, n, phys_of, [&](std::uint32_t slot) { mark_[slot] = 1; }, last_slot);
    if (hit) hits_.push_back(last_slot);
  }
  for (std::uint32_t p : hits_) mark_[p] = 2;
  // The window's marks, 8 at a time (a scan touches a few per cent of it).
  const std::size_t voxels = mark_.size();
  const auto apply = [&](std::size_t p) {
    const bool was_site = siteOf(odds_[p]);
    float& o = odds_[p];
    const float base = std::isnan(o) ? 0.0f : o;
    if (mark_[p] == 2) {
      o = std::min(base + config_.hit, config_.clamp_max);
      ++st.hit_voxels;
    } else {
      o = std::max(base + config_.miss, config_.clamp_min);
      ++st.free_voxels;
    }
    mark_[p] = 0;
    const bool is_site = siteOf(o);
    if (is_site != was_site) {
      edt_.setSite(edt_.logical(static_cast<std::uint32_t>(p)), is_site);
      ++st.site_changes;
    }
  };
  std::size_t p = 0;
#if VOXPRM_ROLLING_AVX512
  if (detail::edtKernelAvailable(detail::EdtKernel::avx512)) {
    // 64 at a time in AVX-512 (the same operations); the site changes one by one.
    std::uint64_t hits = 0, passes = 0;
    for (; p + 64 <= voxels; p += 64)
      for (std::uint64_t flips =
               applyMarks64(mark_.data() + p, odds_.data() + p, config_, hits, passes);
           flips != 0; flips &= flips - 1) {
        const std::uint32_t q =
            static_cast<std::uint32_t>(p) + static_cast<std::uint32_t>(std::countr_zero(flips));
        edt_.setSite(edt_.logical(q), siteOf(odds_[q]));
        ++st.site_changes;
      }
    st.hit_voxels += hits;
    st.free_voxels += passes;
  }
#endif
  for (; p + 8 <= voxels; p += 8) {
    std::uint64_t word;
    std::memcpy(&word, mark_.data() + p, 8);
    if (word == 0) continue;
    for (std::size_t q = p; q < p + 8; ++q)
      if (mark_[q] != 0) apply(q);
  }
  for (; p < voxels; ++p)
    if (mark_[p] != 0) apply(p);
  return st;
}

}  // namespace voxprm
