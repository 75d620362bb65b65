#include "voxprm/voxel/voxelize.h"

#include <gtest/gtest.h>

#include <vector>

#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

// An independent separating-axis test written the textbook way: project the 3 triangle
// corners and the 8 box corners on each of the 13 axes and look for a gap.
bool referenceOverlap(const Aabb& b, const std::array<Vec3, 3>& t) {
  std::vector<Vec3> axes = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  const Vec3 e[3] = {t[1] - t[0], t[2] - t[1], t[0] - t[2]};
  axes.push_back(e[0].cross(e[1]));
  for (const Vec3& edge : e)
    for (int u = 0; u < 3; ++u) axes.push_back(edge.cross(Vec3::Unit(u)));
  for (const Vec3& a : axes) {
    if (a.squaredNorm() == 0.0) continue;
    double tlo = 1e300, thi = -1e300, blo = 1e300, bhi = -1e300;
    for (const Vec3& p : t) {
      tlo = std::min(tlo, a.dot(p));
      thi = std::max(thi, a.dot(p));
    }
    for (int c = 0; c < 8; ++c) {
      const Vec3 p(c & 1 ? b.max.x() : b.min.x(), c & 2 ? b.max.y() : b.min.y(),
                   c & 4 ? b.max.z() : b.min.z());
      blo = std::min(blo, a.dot(p));
      bhi = std::max(bhi, a.dot(p));
    }
    if (thi < blo || bhi < tlo) return false;
  }
  return true;
}

GridGeometry testGrid() { return GridGeometry(Vec3(-1.0, 2.0, 0.3), 0.5, Vec3i(14, 11, 9)); }

TriangleMesh randomSoup(Rng& rng, int count, const Aabb& region, double max_edge) {
  TriangleMesh m;
  for (int t = 0; t < count; ++t) {
    const Vec3 a = rng.inBox(region);
    const auto u = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(a);
    for (int c = 0; c < 2; ++c)
      m.vertices.push_back(a + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) *
                                   max_edge);
    m.triangles.push_back({u, u + 1, u + 2});
  }
  return m;
}

TEST(TriangleBoxOverlap, AgreesWithReferenceOnRandomPairs) {
  Rng rng(11);
  int hits = 0;
  for (int n = 0; n < 200000; ++n) {
    const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 half(rng.uniform(0.05, 1), rng.uniform(0.05, 1), rng.uniform(0.05, 1));
    const double s = rng.uniform(0.1, 3);
    std::array<Vec3, 3> t;
    for (auto& p : t) p = Vec3(rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s));
    Aabb b;
    b.min = c - half;
    b.max = c + half;
    const bool got = triangleBoxOverlap(c, half, t);
    ASSERT_EQ(got, referenceOverlap(b, t)) << "pair " << n;
    hits += got;
  }
  EXPECT_GT(hits, 20000);
  EXPECT_LT(hits, 180000);
}

TEST(TriangleBoxOverlap, TouchingCounts) {
  const std::array<Vec3, 3> t = {Vec3(1, -5, -5), Vec3(1, 5, -5), Vec3(1, 0, 5)};  // plane x=1
  EXPECT_TRUE(triangleBoxOverlap(Vec3(0.5, 0, 0), Vec3::Constant(0.5), t));
  EXPECT_TRUE(triangleBoxOverlap(Vec3(1.5, 0, 0), Vec3::Constant(0.5), t));
  EXPECT_FALSE(triangleBoxOverlap(Vec3(2.5, 0, 0), Vec3::Constant(0.5), t));
}

