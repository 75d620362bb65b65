// RollingMap: clearing of an obstacle that moves away (the exact number of scans OctoMap's
// clamped log-odds need), the distance field, the medial voxels and the distance from them
// against from-scratch passes over the map's sites after seeded random scans and moves, exact world
// <-> voxel across moves, and the points it drops.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/grid.h"
#include "voxprm/voxel/medial.h"
#include "voxprm/voxel/rolling_map.h"

namespace voxprm {
namespace {

/// Where the ray from `o` along unit `d` first meets the box [lo, hi] (slab test), else nothing.
std::optional<double> rayBox(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::nullopt;
      continue;
    }
    double s0 = (lo[i] - o[i]) / d[i], s1 = (hi[i] - o[i]) / d[i];
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
  }
  if (t0 > t1) return std::nullopt;
  return t0;
}

/// A fan of rays from `o` towards +x; each ends on the box when there is one, else on the wall
/// x = 60. Points in the sensor frame (identity rotation).
std::vector<Vec3> scan(const Vec3& o, const std::optional<std::pair<Vec3, Vec3>>& box) {
  std::vector<Vec3> pts;
  for (int a = -20; a <= 20; ++a)
    for (int b = -20; b <= 20; ++b) {
      const Vec3 d = Vec3(1.0, a * 0.02, b * 0.02).normalized();
      double t = (60.0 - o.x()) / d.x();
      if (box) {
        if (const auto tb = rayBox(o, d, box->first, box->second)) t = std::min(t, *tb + 1e-6);
      }
      pts.push_back(d * t);
    }
  return pts;
}

TEST(RollingMap, AnObstacleThatMovesAwayIsClearedAfterTheScansThatSeeThroughIt) {
  RollingMapConfig c;
  c.dims = {64, 64, 32};
  const Vec3 o(32.5, 32.5, 16.5);
  RollingMap map(c, o);
  const std::pair<Vec3, Vec3> box{Vec3(40, 30, 14), Vec3(44, 35, 19)};
  const Pose at{o, Quat::Identity()};
  const Vec3i face(40, 32, 16);  // where the central ray meets the box
  EXPECT_TRUE(map.unknown(face));
  for (int s = 0; s < 5; ++s) (void)map.integrate(at, scan(o, box));
  (void)map.updateDistance();
  EXPECT_TRUE(map.occupiedCell(face));
  EXPECT_FLOAT_EQ(map.logOddsAt(face), c.clamp_max);  // 5 hits pass the clamp
  EXPECT_TRUE(map.site(face));
  EXPECT_EQ(map.squaredDistance(face), 0U);
  EXPECT_EQ(map.squaredDistance({38, 32, 16}), 4U);
  EXPECT_FALSE(map.occupiedCell({35, 32, 16}));  // passed by every ray: free
  // The box is gone: from clamp_max 3.5, each scan's miss (log-odds of 0.4, -0.405) takes the
  // face voxel down; 8 leave it at 0.26 (occupied), the 9th at -0.15 (free).
  for (int s = 0; s < 8; ++s) (void)map.integrate(at, scan(o, std::nullopt));
  EXPECT_TRUE(map.occupiedCell(face));
  (void)map.integrate(at, scan(o, std::nullopt));
  (void)map.updateDistance();
  EXPECT_FALSE(map.occupiedCell(face));
  EXPECT_FALSE(map.site(face));
  for (int z = 14; z <= 19; ++z)
    for (int y = 30; y <= 35; ++y)
      for (int x = 40; x <= 44; ++x)
        EXPECT_FALSE(map.occupiedCell({x, y, z})) << x << " " << y << " " << z;
  EXPECT_GT(map.squaredDistance(face), 100U);  // the nearest site is the wall at x = 60 now
}

