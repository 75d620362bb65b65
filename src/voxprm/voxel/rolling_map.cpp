// Rolling occupancy map with an incremental distance field; see rolling_map.h for the model.
// Cost of a scan: the cells its rays walk (each ray clipped to the window) plus one update per
// distinct voxel touched; the distance field's update is IncrementalEdt's.
#include "voxprm/voxel/rolling_map.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/voxel/ray_walk.h"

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
  // left, and their 26 neighbours, once each. mark_'s scan bits are 0 between scans, so its
  // upper bits hold the to-do marks. The test is medialAt's, with the neighbours' slots from
  // per-axis tables.
  const Vec3i& n = config_.dims;
  const SlotTable slot_of(n, edt_.offset());
  // Sets the medial flag of slot q (logical u) to m, keeping the count and the medial field's
  // sites.
  const auto setMedial = [&](std::uint32_t q, const Vec3i& u, std::uint8_t m) {
    if (medial_[q] == m) return;
    medial_[q] = m;
    if (m != 0)
      ++medial_count_;
    else
      --medial_count_;
    if (medial_edt_) medial_edt_->setSite(u, m != 0);
  };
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
    // Many changes (a move, a first scan): mark them, dilate the marks by one voxel along each
    // axis in the physical layout, and sweep. The dilation wraps around the physical ends, so
    // it also marks across the window's seam (logical 0 next to n - 1): a superset of the
    // blocks, and re-testing a voxel whose inputs did not change leaves its flag as it is.
    constexpr std::uint8_t kChanged = 8, kX = 16, kXY = 32, kXYZ = 64;
    for (std::uint32_t p : changed) mark_[p] = kChanged;
    for (std::uint32_t p : face_slots_) mark_[p] = kChanged;
    const std::size_t nx = static_cast<std::size_t>(n.x()), ny = static_cast<std::size_t>(n.y());
    const std::size_t nz = static_cast<std::size_t>(n.z()), sz = nx * ny;
    std::uint8_t* m = mark_.data();
    // Sets bit `out` of m[i] when bit `in` is set in m[i - s], m[i] or m[i + s], for the cells
    // of `count` consecutive lines of `len` elements `s` apart, cyclic along the line.
    const auto dilate = [&](std::size_t len, std::size_t s, std::size_t line_step,
                            std::size_t lines, std::size_t inner, std::uint8_t in,
                            std::uint8_t out) {
      const int shift = std::countr_zero(static_cast<unsigned>(out)) -
                        std::countr_zero(static_cast<unsigned>(in));
      for (std::size_t l = 0; l < lines; ++l) {
        std::uint8_t* base = m + l * line_step;
        for (std::size_t q = 0; q < len; ++q) {
          std::uint8_t* c = base + q * s;
          const std::uint8_t* lo = base + (q == 0 ? len - 1 : q - 1) * s;
          const std::uint8_t* hi = base + (q + 1 == len ? 0 : q + 1) * s;
          for (std::size_t i = 0; i < inner; ++i)
            c[i] |= static_cast<std::uint8_t>(((lo[i] | c[i] | hi[i]) & in) << shift);
        }
      }
    };
    {  // rows, from a copy of each so that the loop vectorises
      std::vector<std::uint8_t> r(nx + 2);
      for (std::size_t l = 0; l < ny * nz; ++l) {
        std::uint8_t* row = m + l * nx;
        std::copy(row, row + nx, r.begin() + 1);
        r[0] = row[nx - 1];
        r[nx + 1] = row[0];
        for (std::size_t q = 0; q < nx; ++q)
          row[q] |= static_cast<std::uint8_t>(((r[q] | r[q + 1] | r[q + 2]) & kChanged) << 1);
      }
    }
    dilate(ny, nx, sz, nz, nx, kX, kXY);  // columns, a row of x at a time
    dilate(nz, sz, 0, 1, sz, kXY, kXYZ);  // lines, a slab at a time
    // Logical coordinate of each physical one, per axis.
    std::vector<int> lx(nx), ly(ny), lz(nz);
    const Vec3i& o = edt_.offset();
    for (std::size_t i = 0; i < nx; ++i) lx[i] = static_cast<int>((i + nx - o.x()) % nx);
    for (std::size_t i = 0; i < ny; ++i) ly[i] = static_cast<int>((i + ny - o.y()) % ny);
    for (std::size_t i = 0; i < nz; ++i) lz[i] = static_cast<int>((i + nz - o.z()) % nz);
    // The sweep re-tests a row's marked voxels from the physical rows of its (up to) 9
    // neighbour rows in the window, found once per row: the same test as retest's.
    std::uint32_t nrow[9];
    for (std::size_t pz = 0; pz < nz; ++pz)
      for (std::size_t py = 0; py < ny; ++py) {
        const std::size_t row = nx * (py + ny * pz);
        int rows = -1;  // the neighbour rows, found at the row's first marked voxel
        for (std::size_t px = 0; px < nx; ++px) {
          if ((m[row + px] & kXYZ) == 0) continue;
          if (rows < 0) {
            rows = 0;
            for (int dz = -1; dz <= 1; ++dz) {
              const int z = lz[pz] + dz;
              if (z < 0 || z >= n.z()) continue;
              for (int dy = -1; dy <= 1; ++dy) {
                const int y = ly[py] + dy;
                if (y < 0 || y >= n.y()) continue;
                nrow[rows++] = slot_of(0, y, z) - static_cast<std::uint32_t>(o.x());  // x = 0
              }
            }
          }
          const Vec3i u(lx[px], ly[py], lz[pz]);
          const std::uint32_t q = static_cast<std::uint32_t>(row + px);
          const std::uint32_t d = edt_.squaredAt(q);
          std::uint8_t flag = 0;
          if (d != 0 && d != kNoSiteSquared) {
            // Physical x of the logical neighbours; one outside the window is left out.
            const bool has_l = u.x() > 0, has_h = u.x() + 1 < n.x();
            const std::uint32_t xl = static_cast<std::uint32_t>(px == 0 ? nx - 1 : px - 1);
            const std::uint32_t xh = static_cast<std::uint32_t>(px + 1 == nx ? 0 : px + 1);
            const std::uint32_t xc = static_cast<std::uint32_t>(px);
            int uphill = -1;  // the voxel itself is counted below
            for (int r = 0; r < rows; ++r) {
              const std::uint32_t b = nrow[r];
              uphill += (edt_.squaredAt(b + xc) >= d ? 1 : 0) +
                        (has_l && edt_.squaredAt(b + xl) >= d ? 1 : 0) +
                        (has_h && edt_.squaredAt(b + xh) >= d ? 1 : 0);
            }
            flag = uphill <= config_.relaxation ? 1 : 0;
          }
          setMedial(q, u, flag);
        }
      }
    std::fill(mark_.begin(), mark_.end(), 0);
  }
  face_slots_.clear();
  if (medial_edt_) (void)medial_edt_->update();
  return changed;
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