TEST(VoxelizeSurface, EqualsPerVoxelExactOverlapOnRandomTriangles) {
  const GridGeometry g = testGrid();
  const Aabb region = g.bounds();
  Rng rng(21);
  // Small, voxel-sized, and huge triangles (reaching far outside the grid), and slivers.
  for (double max_edge : {0.1, 0.6, 3.0, 20.0}) {
    TriangleMesh m = randomSoup(rng, 40, region, max_edge);
    for (int s = 0; s < 10; ++s) {  // slivers: long and thin
      const Vec3 a = rng.inBox(region), d = Vec3(rng.normal(), rng.normal(), rng.normal());
      const auto u = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(a);
      m.vertices.push_back(a + 6.0 * d);
      m.vertices.push_back(a + 6.0 * d + 0.01 * Vec3(rng.normal(), rng.normal(), rng.normal()));
      m.triangles.push_back({u, u + 1, u + 2});
    }
    for (unsigned threads : {1u, 2u}) {
      std::vector<std::uint8_t> flags(g.voxelCount(), 0);
      const std::size_t set = voxelizeSurface(m, g, flags, threads);
      std::size_t expected = 0;
      for (std::size_t v = 0; v < g.voxelCount(); ++v) {
        bool ref = false;
        for (std::size_t t = 0; t < m.size() && !ref; ++t)
          ref = referenceOverlap(g.voxelBox(g.voxel(v)), m.corners(t));
        expected += ref;
        ASSERT_EQ(flags[v] != 0, ref) << "edge " << max_edge << " voxel " << g.voxel(v).transpose();
      }
      EXPECT_EQ(set, expected);
      EXPECT_GT(expected, 0u);
    }
  }
}

// The bins list, for every voxel, exactly the triangles the per-voxel reference overlap test
// finds (slack 0), in ascending order; with slack, every one of them and only triangles within
// the widened box.
TEST(BinTriangles, EqualPerVoxelExactOverlapOnRandomTriangles) {
  const GridGeometry g = testGrid();
  const Aabb region = g.bounds();
  Rng rng(22);
  for (double max_edge : {0.1, 0.6, 3.0, 20.0}) {
    const TriangleMesh m = randomSoup(rng, 40, region, max_edge);
    for (const double slack : {0.0, 0.25}) {
      for (unsigned threads : {1u, 2u}) {
        const TriangleBins bins = binTriangles(m, g, slack, threads);
        ASSERT_EQ(bins.offsets.size(), g.voxelCount() + 1);
        std::size_t listed = 0;
        for (std::size_t v = 0; v < g.voxelCount(); ++v) {
          const Aabb box = g.voxelBox(g.voxel(v));
          const Vec3 pad = Vec3::Constant(slack * g.voxelSize());
          const Aabb widened{box.min - pad, box.max + pad};
          std::vector<std::uint32_t> expected;
          for (std::uint32_t t = 0; t < m.size(); ++t)
            if (referenceOverlap(widened, m.corners(t))) expected.push_back(t);
          const auto got = bins.at(v);
          ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected)
              << "edge " << max_edge << " slack " << slack << " voxel " << g.voxel(v).transpose();
          listed += got.size();
        }
        EXPECT_GT(listed, 0u);
      }
    }
  }
}

// A grid from fromVoxelSize may end up to 1e-9 of a cell short of its box's max face; a small
// slack still bins a triangle lying on that face in the last layer.
TEST(BinTriangles, SlackKeepsTheBoxMaxFace) {
  const double cell = 0.5;
  const Aabb box{Vec3::Zero(), Vec3::Constant(4 * cell * (1 + 5e-10))};
  const GridGeometry g = GridGeometry::fromVoxelSize(box, cell);
  TriangleMesh m;
  const double x = box.max.x();  // on the max x face
  m.vertices = {Vec3(x, 0.1, 0.1), Vec3(x, 1.9, 0.1), Vec3(x, 0.1, 1.9)};
  m.triangles = {{0, 1, 2}};
  const TriangleBins bins = binTriangles(m, g, 1e-6, 1);
  const std::size_t last = static_cast<std::size_t>(g.dims().x() - 1);
  EXPECT_EQ(bins.at(g.linear(Vec3i(static_cast<int>(last), 0, 0))).size(), 1u);
}

