// IncrementalEdt against from-scratch oracles: after seeded random sequences of site insertions,
// deletions and window shifts, the field equals, voxel for voxel, a brute-force transform (small
// boxes) or distanceTransform (larger ones) of the same sites, exactly, as squared integers; with
// truncation it equals min(d^2, T^2); with an outside of sites, the transform of the box padded
// with a layer of sites. The reported changes cover every voxel whose value changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <random>
#include <set>
#include <vector>

#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/incremental_edt.h"

namespace voxprm {
namespace {

using Sites = std::vector<std::uint8_t>;  // logical order, i + nx (j + ny k)

std::size_t lin(const Vec3i& d, int i, int j, int k) {
  return static_cast<std::size_t>(i + d.x() * (j + d.y() * k));
}

std::uint32_t clipped(std::int64_t v, std::uint32_t truncation) {
  if (truncation > 0) v = std::min<std::int64_t>(v, std::int64_t{truncation} * truncation);
  return v >= std::int64_t{kNoSiteSquared} ? kNoSiteSquared : static_cast<std::uint32_t>(v);
}

/// O(voxels x sites): every voxel's nearest site by exhaustive search.
std::vector<std::uint32_t> bruteForce(const Sites& s, const Vec3i& d,
                                      const IncrementalEdtOptions& o) {
  std::vector<Vec3i> sites;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        if (s[lin(d, i, j, k)]) sites.emplace_back(i, j, k);
  std::vector<std::uint32_t> out(s.size());
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        std::int64_t best = std::int64_t{kNoSiteSquared};
        for (const Vec3i& t : sites) {
          const Vec3i e = t - Vec3i(i, j, k);
          best = std::min<std::int64_t>(best, std::int64_t{e.x()} * e.x() +
                                                  std::int64_t{e.y()} * e.y() +
                                                  std::int64_t{e.z()} * e.z());
        }
        if (o.outside_is_site) {
          const Vec3i v(i, j, k);
          for (int a = 0; a < 3; ++a) {
            const std::int64_t near = std::min(v[a] + 1, d[a] - v[a]);
            best = std::min(best, near * near);
          }
        }
        out[lin(d, i, j, k)] = clipped(best, o.truncation);
      }
  return out;
}

/// distanceTransform of the sites (padded by a layer of sites for an outside of sites).
std::vector<std::uint32_t> fromScratch(const Sites& s, const Vec3i& d,
                                       const IncrementalEdtOptions& o) {
  const int pad = o.outside_is_site ? 1 : 0;
  const Vec3i pd = d + Vec3i::Constant(2 * pad);
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(pd.prod()), pad ? 1 : 0);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        flags[lin(pd, i + pad, j + pad, k + pad)] = s[lin(d, i, j, k)];
  std::vector<float> dist(flags.size());
  distanceTransform(flags, 1, pd, {.threads = 1, .squared = true}, dist);
  std::vector<std::uint32_t> out(s.size());
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const float v = dist[lin(pd, i + pad, j + pad, k + pad)];
        out[lin(d, i, j, k)] = std::isinf(v) ? clipped(std::int64_t{kNoSiteSquared}, o.truncation)
                                             : clipped(static_cast<std::int64_t>(v), o.truncation);
      }
  return out;
}

/// The sites a world-fixed model holds after the window moved by `by`: v takes v + by's site,
/// entering voxels take `entering`.
Sites shifted(const Sites& s, const Vec3i& d, const Vec3i& by, bool entering) {
  Sites out(s.size(), entering ? 1 : 0);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const Vec3i src = Vec3i(i, j, k) + by;
        if ((src.array() >= 0).all() && (src.array() < d.array()).all())
          out[lin(d, i, j, k)] = s[lin(d, src.x(), src.y(), src.z())];
      }
  return out;
}

struct Case {
  Vec3i dims;
  IncrementalEdtOptions options;
  bool brute;  // brute-force oracle (small boxes) or distanceTransform
  int steps;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.dims.transpose() << " truncation " << c.options.truncation
      << (c.options.outside_is_site ? " outside sites" : "") << (c.options.simd ? "" : " scalar");
}

class IncrementalEdtOracle : public ::testing::TestWithParam<Case> {};

