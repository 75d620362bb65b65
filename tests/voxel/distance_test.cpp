#include "voxprm/voxel/distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"

namespace voxprm {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Grid {
  Vec3i dims;
  std::vector<std::uint8_t> flags;
  [[nodiscard]] std::size_t size() const { return flags.size(); }
  [[nodiscard]] Vec3i ijk(std::size_t v) const {
    return {static_cast<int>(v % dims.x()), static_cast<int>((v / dims.x()) % dims.y()),
            static_cast<int>(v / (static_cast<std::size_t>(dims.x()) * dims.y()))};
  }
};

Grid randomGrid(const Vec3i& dims, double density, std::uint64_t seed) {
  Grid g{dims, std::vector<std::uint8_t>(static_cast<std::size_t>(dims.prod()), 0)};
  Rng rng(seed);
  for (auto& f : g.flags) f = rng.uniform01() < density ? 1 : 0;
  return g;
}

// O(n * sites) references: squared Euclidean and max-norm distance to the nearest site.
std::vector<double> bruteForce(const Grid& g, bool chessboard) {
  std::vector<Vec3i> sites;
  for (std::size_t v = 0; v < g.size(); ++v)
    if (g.flags[v]) sites.push_back(g.ijk(v));
  std::vector<double> out(g.size(), std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < g.size(); ++v) {
    const Vec3i p = g.ijk(v);
    for (const Vec3i& s : sites) {
      const Vec3i d = (p - s).cwiseAbs();
      const double m = chessboard ? d.maxCoeff() : static_cast<double>(d.squaredNorm());
      out[v] = std::min(out[v], m);
    }
  }
  return out;
}

const Vec3i kShapes[] = {{1, 1, 1},  {7, 5, 3},   {16, 9, 11}, {20, 1, 13},
                         {1, 17, 6}, {33, 17, 5}, {18, 18, 18}};
const double kDensities[] = {0.0, 0.003, 0.05, 0.4, 1.0};

TEST(DistanceTransform, EuclideanEqualsBruteForceExactly) {
  std::uint64_t seed = 1;
  for (const Vec3i& dims : kShapes)
    for (double density : kDensities) {
      const Grid g = randomGrid(dims, density, seed++);
      const auto ref = bruteForce(g, false);
      for (unsigned threads : {1u, 2u, 3u}) {
        std::vector<float> d2(g.size());
        std::vector<std::uint32_t> nearest(g.size());
        distanceTransform(g.flags, 1, dims, {.threads = threads, .squared = true}, d2, nearest);
        for (std::size_t v = 0; v < g.size(); ++v) {
          ASSERT_EQ(static_cast<double>(d2[v]), ref[v])
              << "dims " << dims.transpose() << " density " << density << " voxel " << v;
          if (ref[v] == std::numeric_limits<double>::infinity()) {
            ASSERT_EQ(nearest[v], kNoVoxel);
          } else {
            ASSERT_LT(nearest[v], g.size());
            ASSERT_TRUE(g.flags[nearest[v]]) << "nearest is not a site";
            ASSERT_EQ((g.ijk(v) - g.ijk(nearest[v])).squaredNorm(), ref[v]);
          }
        }
      }
    }
}

TEST(DistanceTransform, EuclideanMetresIsSqrtTimesScale) {
  const Grid g = randomGrid({13, 11, 9}, 0.02, 99);
  const auto ref = bruteForce(g, false);
  std::vector<float> d(g.size());
  distanceTransform(g.flags, 1, g.dims, {.threads = 2, .scale = 0.25f}, d);
  for (std::size_t v = 0; v < g.size(); ++v)
    ASSERT_EQ(d[v], std::sqrt(static_cast<float>(ref[v])) * 0.25f);
}

TEST(DistanceTransform, ChessboardEqualsBruteForceMaxNorm) {
  std::uint64_t seed = 100;
  for (const Vec3i& dims : kShapes)
    for (double density : kDensities) {
      const Grid g = randomGrid(dims, density, seed++);
      const auto ref = bruteForce(g, true);
      std::vector<float> d(g.size());
      std::vector<std::uint32_t> nearest(g.size());
      distanceTransform(g.flags, 1, dims, {.metric = Metric::chessboard, .scale = 2.0f}, d,
                        nearest);
      for (std::size_t v = 0; v < g.size(); ++v) {
        ASSERT_EQ(static_cast<double>(d[v]), 2.0 * ref[v])
            << "dims " << dims.transpose() << " density " << density << " voxel " << v;
        if (ref[v] != std::numeric_limits<double>::infinity()) {
          ASSERT_TRUE(g.flags[nearest[v]]);
          ASSERT_EQ((g.ijk(v) - g.ijk(nearest[v])).cwiseAbs().maxCoeff(), ref[v]);
        } else {
          ASSERT_EQ(nearest[v], kNoVoxel);
        }
      }
    }
}

TEST(DistanceTransform, SiteBitsSelectTheSites) {
  Grid g = randomGrid({9, 8, 7}, 0.1, 5);
  std::vector<std::uint8_t> other(g.size());
  for (std::size_t v = 0; v < g.size(); ++v) other[v] = g.flags[v] ? 4 : 1;  // sites under bit 4
  std::vector<float> a(g.size()), b(g.size());
  distanceTransform(g.flags, 1, g.dims, {.squared = true}, a);
  distanceTransform(other, 4, g.dims, {.squared = true}, b);
  EXPECT_EQ(a, b);
}

TEST(DistanceTransform, EmptyGridIsInfinite) {
  const Grid g = randomGrid({5, 6, 7}, 0.0, 1);
  for (Metric m : {Metric::euclidean, Metric::chessboard}) {
    std::vector<float> d(g.size(), 3.0f);
    distanceTransform(g.flags, 1, g.dims, {.metric = m}, d);
    for (float x : d) ASSERT_EQ(x, kInf);
  }
}

TEST(DistanceTransform, LargerGridThreadCountsAgree) {
  const Grid g = randomGrid({70, 41, 37}, 0.0005, 77);
  std::vector<float> a(g.size()), b(g.size());
  std::vector<std::uint32_t> fa(g.size()), fb(g.size());
  distanceTransform(g.flags, 1, g.dims, {.threads = 1}, a, fa);
  distanceTransform(g.flags, 1, g.dims, {.threads = 2}, b, fb);
  EXPECT_EQ(a, b);
  EXPECT_EQ(fa, fb);
}

// The kernels of the Euclidean passes (scalar; AVX-512 where the CPU has it, 16 x columns a
// vector): each equals brute force, and they agree with each other bit for bit, nearest sites
// included (both break ties towards the smaller index). Widths around and off the lane count,
// lines with no site, and a lattice of sites for many ties.
std::vector<detail::EdtKernel> availableKernels() {
  std::vector<detail::EdtKernel> out{detail::EdtKernel::scalar};
  if (detail::edtKernelAvailable(detail::EdtKernel::avx512))
    out.push_back(detail::EdtKernel::avx512);
  return out;
}

TEST(DistanceTransform, KernelsEqualBruteForceAndEachOther) {
  if (!detail::edtKernelAvailable(detail::EdtKernel::avx512))
    std::cout << "[ NOTE     ] no AVX-512 kernel (CPU or build): the scalar kernel only\n";
  const Vec3i shapes[] = {{15, 4, 6},  {16, 9, 5},  {17, 6, 7}, {31, 3, 20}, {33, 17, 9},
                          {47, 2, 13}, {1, 40, 21}, {64, 5, 3}, {70, 1, 1}};
  const double densities[] = {0.0, 0.002, 0.03, 0.3, 1.0};
  std::uint64_t seed = 500;
  for (const Vec3i& dims : shapes)
    for (double density : densities) {
      const Grid g = randomGrid(dims, density, seed++);
      const auto ref = bruteForce(g, false);
      std::vector<float> d0, m0;
      std::vector<std::uint32_t> f0;
      for (const detail::EdtKernel kernel : availableKernels())
        for (unsigned threads : {1u, 3u}) {
          std::vector<float> d2(g.size()), m(g.size());
          std::vector<std::uint32_t> nearest(g.size());
          detail::distanceTransformWith(kernel, g.flags, 1, dims,
                                        {.threads = threads, .squared = true}, d2, nearest);
          detail::distanceTransformWith(kernel, g.flags, 1, dims,
                                        {.threads = threads, .scale = 0.3f}, m);
          for (std::size_t v = 0; v < g.size(); ++v) {
            ASSERT_EQ(static_cast<double>(d2[v]), ref[v])
                << "kernel " << static_cast<int>(kernel) << " dims " << dims.transpose()
                << " density " << density << " voxel " << v;
            if (ref[v] != std::numeric_limits<double>::infinity()) {
              ASSERT_TRUE(g.flags[nearest[v]]);
              ASSERT_EQ((g.ijk(v) - g.ijk(nearest[v])).squaredNorm(), ref[v]);
            } else {
              ASSERT_EQ(nearest[v], kNoVoxel);
            }
          }
          if (d0.empty()) {
            d0 = d2, m0 = m, f0 = nearest;
          } else {
            ASSERT_EQ(d2, d0);
            ASSERT_EQ(m, m0);
            ASSERT_EQ(nearest, f0) << "dims " << dims.transpose() << " density " << density;
          }
        }
    }
}

TEST(DistanceTransform, KernelsAgreeOnLargerGridsWithTies) {
  Grid lattice{{45, 38, 29}, {}};
  lattice.flags.assign(static_cast<std::size_t>(lattice.dims.prod()), 0);
  for (std::size_t v = 0; v < lattice.size(); ++v) {
    const Vec3i p = lattice.ijk(v);
    lattice.flags[v] = p.x() % 6 == 1 && p.y() % 4 == 2 && p.z() % 5 == 0;
  }
  for (const Grid& g :
       {randomGrid({83, 50, 37}, 0.0004, 61), randomGrid({40, 90, 35}, 0.02, 62), lattice}) {
    std::vector<float> d0;
    std::vector<std::uint32_t> f0;
    for (const detail::EdtKernel kernel : availableKernels()) {
      std::vector<float> d(g.size());
      std::vector<std::uint32_t> f(g.size());
      detail::distanceTransformWith(kernel, g.flags, 1, g.dims, {.threads = 2}, d, f);
      if (d0.empty()) {
        d0 = d, f0 = f;
      } else {
        EXPECT_EQ(d, d0);
        EXPECT_EQ(f, f0);
      }
    }
  }
}

TEST(Metric, ParseAndName) {
  EXPECT_EQ(parseMetric("euclidean"), Metric::euclidean);
  EXPECT_EQ(parseMetric("chessboard"), Metric::chessboard);
  EXPECT_EQ(metricName(Metric::chessboard), "chessboard");
  try {
    (void)parseMetric("manhattan");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "unknown metric 'manhattan' (expected euclidean or chessboard)");
  }
}

}  // namespace
}  // namespace voxprm
