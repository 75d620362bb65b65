// Surface voxelization by the separating-axis triangle/box test.
//
// Akenine-Moller, "Fast 3D Triangle-Box Overlap Testing", JGT 6(1), 2001: a triangle and a box
// are disjoint iff they are separated along one of 13 axes (the box's 3 face normals, the
// triangle's normal, and the 9 cross products of box and triangle edges); that is the
// separating-axis theorem for two convex polytopes. The test is done in index space (voxel
// edge 1), in double precision; per triangle the 13 axes and the triangle's projection intervals
// are computed once (TriangleAxes), so a voxel costs 13 multiply-adds and comparisons.
//
// Candidates: for each triangle, for each z slab k of its bounding box, the triangle is clipped
// to the slab (Sutherland-Hodgman), then for each y row j of the clipped polygon it is clipped
// again; the voxels of row (j, k) that touch the triangle are exactly those whose x interval
// meets the x range of the twice-clipped polygon, because the triangle's part inside the row's
// slab is that polygon. Slabs are widened by 1e-9 voxel and the x range by one voxel, so the
// clipping only prunes and the SAT decides. Cost: O(rows crossed + voxels touched) per triangle.
//
// Solid fill: scanline flood fill (Smith 1979, 3D spans along x) of the free voxels
// 26-connected to the border and seeds; everything free and unreached becomes occupied.
#include "voxprm/voxel/voxelize.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/parallel.h"

