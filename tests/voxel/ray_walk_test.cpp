// walkSegment against brute force: for seeded random segments, the cells visited are exactly the
// cells whose box the segment meets (a slab test against every cell of the segment's bounding
// box), in order of the segment's parameter, each a face neighbour of the one before, from a's
// cell to b's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "voxprm/voxel/ray_walk.h"

namespace voxprm {
namespace {

/// The parameter interval [t0, t1] of the segment inside cell c's box, or nothing (t0 > t1).
std::pair<double, double> clipToCell(const Vec3& a, const Vec3& b, const Vec3i& c) {
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double d = b[i] - a[i];
    const double lo = c[i], hi = c[i] + 1.0;
    if (d == 0.0) {
      if (a[i] < lo || a[i] >= hi) return {1.0, 0.0};
      continue;
    }
    double s0 = (lo - a[i]) / d, s1 = (hi - a[i]) / d;
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
  }
  return {t0, t1};
}

using Key = std::tuple<int, int, int>;

TEST(RayWalk, VisitsExactlyTheCellsTheSegmentMeetsInOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  for (int trial = 0; trial < 3000; ++trial) {
    Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    if (trial % 10 == 0) b = a + Vec3(u(rng), 0.0, 0.0) * 0.3;     // axis-parallel
    if (trial % 10 == 1) b = a + Vec3(u(rng), u(rng), 0.0) * 0.2;  // in a plane
    std::vector<Vec3i> cells;
    const auto n = walkSegment(a, b, [&](const Vec3i& c) {
      cells.push_back(c);
      return true;
    });
    ASSERT_EQ(n, cells.size());
    const Vec3i ca = a.array().floor().cast<int>(), cb = b.array().floor().cast<int>();
    ASSERT_EQ(cells.front(), ca);
    ASSERT_EQ(cells.back(), cb);
    ASSERT_EQ(cells.size(), 1U + (cb - ca).cwiseAbs().sum());
    for (std::size_t i = 1; i < cells.size(); ++i)
      ASSERT_EQ((cells[i] - cells[i - 1]).cwiseAbs().sum(), 1) << "not face neighbours";
    // Brute force over the bounding box of cells.
    std::vector<std::pair<double, Key>> met;
    const Vec3i lo = ca.cwiseMin(cb), hi = ca.cwiseMax(cb);
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const auto [t0, t1] = clipToCell(a, b, {i, j, k});
          if (t0 < t1) met.emplace_back(t0, Key{i, j, k});
        }
    std::sort(met.begin(), met.end());
    ASSERT_EQ(met.size(), cells.size()) << "trial " << trial;
    for (std::size_t i = 0; i < cells.size(); ++i)
      ASSERT_EQ(met[i].second, Key(cells[i].x(), cells[i].y(), cells[i].z())) << "trial " << trial;
  }
}

TEST(RayWalk, StopsWhenToldAndHandlesAPoint) {
  std::vector<Vec3i> cells;
  EXPECT_EQ(walkSegment(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5),
                        [&](const Vec3i& c) {
                          cells.push_back(c);
                          return true;
                        }),
            1U);
  EXPECT_EQ(cells, std::vector<Vec3i>{Vec3i(0, 0, 0)});
  int seen = 0;
  EXPECT_EQ(walkSegment(Vec3(0.5, 0.5, 0.5), Vec3(10.5, 0.5, 0.5),
                        [&](const Vec3i&) { return ++seen < 3; }),
            3U);
}

}  // namespace
}  // namespace voxprm