// One scan from unknown, against a brute-force oracle: a voxel is hit when a point lies in it,
// else free when a segment from the sensor to a point (clipped to the window) crosses its box,
// else unknown. Random rays (some ending outside the window), a window moved first so that the
// circular layout wraps, and a rotated sensor.
TEST(RollingMap, OneScanMarksExactlyTheVoxelsItsRaysCross) {
  RollingMapConfig c;
  c.dims = {24, 20, 16};
  c.voxel_size = 0.5;
  c.lattice_origin = Vec3(0.3, -0.7, 0.1);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RollingMap map(c, Vec3(4.0, 3.0, 2.0));
  const Vec3 at(5.3, 4.1, 2.6);
  ASSERT_NE(map.moveTo(at), Vec3i::Zero());
  const Pose sensor{at, Quat(Eigen::AngleAxisd(0.7, Vec3(0.2, 0.3, 1.0).normalized()))};
  std::vector<Vec3> pts;
  for (int p = 0; p < 400; ++p) pts.push_back(Vec3(u(rng), u(rng), 0.6 * u(rng)) * 9.0);
  const ScanStats st = map.integrate(sensor, pts);
  std::vector<Vec3> ends;
  for (const Vec3& p : pts) ends.push_back(sensor.apply(p));
  std::uint64_t hits = 0, frees = 0;
  for (int k = 0; k < c.dims.z(); ++k)
    for (int j = 0; j < c.dims.y(); ++j)
      for (int i = 0; i < c.dims.x(); ++i) {
        const Vec3i cell = map.windowLow() + Vec3i(i, j, k);
        const Vec3 lo = c.lattice_origin + cell.cast<double>() * c.voxel_size;
        const Vec3 hi = lo + Vec3::Constant(c.voxel_size);
        bool hit = false, crossed = false;
        for (const Vec3& e : ends) {
          hit = hit || ((e.array() >= lo.array()).all() && (e.array() < hi.array()).all());
          const Vec3 d = e - at;
          if (const auto t = rayBox(at, d, lo, hi)) crossed = crossed || *t <= 1.0;
        }
        const float want = hit ? c.hit : crossed ? c.miss : std::numeric_limits<float>::quiet_NaN();
        hits += hit ? 1 : 0;
        frees += !hit && crossed ? 1 : 0;
        const float got = map.logOddsAt(cell);
        if (std::isnan(want))
          ASSERT_TRUE(std::isnan(got)) << "voxel " << i << " " << j << " " << k;
        else
          ASSERT_EQ(got, want) << "voxel " << i << " " << j << " " << k;
      }
  EXPECT_EQ(st.hit_voxels, hits);
  EXPECT_EQ(st.free_voxels, frees);
  EXPECT_GT(hits, 100U);
  EXPECT_GT(frees, 1000U);
}

TEST(RollingMap, DistanceFieldEqualsAFromScratchTransformOfItsSites) {
  // 40 along x: the medial re-test's scalar chunks (a partial last one); 48 and 16: its AVX-512
  // chunks where the CPU has them (16: one chunk, its own cyclic neighbour).
  for (const Vec3i& dims : {Vec3i(40, 36, 20), Vec3i(48, 20, 16), Vec3i(16, 24, 12)})
    for (const bool unknown_occupied : {false, true}) {
      RollingMapConfig c;
      c.dims = dims;
      c.voxel_size = 0.5;
      c.lattice_origin = Vec3(-3.2, 1.1, 0.4);
      c.unknown_is_occupied = unknown_occupied;
      c.max_range = 12.0;
      c.medial_distance = true;
      std::mt19937_64 rng(unknown_occupied ? 2 : 1);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      Vec3 at(5.0, 9.0, 5.0);
      RollingMap map(c, at);
      std::size_t max_medial = 0;
      for (int s = 0; s < 40; ++s) {
        // Every third scan stays put with a few points: a small update, which re-tests the
        // medial voxels from a list instead of a sweep of the window.
        const bool quiet = s % 3 == 2;
        if (!quiet) {
          at += Vec3(u(rng), u(rng), 0.3 * u(rng));
          (void)map.moveTo(at);
        }
        const Pose sensor{at, Quat(Eigen::AngleAxisd(3.0 * u(rng), Vec3::UnitZ()))};
        std::vector<Vec3> pts;
        for (int p = 0; p < (quiet ? 3 : 300); ++p)
          pts.push_back(Vec3(u(rng), u(rng), 0.5 * u(rng)) * 14.0);
        (void)map.integrate(sensor, pts);
        (void)map.updateDistance();
        // The oracle: the window's sites in logical order, padded by a layer of sites when the
        // outside (unknown) counts as occupied.
        const Vec3i d = c.dims;
        const int pad = unknown_occupied ? 1 : 0;
        const Vec3i pd = d + Vec3i::Constant(2 * pad);
        std::vector<std::uint8_t> flags(static_cast<std::size_t>(pd.prod()), pad ? 1 : 0);
        for (int k = 0; k < d.z(); ++k)
          for (int j = 0; j < d.y(); ++j)
            for (int i = 0; i < d.x(); ++i) {
              const Vec3i cell = map.windowLow() + Vec3i(i, j, k);
              const bool site = map.unknown(cell) ? unknown_occupied : map.occupiedCell(cell);
              ASSERT_EQ(map.site(cell), site);
              flags[static_cast<std::size_t>(i + pad + pd.x() * (j + pad + pd.y() * (k + pad)))] =
                  site ? 1 : 0;
            }
        std::vector<float> dist(flags.size());
        distanceTransform(flags, 1, pd, {.threads = 1, .squared = true}, dist);
        // Medial voxels: markMedial over the window's field (its own border counts as obstacle,
        // as the map's does), and the distance from them.
        std::vector<float> window(static_cast<std::size_t>(d.prod()));
        for (int k = 0; k < d.z(); ++k)
          for (int j = 0; j < d.y(); ++j)
            for (int i = 0; i < d.x(); ++i)
              window[static_cast<std::size_t>(i + d.x() * (j + d.y() * k))] =
                  dist[static_cast<std::size_t>(i + pad + pd.x() * (j + pad + pd.y() * (k + pad)))];
        std::vector<std::uint8_t> medial(window.size(), 0);
        const std::size_t medial_count = markMedial(window, d, c.relaxation, medial, 1);
        ASSERT_EQ(map.medialVoxelCount(), medial_count) << "scan " << s;
        max_medial = std::max(max_medial, medial_count);
        std::vector<float> from_medial(window.size());
        distanceTransform(medial, kVoxelMedial, d, {.threads = 1, .squared = true}, from_medial);
        for (int k = 0; k < d.z(); ++k)
          for (int j = 0; j < d.y(); ++j)
            for (int i = 0; i < d.x(); ++i) {
              const std::size_t at = static_cast<std::size_t>(i + d.x() * (j + d.y() * k));
              const Vec3i cell = map.windowLow() + Vec3i(i, j, k);
              ASSERT_EQ(map.medialCell(cell), (medial[at] & kVoxelMedial) != 0)
                  << "scan " << s << " voxel " << i << " " << j << " " << k;
              const float m = from_medial[at];
              ASSERT_EQ(map.squaredMedialDistance(cell),
                        std::isinf(m) ? kNoSiteSquared : static_cast<std::uint32_t>(m));
            }
        for (int k = 0; k < d.z(); ++k)
          for (int j = 0; j < d.y(); ++j)
            for (int i = 0; i < d.x(); ++i) {
              const float v =
                  dist[static_cast<std::size_t>(i + pad + pd.x() * (j + pad + pd.y() * (k + pad)))];
              const std::uint32_t want =
                  std::isinf(v) ? kNoSiteSquared : static_cast<std::uint32_t>(v);
              ASSERT_EQ(map.squaredDistance(map.windowLow() + Vec3i(i, j, k)), want)
                  << "scan " << s << " voxel " << i << " " << j << " " << k;
            }
      }
      EXPECT_GT(max_medial, 50U) << "the oracle compared medial voxels";
    }
}