TEST(VoxelizeSurface, ThinWallAndHugeTriangle) {
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(10, 10, 10));
  // A wall 1e-6 thick at x = 3.3 made of two triangles 100 times larger than the grid.
  TriangleMesh m;
  m.vertices = {{3.3, -500, -500}, {3.3, 500, -500}, {3.3, -500, 500}, {3.3, 500, 500}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  EXPECT_EQ(voxelizeSurface(m, g, flags, 2), 100u);
  for (std::size_t v = 0; v < g.voxelCount(); ++v) ASSERT_EQ(flags[v] != 0, g.voxel(v).x() == 3);
}

TEST(VoxelizeSurface, WallOnAVoxelFaceTouchesBothSides) {
  const GridGeometry g(Vec3(0.5, 0, 0), 0.25, Vec3i(10, 10, 10));
  TriangleMesh m;  // the plane x = 1.25: the face between voxels i = 2 and i = 3
  m.vertices = {{1.25, -5, -5}, {1.25, 5, -5}, {1.25, -5, 5}, {1.25, 5, 5}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  EXPECT_EQ(voxelizeSurface(m, g, flags, 2), 200u);
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const int i = g.voxel(v).x();
    ASSERT_EQ(flags[v] != 0, i == 2 || i == 3) << i;
  }
}

TEST(VoxelizeSurface, TranslatingByWholeVoxelsTranslatesOccupancy) {
  const GridGeometry g(Vec3(0.5, -1.0, 0.0), 0.25, Vec3i(24, 20, 18));
  Rng rng(5);
  Aabb inner;
  inner.min = g.origin() + Vec3::Constant(1.0);
  inner.max = g.origin() + Vec3(3.0, 2.0, 1.5);
  const TriangleMesh m = randomSoup(rng, 60, inner, 0.4);
  const Vec3i shift(3, -2, 5);
  const TriangleMesh moved = m.translated(shift.cast<double>() * g.voxelSize());
  std::vector<std::uint8_t> a(g.voxelCount(), 0), b(g.voxelCount(), 0);
  voxelizeSurface(m, g, a, 2);
  voxelizeSurface(moved, g, b, 1);
  std::size_t count = 0;
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const Vec3i src = g.voxel(v) - shift;
    const bool expect = g.contains(src) && a[g.linear(src)];
    ASSERT_EQ(b[v] != 0, expect) << g.voxel(v).transpose();
    count += b[v] != 0;
  }
  EXPECT_GT(count, 50u);
}

TEST(FillSolid, ClosedCubeInteriorIsFilled) {
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(10, 10, 10));
  const TriangleMesh cube = makeBox(Vec3::Constant(2.2), Vec3::Constant(7.7));
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  EXPECT_EQ(voxelizeSurface(cube, g, flags, 2), 216u - 64u);  // the shell of voxels 2..7
  EXPECT_EQ(fillSolid(g, flags), 64u);
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const Vec3i p = g.voxel(v);
    const bool inside = (p.array() >= 2).all() && (p.array() <= 7).all();
    ASSERT_EQ(flags[v], inside ? kVoxelOccupied : 0) << p.transpose();
  }
}

TEST(FillSolid, SeedInsideKeepsInteriorFree) {
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(10, 10, 10));
  const TriangleMesh cube = makeBox(Vec3::Constant(2.2), Vec3::Constant(7.7));
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  voxelizeSurface(cube, g, flags, 1);
  const std::vector<Vec3> seeds = {Vec3(5.5, 5.5, 5.5), Vec3(100, 0, 0)};  // 2nd is ignored
  EXPECT_EQ(fillSolid(g, flags, seeds), 0u);
  EXPECT_EQ(flags[g.linear(Vec3i(5, 5, 5))], 0);
}

TEST(FillSolid, OpenMeshLeaksAndStaysFree) {
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(10, 10, 10));
  TriangleMesh open = makeBox(Vec3::Constant(2.2), Vec3::Constant(7.7));
  open.triangles.resize(10);  // drop the +x face
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  const std::size_t surface = voxelizeSurface(open, g, flags, 1);
  EXPECT_EQ(fillSolid(g, flags), 0u);
  EXPECT_EQ(flags[g.linear(Vec3i(5, 5, 5))], 0);
  EXPECT_EQ(surface, 216u - 64u - 16u);
}