TEST_P(IncrementalEdtOracle, EqualsAFromScratchTransformAfterEveryUpdate) {
  const Case c = GetParam();
  const Vec3i d = c.dims;
  std::mt19937_64 rng(1234 + d.x() + 7 * c.options.truncation +
                      (c.options.outside_is_site ? 99 : 0));
  IncrementalEdt edt(d, c.options);
  Sites model(static_cast<std::size_t>(d.prod()), 0);
  std::uniform_int_distribution<int> ux(0, d.x() - 1), uy(0, d.y() - 1), uz(0, d.z() - 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto oracle = [&] {
    return c.brute ? bruteForce(model, d, c.options) : fromScratch(model, d, c.options);
  };
  ASSERT_EQ(edt.logicalField(), oracle()) << "empty box";
  for (int step = 0; step < c.steps; ++step) {
    std::vector<std::uint32_t> before(static_cast<std::size_t>(d.prod()));
    for (std::uint32_t p = 0; p < before.size(); ++p) before[p] = edt.squaredAt(p);
    const double kind = u01(rng);
    if (kind < 0.2) {
      // A shift of up to 4 voxels per axis (sometimes larger than the box along one).
      Vec3i by(std::uniform_int_distribution<int>(-4, 4)(rng),
               std::uniform_int_distribution<int>(-4, 4)(rng),
               std::uniform_int_distribution<int>(-4, 4)(rng));
      if (u01(rng) < 0.05) by.x() = d.x() + 1;
      const bool entering = u01(rng) < 0.2;
      edt.shift(by, entering);
      model = shifted(model, d, by, entering);
      if (u01(rng) < 0.3) {  // a second shift before the update, often back
        const Vec3i again(std::uniform_int_distribution<int>(-3, 3)(rng),
                          std::uniform_int_distribution<int>(-3, 3)(rng),
                          std::uniform_int_distribution<int>(-3, 3)(rng));
        edt.shift(again, entering);
        model = shifted(model, d, again, entering);
      }
    }
    // A batch of changes: a small blob of new sites, or sites removed, or scattered flips.
    const int count = std::uniform_int_distribution<int>(1, 12)(rng);
    const Vec3i centre(ux(rng), uy(rng), uz(rng));
    const bool insert = u01(rng) < 0.6;
    for (int t = 0; t < count; ++t) {
      Vec3i v = u01(rng) < 0.7
                    ? Vec3i(centre + Vec3i(std::uniform_int_distribution<int>(-2, 2)(rng),
                                           std::uniform_int_distribution<int>(-2, 2)(rng),
                                           std::uniform_int_distribution<int>(-2, 2)(rng)))
                    : Vec3i(ux(rng), uy(rng), uz(rng));
      v = v.cwiseMax(0).cwiseMin(d - Vec3i::Ones());
      edt.setSite(v, insert);
      model[lin(d, v.x(), v.y(), v.z())] = insert ? 1 : 0;
    }
    const std::vector<std::uint32_t> changed = edt.update();
    ASSERT_EQ(edt.logicalField(), oracle()) << "after step " << step;
    const std::set<std::uint32_t> reported(changed.begin(), changed.end());
    ASSERT_EQ(reported.size(), changed.size()) << "a voxel reported twice";
    for (std::uint32_t p = 0; p < before.size(); ++p) {
      if (before[p] != edt.squaredAt(p)) {
        ASSERT_TRUE(reported.count(p)) << "unreported " << p;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Boxes, IncrementalEdtOracle,
    ::testing::Values(Case{{12, 9, 7}, {}, true, 150},
                      Case{{12, 9, 7}, {.outside_is_site = true}, true, 150},
                      Case{{12, 9, 7}, {.truncation = 3}, true, 150}, Case{{1, 6, 5}, {}, true, 60},
                      Case{{40, 33, 29}, {}, false, 120},
                      Case{{40, 33, 29}, {.truncation = 5, .outside_is_site = true}, false, 120},
                      Case{{64, 16, 48}, {.truncation = 8}, false, 80},
                      // Boxes many times the truncation: shifts recompute the lines' end runs.
                      Case{{48, 40, 36}, {.truncation = 4}, false, 120},
                      Case{{48, 40, 36}, {.truncation = 4, .simd = false}, false, 120},
                      Case{{20, 18, 16}, {.truncation = 2}, true, 100},
                      // The scalar envelope for whole lines where the AVX-512 one would run.
                      Case{{40, 33, 29}, {.simd = false}, false, 120},
                      Case{{64, 16, 48}, {.truncation = 8, .simd = false}, false, 80}),
    [](const auto& info) {
      const Case& c = info.param;
      return std::to_string(c.dims.x()) + "x" + std::to_string(c.dims.y()) + "x" +
             std::to_string(c.dims.z()) + "T" + std::to_string(c.options.truncation) +
             (c.options.outside_is_site ? "Outside" : "") + (c.options.simd ? "" : "Scalar");
    });

// A world voxel keeps its physical slot while it stays in the box, and shifting by +n then -n
// restores the mapping with the slabs that left coming back as entering (here: free) voxels.
TEST(IncrementalEdt, ShiftsKeepWorldVoxelsInTheirSlots) {
  const Vec3i d(10, 8, 6);
  IncrementalEdt edt(d);
  edt.setSite({5, 4, 3}, true);
  edt.setSite({0, 0, 0}, true);
  (void)edt.update();
  const std::uint32_t slot = edt.physical({5, 4, 3});
  edt.shift({2, -1, 1}, false);
  (void)edt.update();
  EXPECT_EQ(edt.physical({3, 5, 2}), slot);
  EXPECT_TRUE(edt.site({3, 5, 2}));
  EXPECT_EQ(edt.logical(slot), Vec3i(3, 5, 2));
  edt.shift({-2, 1, -1}, false);
  (void)edt.update();
  EXPECT_EQ(edt.physical({5, 4, 3}), slot);
  EXPECT_EQ(edt.offset(), Vec3i(0, 0, 0));
  EXPECT_TRUE(edt.site({5, 4, 3}));
  EXPECT_FALSE(edt.site({0, 0, 0})) << "left the box and came back unknown (free)";
  EXPECT_EQ(edt.squared({5, 4, 5}), 4U);
}

// A shift with truncation T recomputes, of each line along the axis it moved along, only the
// outputs within T - 1 of the ends and of the entering slab; the lines through the slab along
// the other axes whole; and the field stays exact.
TEST(IncrementalEdt, AShiftRecomputesOnlyTheEndRunsOfTheLinesAlongIt) {
  const Vec3i d(64, 48, 40);
  IncrementalEdt edt(d, {.truncation = 4});
  Sites model(static_cast<std::size_t>(d.prod()), 0);
  std::mt19937_64 rng(7);
  for (int t = 0; t < 400; ++t) {
    const Vec3i v(static_cast<int>(rng() % 64), static_cast<int>(rng() % 48),
                  static_cast<int>(rng() % 40));
    edt.setSite(v, true);
    model[lin(d, v.x(), v.y(), v.z())] = 1;
  }
  (void)edt.update();
  // The x rows that lose a site with the slab that leaves are recomputed whole, the others
  // only at their entering end.
  std::uint64_t losing = 0;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 48; ++j)
      losing += model[lin(d, 0, j, k)] != 0 || model[lin(d, 1, j, k)] != 0 ? 1 : 0;
  ASSERT_GT(losing, 0U);
  edt.shift({2, 0, 0}, false);
  model = shifted(model, d, {2, 0, 0}, false);
  (void)edt.update();
  const auto& w = edt.lastWork();
  EXPECT_EQ(w.x_lines, losing) << "the x rows that lost a site whole";
  EXPECT_EQ(w.end_lines, 48U * 40U - losing) << "every other x row's end runs";
  EXPECT_EQ(edt.logicalField(), fromScratch(model, d, {.truncation = 4}));
  // Along z: the entering slab's x rows and y columns whole, the z lines' end runs.
  edt.shift({0, 0, -3}, false);
  model = shifted(model, d, {0, 0, -3}, false);
  (void)edt.update();
  EXPECT_EQ(edt.lastWork().x_lines, 48U * 3U);
  EXPECT_EQ(edt.lastWork().end_lines, 64U * 48U);
  EXPECT_EQ(edt.logicalField(), fromScratch(model, d, {.truncation = 4}));
}

// Work is in proportion to what changed: one new site in a 64^3 box with truncation 4 recomputes
// its row and updates in part only the columns and lines within reach, reading a few values per
// voxel it changes, not the box.
TEST(IncrementalEdt, ASmallChangeUpdatesOnlyNearbyLines) {
  IncrementalEdt edt({64, 64, 64}, {.truncation = 4});
  edt.setSite({30, 30, 30}, true);
  const auto changed = edt.update().size();
  const auto& w = edt.lastWork();
  EXPECT_EQ(w.x_lines, 1U);
  EXPECT_EQ(w.y_lines + w.z_lines, 0U);  // nothing whole
  EXPECT_LE(w.y_partial, 9U);            // the x pass changed |x - 30| <= 4 in one row
  EXPECT_LE(w.z_partial, 9U * 9U);       // the y pass changed a 9 x 9 patch
  EXPECT_GT(changed, 100U);
  EXPECT_LE(w.partial_reads, 8 * changed);
  EXPECT_EQ(edt.squared({33, 30, 30}), 9U);
  EXPECT_EQ(edt.squared({40, 30, 30}), 16U);
  // Removing it again: its parabolas held the envelope, so the lines recompute the window of
  // outputs they held (with truncation), not the whole line.
  edt.setSite({30, 30, 30}, false);
  (void)edt.update();
  EXPECT_EQ(edt.lastWork().y_lines + edt.lastWork().z_lines, 0U);
  EXPECT_GT(edt.lastWork().y_windows, 0U);
  EXPECT_GT(edt.lastWork().z_windows, 0U);
  EXPECT_EQ(edt.squared({33, 30, 30}), 16U);
  EXPECT_EQ(edt.squared({30, 30, 30}), 16U);
}

}  // namespace
}  // namespace voxprm