namespace voxprm {

bool triangleBoxOverlap(const Vec3& box_centre, const Vec3& half,
                        const std::array<Vec3, 3>& triangle) {
  const Vec3 v0 = triangle[0] - box_centre, v1 = triangle[1] - box_centre,
             v2 = triangle[2] - box_centre;
  // Box face normals: the triangle's bounding box against the box.
  for (int a = 0; a < 3; ++a) {
    const double lo = std::min({v0[a], v1[a], v2[a]}), hi = std::max({v0[a], v1[a], v2[a]});
    if (lo > half[a] || hi < -half[a]) return false;
  }
  const Vec3 e[3] = {v1 - v0, v2 - v1, v0 - v2};
  // The nine edge x box-axis cross products.
  for (int i = 0; i < 3; ++i) {
    for (int a = 0; a < 3; ++a) {
      Vec3 unit = Vec3::Zero();
      unit[a] = 1.0;
      const Vec3 axis = unit.cross(e[i]);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = half.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  // Triangle plane against the box: the box's projection radius on the normal.
  const Vec3 n = e[0].cross(e[1]);
  const double r = half.dot(n.cwiseAbs());
  const double s = n.dot(v0);
  return std::abs(s) <= r;
}

namespace {

struct Poly {
  int n{0};
  Vec3 p[9];
};

// Keeps the part of `in` with lo <= p[axis] <= hi (Sutherland-Hodgman, two half-spaces).
void clipAxis(const Poly& in, int axis, double lo, double hi, Poly& out) {
  Poly tmp;
  auto clipOne = [axis](const Poly& src, double bound, bool keep_above, Poly& dst) {
    dst.n = 0;
    for (int i = 0; i < src.n; ++i) {
      const Vec3& a = src.p[i];
      const Vec3& b = src.p[(i + 1) % src.n];
      const double da = keep_above ? a[axis] - bound : bound - a[axis];
      const double db = keep_above ? b[axis] - bound : bound - b[axis];
      if (da >= 0) dst.p[dst.n++] = a;
      if ((da >= 0) != (db >= 0)) dst.p[dst.n++] = a + (b - a) * (da / (da - db));
    }
  };
  clipOne(in, lo, true, tmp);
  if (tmp.n == 0) {
    out.n = 0;
    return;
  }
  clipOne(tmp, hi, false, out);
}

void rangeOf(const Poly& poly, int axis, double& lo, double& hi) {
  lo = hi = poly.p[0][axis];
  for (int i = 1; i < poly.n; ++i) {
    lo = std::min(lo, poly.p[i][axis]);
    hi = std::max(hi, poly.p[i][axis]);
  }
}

// Cells [first, last] of an axis whose closed interval [c, c+1] may meet [lo, hi] (widened by
// one cell on each side: clipping is conservative, the SAT decides).
void cellRange(double lo, double hi, int cells, int& first, int& last) {
  const double f = std::floor(lo) - 1.0, l = std::floor(hi) + 1.0;
  first = static_cast<int>(std::clamp(f, -1.0, static_cast<double>(cells)));
  last = static_cast<int>(std::clamp(l, -1.0, static_cast<double>(cells)));
  first = std::max(first, 0);
  last = std::min(last, cells - 1);
}

constexpr double kSlabEps = 1e-9;

// The separating-axis test of one triangle against unit voxels, with everything that does not
// depend on the voxel computed once: for each of the 13 axes a, the triangle's projection
// interval [min a.v, max a.v] widened by the voxel's projection radius r = 0.5 (|ax|+|ay|+|az|).
// A voxel with centre c overlaps iff a.c lies in the widened interval for every axis: that is
// the Akenine-Moller test (min(a.(v - c)) <= r and max(a.(v - c)) >= -r) rearranged.
struct TriangleAxes {
  static constexpr int kAxes = 13;
  double ax[kAxes], ay[kAxes], az[kAxes], lo[kAxes], hi[kAxes];

  // `slack` widens the voxel by that much (index units) on every side.
  explicit TriangleAxes(const std::array<Vec3, 3>& v, double slack = 0.0) {
    const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    Vec3 axes[kAxes];
    int n = 0;
    axes[n++] = e[0].cross(e[1]);  // the triangle's normal: rejects most voxels
    for (const Vec3& edge : e)
      for (int u = 0; u < 3; ++u) axes[n++] = Vec3::Unit(u).cross(edge);
    for (int u = 0; u < 3; ++u) axes[n++] = Vec3::Unit(u);
    for (int a = 0; a < kAxes; ++a) {
      const Vec3& x = axes[a];
      const double p0 = x.dot(v[0]), p1 = x.dot(v[1]), p2 = x.dot(v[2]);
      const double r = (0.5 + slack) * x.cwiseAbs().sum();
      ax[a] = x.x();
      ay[a] = x.y();
      az[a] = x.z();
      lo[a] = std::min({p0, p1, p2}) - r;
      hi[a] = std::max({p0, p1, p2}) + r;
    }
  }
  // base[a] = ay (j + 0.5) + az (k + 0.5) for the row (j, k).
  void rowBase(int j, int k, double* base) const {
    for (int a = 0; a < kAxes; ++a) base[a] = ay[a] * (j + 0.5) + az[a] * (k + 0.5);
  }
  [[nodiscard]] bool overlaps(int i, const double* base) const {
    const double x = i + 0.5;
    for (int a = 0; a < kAxes; ++a) {
      const double t = base[a] + ax[a] * x;
      if (t < lo[a] || t > hi[a]) return false;
    }
    return true;
  }
};

}  // namespace

namespace {

// Calls visit(triangle, voxel) for every voxel of the z slabs [k_begin, k_end) whose closed box
// (widened by `slack` voxels) the triangle touches; skip(voxel) true skips the SAT for a voxel.
template <class Skip, class Visit>
void walkSlabs(const TriangleMesh& mesh, const std::vector<Vec3>& verts, const Vec3i& dims,
               int k_begin, int k_end, double slack, Skip&& skip, Visit&& visit) {
  const std::size_t sy = static_cast<std::size_t>(dims.x()),
                    sz = sy * static_cast<std::size_t>(dims.y());
  Poly tri, slab, row;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const std::array<Vec3, 3> c = {verts[f[0]], verts[f[1]], verts[f[2]]};
    tri.n = 3;
    tri.p[0] = c[0];
    tri.p[1] = c[1];
    tri.p[2] = c[2];
    double zlo, zhi;
    rangeOf(tri, 2, zlo, zhi);
    int k0, k1;
    cellRange(zlo - slack, zhi + slack, dims.z(), k0, k1);
    k0 = std::max(k0, k_begin);
    k1 = std::min(k1, k_end - 1);
    std::optional<TriangleAxes> sat;  // built when the triangle meets a row of these slabs
    for (int k = k0; k <= k1; ++k) {
      clipAxis(tri, 2, k - kSlabEps - slack, k + 1 + kSlabEps + slack, slab);
      if (slab.n == 0) continue;
      double ylo, yhi;
      rangeOf(slab, 1, ylo, yhi);
      int j0, j1;
      cellRange(ylo - slack, yhi + slack, dims.y(), j0, j1);
      for (int j = j0; j <= j1; ++j) {
        clipAxis(slab, 1, j - kSlabEps - slack, j + 1 + kSlabEps + slack, row);
        if (row.n == 0) continue;
        double xlo, xhi;
        rangeOf(row, 0, xlo, xhi);
        int i0, i1;
        cellRange(xlo - slack, xhi + slack, dims.x(), i0, i1);
        const std::size_t line =
            static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(j) * sy;
        if (!sat) sat.emplace(c, slack);
        double base[TriangleAxes::kAxes];
        sat->rowBase(j, k, base);
        for (int i = i0; i <= i1; ++i) {
          const std::size_t v = line + static_cast<std::size_t>(i);
          if (skip(v)) continue;
          if (sat->overlaps(i, base)) visit(t, v);
        }
      }
    }
  }
}

// Voxelizes every triangle into the z slabs [k_begin, k_end). Returns the voxels it set.
std::size_t voxelizeSlabs(const TriangleMesh& mesh, const std::vector<Vec3>& verts,
                          const Vec3i& dims, std::span<std::uint8_t> flags, int k_begin,
                          int k_end) {
  std::size_t count = 0;
  walkSlabs(
      mesh, verts, dims, k_begin, k_end, 0.0,
      [&](std::size_t v) { return (flags[v] & kVoxelOccupied) != 0; },
      [&](std::size_t, std::size_t v) {
        flags[v] |= kVoxelOccupied;
        ++count;
      });
  return count;
}

}  // namespace

std::size_t voxelizeSurface(const TriangleMesh& mesh, const GridGeometry& grid,
                            std::span<std::uint8_t> flags, unsigned threads) {
  VOXPRM_DEMAND(flags.size() == grid.voxelCount(), "flags must have one byte per voxel");
  std::vector<Vec3> verts(mesh.vertices.size());
  for (std::size_t v = 0; v < verts.size(); ++v) verts[v] = grid.toIndexSpace(mesh.vertices[v]);
  threads = resolveThreads(threads);
  std::vector<std::size_t> set_count(threads, 0);
  parallelBlocks(static_cast<std::size_t>(grid.dims().z()), threads,
                 [&](std::size_t k_begin, std::size_t k_end, unsigned t) {
                   set_count[t] = voxelizeSlabs(mesh, verts, grid.dims(), flags,
                                                static_cast<int>(k_begin), static_cast<int>(k_end));
                 });
  std::size_t total = 0;
  for (auto c : set_count) total += c;
  return total;
}

TriangleBins binTriangles(const TriangleMesh& mesh, const GridGeometry& grid, double slack_voxels,
                          unsigned threads, std::uint64_t memory_limit_bytes) {
  VOXPRM_DEMAND(slack_voxels >= 0 && slack_voxels < 1, "triangle bins: slack must be in [0, 1)");
  const std::size_t n = grid.voxelCount();
  VOXPRM_DEMAND(n < std::numeric_limits<std::uint32_t>::max() &&
                    mesh.size() < std::numeric_limits<std::uint32_t>::max(),
                "triangle bins need fewer than 2^32 voxels and triangles");
  requireMemory(4 * (static_cast<std::uint64_t>(n) + 1), memory_limit_bytes, "triangle bins",
                grid.dimsString() + " voxels at 4 B per voxel");
  std::vector<Vec3> verts(mesh.vertices.size());
  for (std::size_t v = 0; v < verts.size(); ++v) verts[v] = grid.toIndexSpace(mesh.vertices[v]);
  threads = resolveThreads(threads);
  // (voxel, triangle) pairs per thread, in slab order; then a counting sort by voxel.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> pairs(threads);
  parallelBlocks(static_cast<std::size_t>(grid.dims().z()), threads,
                 [&](std::size_t k_begin, std::size_t k_end, unsigned t) {
                   walkSlabs(
                       mesh, verts, grid.dims(), static_cast<int>(k_begin), static_cast<int>(k_end),
                       slack_voxels, [](std::size_t) { return false; },
                       [&](std::size_t tri, std::size_t v) {
                         pairs[t].emplace_back(static_cast<std::uint32_t>(v),
                                               static_cast<std::uint32_t>(tri));
                       });
                 });
  std::uint64_t total = 0;
  for (const auto& p : pairs) total += p.size();
  if (total >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("triangle bins: " + std::to_string(total) +
                     " voxel-triangle pairs, more than 2^32 - 1");
  // The pairs held now (8 B each), the offsets and the fill cursors (4 B a cell each), the lists.
  requireMemory(12 * total + 8 * (static_cast<std::uint64_t>(n) + 1), memory_limit_bytes,
                "triangle bins", std::to_string(total) + " voxel-triangle pairs");
  TriangleBins bins;
  bins.offsets.assign(n + 1, 0);
  for (const auto& p : pairs)
    for (const auto& [v, tri] : p) ++bins.offsets[v + 1];
  for (std::size_t v = 0; v < n; ++v) bins.offsets[v + 1] += bins.offsets[v];
  bins.triangles.resize(total);
  std::vector<std::uint32_t> next(bins.offsets.begin(), bins.offsets.end() - 1);
  // One thread walks each voxel's slab, visiting triangles in ascending order, and the
  // counting sort is stable: each voxel's list comes out in ascending triangle order.
  for (const auto& p : pairs)
    for (const auto& [v, tri] : p) bins.triangles[next[v]++] = tri;
  return bins;
}

namespace {

constexpr std::uint64_t kOnes = 0x0101010101010101ULL, kHighs = 0x8080808080808080ULL;

std::uint64_t load8(const std::uint8_t* p) {
  std::uint64_t w;
  std::memcpy(&w, p, 8);
  return w;
}

// First index in [i, end) whose byte is zero, else end (eight bytes at a time).
int findZero(const std::uint8_t* line, int i, int end) {
  for (; i + 8 <= end; i += 8) {
    const std::uint64_t w = load8(line + i);
    if ((w - kOnes) & ~w & kHighs) break;
  }
  for (; i < end; ++i)
    if (line[i] == 0) return i;
  return end;
}

// First index in [i, end) whose byte is not zero, else end.
int findNonZero(const std::uint8_t* line, int i, int end) {
  for (; i + 8 <= end; i += 8)
    if (load8(line + i) != 0) break;
  for (; i < end; ++i)
    if (line[i] != 0) return i;
  return end;
}

}  // namespace

std::size_t fillSolid(const GridGeometry& grid, std::span<std::uint8_t> flags,
                      std::span<const Vec3> free_seeds_world, unsigned threads) {
  VOXPRM_DEMAND(flags.size() == grid.voxelCount(), "flags must have one byte per voxel");
  const int nx = grid.dims().x(), ny = grid.dims().y(), nz = grid.dims().z();
  const std::size_t sy = grid.strideY(), sz = grid.strideZ();
  struct Span {
    int i0, i1, j, k;
  };
  std::vector<Span> stack;
  // Claims the maximal runs of unvisited free voxels of row (j, k) that meet [lo, hi].
  auto claim = [&](int j, int k, int lo, int hi) {
    std::uint8_t* line =
        flags.data() + static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(j) * sy;
    int i = lo;
    while ((i = findZero(line, i, hi + 1)) <= hi) {
      int a = i;
      while (a > 0 && line[a - 1] == 0) --a;
      const int b = findNonZero(line, i + 1, nx) - 1;
      std::memset(line + a, kVoxelVisited, static_cast<std::size_t>(b - a + 1));
      stack.push_back({a, b, j, k});
      i = b + 2;
    }
  };
  auto drain = [&] {
    while (!stack.empty()) {
      const Span s = stack.back();
      stack.pop_back();
      const int lo = std::max(s.i0 - 1, 0), hi = std::min(s.i1 + 1, nx - 1);
      for (int dk = -1; dk <= 1; ++dk) {
        const int k = s.k + dk;
        if (k < 0 || k >= nz) continue;
        for (int dj = -1; dj <= 1; ++dj) {
          const int j = s.j + dj;
          if (j < 0 || j >= ny || (dj == 0 && dk == 0)) continue;
          claim(j, k, lo, hi);
        }
      }
    }
  };
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      if (j == 0 || j == ny - 1 || k == 0 || k == nz - 1) {
        claim(j, k, 0, nx - 1);
      } else {
        claim(j, k, 0, 0);
        claim(j, k, nx - 1, nx - 1);
      }
      drain();
    }
  }
  for (const Vec3& p : free_seeds_world) {
    const auto id = grid.linearAt(p);
    if (!id) continue;
    const Vec3i ijk = grid.voxel(*id);
    claim(ijk.y(), ijk.z(), ijk.x(), ijk.x());
    drain();
  }
  threads = resolveThreads(threads);
  std::vector<std::size_t> filled(threads, 0);
  parallelBlocks(flags.size(), threads, [&](std::size_t b, std::size_t e, unsigned t) {
    std::size_t count = 0;
    for (std::size_t v = b; v < e; ++v) {
      const std::uint8_t f = flags[v];
      count += f == 0;
      flags[v] = f == 0 ? kVoxelOccupied : static_cast<std::uint8_t>(f & ~kVoxelVisited);
    }
    filled[t] = count;
  });
  std::size_t total = 0;
  for (auto c : filled) total += c;
  return total;
}

std::size_t markBorderOccupied(const GridGeometry& grid, std::span<std::uint8_t> flags) {
  VOXPRM_DEMAND(flags.size() == grid.voxelCount(), "flags must have one byte per voxel");
  const int nx = grid.dims().x(), ny = grid.dims().y(), nz = grid.dims().z();
  std::size_t marked = 0;
  auto mark = [&](std::size_t id) {
    if (!(flags[id] & kVoxelOccupied)) {
      flags[id] |= kVoxelOccupied;
      ++marked;
    }
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::size_t row = grid.linear(Vec3i(0, j, k));
      if (j == 0 || j == ny - 1 || k == 0 || k == nz - 1) {
        for (int i = 0; i < nx; ++i) mark(row + static_cast<std::size_t>(i));
      } else {
        mark(row);
        mark(row + static_cast<std::size_t>(nx - 1));
      }
    }
  return marked;
}

}  // namespace voxprm