TEST(FillSolid, DiagonalGapConnectsIn26Neighbourhood) {
  // A free voxel whose only free neighbours are diagonal is outside, not filled.
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(7, 7, 7));
  std::vector<std::uint8_t> flags(g.voxelCount(), kVoxelOccupied);
  flags[g.linear(Vec3i(2, 2, 2))] = 0;
  flags[g.linear(Vec3i(1, 1, 1))] = 0;
  flags[g.linear(Vec3i(0, 0, 0))] = 0;  // on the border
  flags[g.linear(Vec3i(4, 4, 4))] = 0;  // isolated: no free neighbour at all
  EXPECT_EQ(fillSolid(g, flags), 1u);
  EXPECT_EQ(flags[g.linear(Vec3i(2, 2, 2))], 0);
  EXPECT_EQ(flags[g.linear(Vec3i(4, 4, 4))], kVoxelOccupied);
}

// Reference: breadth-first search over 26-neighbours from every free border voxel.
std::vector<std::uint8_t> referenceFill(const GridGeometry& g, std::vector<std::uint8_t> flags) {
  std::vector<char> reached(flags.size(), 0);
  std::vector<std::size_t> queue;
  for (std::size_t v = 0; v < flags.size(); ++v) {
    const Vec3i p = g.voxel(v);
    const bool border = (p.array() == 0).any() || (p.array() == g.dims().array() - 1).any();
    if (border && !flags[v]) {
      reached[v] = 1;
      queue.push_back(v);
    }
  }
  for (std::size_t at = 0; at < queue.size(); ++at) {
    const Vec3i p = g.voxel(queue[at]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i q = p + Vec3i(dx, dy, dz);
          if (!g.contains(q)) continue;
          const std::size_t n = g.linear(q);
          if (flags[n] || reached[n]) continue;
          reached[n] = 1;
          queue.push_back(n);
        }
  }
  for (std::size_t v = 0; v < flags.size(); ++v)
    if (!reached[v]) flags[v] = kVoxelOccupied;
  return flags;
}

TEST(FillSolid, EqualsBreadthFirstSearchOnRandomGrids) {
  Rng rng(31);
  for (const Vec3i& dims : {Vec3i(23, 17, 13), Vec3i(40, 3, 9), Vec3i(1, 12, 12), Vec3i(70, 9, 8)})
    for (double density : {0.2, 0.45, 0.6}) {
      const GridGeometry g(Vec3::Zero(), 1.0, dims);
      std::vector<std::uint8_t> flags(g.voxelCount());
      for (auto& f : flags) f = rng.uniform01() < density ? kVoxelOccupied : 0;
      const auto expect = referenceFill(g, flags);
      std::size_t added = 0;
      for (std::size_t v = 0; v < flags.size(); ++v) added += expect[v] && !flags[v];
      for (unsigned threads : {1u, 2u}) {
        auto got = flags;
        EXPECT_EQ(fillSolid(g, got, {}, threads), added);
        ASSERT_EQ(got, expect) << dims.transpose() << " density " << density;
      }
    }
}

TEST(MarkBorder, MarksTheSixFaces) {
  const GridGeometry g(Vec3::Zero(), 1.0, Vec3i(6, 5, 4));
  std::vector<std::uint8_t> flags(g.voxelCount(), 0);
  flags[0] = kVoxelOccupied;
  EXPECT_EQ(markBorderOccupied(g, flags), 6u * 5 * 4 - 4 * 3 * 2 - 1);
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const Vec3i p = g.voxel(v);
    const bool border = (p.array() == 0).any() || (p.array() == g.dims().array() - 1).any();
    ASSERT_EQ(flags[v] != 0, border);
  }
}

}  // namespace
}  // namespace voxprm
