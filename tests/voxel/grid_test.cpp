#include "voxprm/voxel/grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

std::string errorOf(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GridGeometry, CellsAlongLongestAxis) {
  const auto g = GridGeometry::fromCellsLongestAxis(Aabb({-1, 0, 2}, {3, 1, 2.5}), 8);
  EXPECT_DOUBLE_EQ(g.voxelSize(), 0.5);
  EXPECT_EQ(g.dims(), Vec3i(8, 2, 1));
  EXPECT_EQ(g.voxelCount(), 16u);
  EXPECT_EQ(g.origin(), Vec3(-1, 0, 2));
  EXPECT_EQ(g.bounds().max, Vec3(3, 1, 2.5));
  EXPECT_EQ(g.dimsString(), "8 x 2 x 1");
}

TEST(GridGeometry, VoxelSizeRoundsUpPerAxis) {
  const auto g = GridGeometry::fromVoxelSize(Aabb({0, 0, 0}, {1.0, 0.35, 0.3}), 0.1);
  EXPECT_EQ(g.dims(), Vec3i(10, 4, 3));  // 0.35 / 0.1 -> 4; 1.0 / 0.1 and 0.3 / 0.1 exact
  EXPECT_GE(g.bounds().max.y(), 0.35);
}

TEST(GridGeometry, IndexAndWorldRoundTrip) {
  const auto g = GridGeometry::fromVoxelSize(Aabb({-2, 1, 0.5}, {1, 3, 2}), 0.25);
  Rng rng(3);
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const Vec3i ijk = g.voxel(v);
    ASSERT_TRUE(g.contains(ijk));
    ASSERT_EQ(g.linear(ijk), v);
    ASSERT_EQ(g.linearAt(g.centre(v)), v);
    // Any point strictly inside the voxel maps to it.
    const Aabb vb = g.voxelBox(ijk);
    const Vec3 p = vb.min + (vb.max - vb.min)
                                .cwiseProduct(Vec3(rng.uniform(0.01, 0.99), rng.uniform(0.01, 0.99),
                                                   rng.uniform(0.01, 0.99)));
    ASSERT_EQ(g.linearAt(p), v);
  }
  EXPECT_EQ(g.linear(Vec3i(1, 0, 0)), 1u);
  EXPECT_EQ(g.linear(Vec3i(0, 1, 0)), g.strideY());
  EXPECT_EQ(g.linear(Vec3i(0, 0, 1)), g.strideZ());
  EXPECT_EQ(g.centre(Vec3i(0, 0, 0)), Vec3(-2 + 0.125, 1.125, 0.625));
  EXPECT_FALSE(g.linearAt(Vec3(-2.01, 2, 1)));
  EXPECT_FALSE(g.linearAt(Vec3(0, 2, 2.01)));
  EXPECT_EQ(g.linearAt(g.bounds().max), g.voxelCount() - 1);  // the max corner is inside
  EXPECT_FALSE(g.linearAt(Vec3(1e300, 0, 0)));
  EXPECT_FALSE(g.linearAt(Vec3(std::nan(""), 2, 1)));
}

// locate() (and linearAt(), built on it) name the voxel voxelContaining() names, or none when
// it is outside the grid or the point is not finite: on random points in and around the grid,
// on voxel faces, at the max face and for non-finite points.
TEST(GridGeometry, LocateAgreesWithVoxelContaining) {
  const auto g = GridGeometry::fromVoxelSize(Aabb({-2, 1, 0.5}, {1, 3, 2}), 0.25);
  Rng rng(8);
  const Aabb around{g.bounds().min - Vec3::Constant(0.6), g.bounds().max + Vec3::Constant(0.6)};
  std::vector<Vec3> points;
  for (int i = 0; i < 20000; ++i) {
    Vec3 p = rng.inBox(around);
    // Snap some coordinates to voxel faces (the max face among them).
    for (int a = 0; a < 3; ++a)
      if (rng.uniform01() < 0.3)
        p[a] = g.origin()[a] + 0.25 * static_cast<double>(rng.below(g.dims()[a] + 3)) - 0.25;
    points.push_back(p);
  }
  points.push_back(g.bounds().max);
  points.push_back(g.bounds().min);
  points.push_back(Vec3(std::nan(""), 2, 1));
  points.push_back(Vec3(0, std::numeric_limits<double>::infinity(), 1));
  points.push_back(Vec3(-1e300, 2, 1));
  int inside = 0;
  for (const Vec3& p : points) {
    Vec3i ijk = Vec3i::Zero();
    std::size_t id = 0;
    // The reference: the voxel voxelContaining names, when the point is finite and it exists.
    const Vec3i want = g.voxelContaining(p);
    const bool in = p.allFinite() && g.contains(want);
    ASSERT_EQ(g.locate(p, ijk, id), in) << p.transpose();
    ASSERT_EQ(g.linearAt(p).has_value(), in) << p.transpose();
    if (!in) continue;
    ++inside;
    ASSERT_EQ(ijk, want) << p.transpose();
    ASSERT_EQ(id, g.linear(want));
    ASSERT_EQ(g.linearAt(p), id);
  }
  EXPECT_GT(inside, 5000);
}

TEST(GridGeometry, BadInputMessages) {
  EXPECT_EQ(errorOf([] {
              (void)GridGeometry::fromVoxelSize(Aabb({0, 0, 0}, {1, 1, 1}), -0.5);
            }),
            "voxel grid: voxel size -0.5 m is not a positive finite number");
  EXPECT_EQ(errorOf([] {
              (void)GridGeometry::fromCellsLongestAxis(Aabb({0, 0, 0}, {1, 1, 1}), 0);
            }),
            "voxel grid: cells along the longest axis 0 is not a positive integer");
  EXPECT_EQ(errorOf([] { (void)GridGeometry::fromCellsLongestAxis(Aabb{}, 4); }),
            "voxel grid: box [inf inf inf] .. [-inf -inf -inf] is not finite");
  EXPECT_EQ(errorOf([] {
              (void)GridGeometry::fromCellsLongestAxis(Aabb({0, 0, 0}, {-1, 1, 1}), 4);
            }),
            "voxel grid: box [0 0 0] .. [-1 1 1] is empty");
  EXPECT_EQ(errorOf([] {
              (void)GridGeometry::fromCellsLongestAxis(Aabb({1, 1, 1}, {1, 1, 1}), 4);
            }),
            "voxel grid: box [1 1 1] .. [1 1 1] has zero extent on every axis");
  EXPECT_EQ(errorOf([] { (void)GridGeometry(Vec3::Zero(), 1.0, Vec3i(3000, 3000, 10)); }),
            "voxel grid: 3000 x 3000 x 10 voxels is too large for exact float32 distances (the "
            "sum of (cells - 1)^2 over the axes must stay below 2^24, e.g. 2365 cells per axis "
            "for a cube)");
}

}  // namespace
}  // namespace voxprm