TEST(RollingMap, WorldPointsKeepTheirVoxelAndLeavingSlabsComeBackUnknown) {
  RollingMapConfig c;
  c.dims = {16, 16, 8};
  c.voxel_size = 0.25;
  RollingMap map(c, Vec3(2.0, 2.0, 1.0));
  const Vec3 p(2.3, 1.6, 0.9);
  const Vec3i cell = map.latticeVoxel(p);
  EXPECT_EQ(cell, Vec3i(9, 6, 3));
  EXPECT_TRUE((map.centre(cell) - p).cwiseAbs().maxCoeff() <= 0.125);
  // Observe a voxel near the window's low x face, move by +5 x voxels and back.
  const Vec3i low = map.windowLow() + Vec3i(1, 8, 4);
  const Pose sensor{map.centre(map.windowLow() + Vec3i(8, 8, 4)), Quat::Identity()};
  (void)map.integrate(sensor, std::vector<Vec3>{map.centre(low) - sensor.p});
  EXPECT_TRUE(map.occupiedCell(low));
  const Vec3i mid = map.windowLow() + Vec3i(5, 8, 4);
  EXPECT_FALSE(map.unknown(mid));
  EXPECT_EQ(map.moveTo(Vec3(2.0 + 5 * 0.25, 2.0, 1.0)), Vec3i(5, 0, 0));
  EXPECT_FALSE(map.inWindow(low));
  EXPECT_FALSE(map.unknown(mid));  // stayed in the window: kept
  EXPECT_EQ(map.latticeVoxel(p), cell);
  EXPECT_EQ(map.moveTo(Vec3(2.0, 2.0, 1.0)), Vec3i(-5, 0, 0));
  EXPECT_TRUE(map.unknown(low)) << "left and came back: unknown";
  EXPECT_FALSE(map.unknown(mid));
}

TEST(RollingMap, DropsNearAndInvalidPointsAndClearsLongRaysWithoutAHit) {
  RollingMapConfig c;
  c.dims = {32, 8, 8};
  c.min_range = 1.0;
  c.max_range = 10.0;
  const Vec3 o(4.5, 4.5, 4.5);
  RollingMap map(c, Vec3(16.0, 4.0, 4.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> pts{Vec3(0.5, 0, 0), Vec3(nan, 0, 0), Vec3(20.0, 0, 0), Vec3(5.0, 0, 0)};
  const ScanStats s = map.integrate({o, Quat::Identity()}, pts);
  EXPECT_EQ(s.points, 4U);
  EXPECT_EQ(s.dropped_near, 1U);
  EXPECT_EQ(s.dropped_invalid, 1U);
  EXPECT_EQ(s.max_range_rays, 1U);
  EXPECT_EQ(s.hit_voxels, 1U);  // only the ray of length 5
  EXPECT_TRUE(map.occupiedCell({9, 4, 4}));
  EXPECT_FALSE(map.occupiedCell({14, 4, 4}));  // cleared by the long ray
  EXPECT_FALSE(map.unknown({14, 4, 4}));
  EXPECT_TRUE(map.unknown({15, 4, 4}));  // past its 10 units
}

}  // namespace
}  // namespace voxprm
