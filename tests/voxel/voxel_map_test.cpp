#include "voxprm/voxel/voxel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "voxprm/core/error.h"
#include "voxprm/core/rng.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/voxel/medial.h"

namespace voxprm {
namespace {

// A grid with one voxel of edge 1 per unit, origin 0, and the border as the only obstacle.
VoxelMap emptyRoom(const Vec3i& dims, int relaxation, Metric metric = Metric::euclidean) {
  VoxelConfig cfg;
  cfg.voxel_size_m = 1.0;
  cfg.relaxation = relaxation;
  cfg.border_as_obstacle = true;
  cfg.metric = metric;
  return buildVoxelMap(TriangleMesh{}, Aabb(Vec3::Zero(), dims.cast<double>()), cfg);
}

TEST(Medial, BoxRoomCentreIsTheOnlyStrictPeak) {
  for (Metric metric : {Metric::euclidean, Metric::chessboard}) {
    const VoxelMap map = emptyRoom({11, 11, 11}, 0, metric);
    const auto medial = map.medialVoxels();
    ASSERT_EQ(medial.size(), 1u) << metricName(metric);
    EXPECT_EQ(map.grid().voxel(medial[0]), Vec3i(5, 5, 5));
    EXPECT_EQ(map.stats().max_clearance_m, 5.0);
    EXPECT_EQ(map.clearanceAt(Vec3(5.5, 5.5, 5.5)), 5.0);
  }
}

TEST(Medial, SquareCorridorCentreLine) {
  const VoxelMap map = emptyRoom({41, 9, 9}, 2);
  const auto medial = map.medialVoxels();
  for (int i = 5; i <= 35; ++i) EXPECT_TRUE(map.medial(map.grid().linear(Vec3i(i, 4, 4)))) << i;
  for (std::size_t v : medial) {
    const Vec3i p = map.grid().voxel(v);
    EXPECT_EQ(p.y(), 4) << p.transpose();
    EXPECT_EQ(p.z(), 4) << p.transpose();
  }
  // Strict peaks only: a corridor has none inside its straight part.
  const VoxelMap strict = emptyRoom({41, 9, 9}, 0);
  for (int i = 5; i <= 35; ++i) EXPECT_FALSE(strict.medial(strict.grid().linear(Vec3i(i, 4, 4))));
}

TEST(Medial, TwoRoomsJoinedByANarrowSlot) {
  // Rooms x in [0, 15) and (16, 31), wall at voxel i = 15 with a 3 x 3 slot at j, k in 5..7.
  TriangleMesh wall;
  wall.append(makeBox(Vec3(15.2, 0, 0), Vec3(15.8, 4.8, 13)));
  wall.append(makeBox(Vec3(15.2, 8.2, 0), Vec3(15.8, 13, 13)));
  wall.append(makeBox(Vec3(15.2, 4.8, 0), Vec3(15.8, 8.2, 4.8)));
  wall.append(makeBox(Vec3(15.2, 4.8, 8.2), Vec3(15.8, 8.2, 13)));
  VoxelConfig cfg;
  cfg.voxel_size_m = 1.0;
  cfg.border_as_obstacle = true;
  cfg.relaxation = 2;
  cfg.medial_distance = true;
  const VoxelMap map = buildVoxelMap(wall, Aabb(Vec3::Zero(), Vec3(31, 13, 13)), cfg);
  const GridGeometry& g = map.grid();
  for (int j = 0; j < 13; ++j)
    for (int k = 0; k < 13; ++k)
      EXPECT_EQ(map.occupied(g.linear(Vec3i(15, j, k))), !(j >= 5 && j <= 7 && k >= 5 && k <= 7));
  const std::size_t slot = g.linear(Vec3i(15, 6, 6));
  EXPECT_TRUE(map.medial(slot));
  EXPECT_EQ(map.distance()[slot], 2.0f);  // to the slot's rim
  EXPECT_GE(map.stats().max_clearance_m, 6.0);
  EXPECT_EQ(map.medialDistance()[slot], 0.0f);
  // The slot is the only medial voxel of the wall plane.
  for (std::size_t v : map.medialVoxels())
    if (g.voxel(v).x() == 15) {
      EXPECT_EQ(v, slot);
    }
}

TEST(Medial, OutOfGridNeighboursCountAsObstacles) {
  // One free voxel in a 1 x 1 x 1 grid would be a peak, but it has no obstacle: no medial.
  const Vec3i dims(3, 1, 1);
  std::vector<std::uint8_t> flags = {kVoxelOccupied, 0, 0};
  const std::vector<float> d = {0.0f, 1.0f, 2.0f};
  EXPECT_EQ(markMedial(d, dims, 0, flags, 1), 1u);  // voxel 2: its only neighbour is lower
  EXPECT_EQ(flags[2], kVoxelMedial);
  const std::vector<float> inf(3, std::numeric_limits<float>::infinity());
  EXPECT_EQ(markMedial(inf, dims, 26, flags, 1), 0u);
  EXPECT_EQ(flags[2], 0);
}

TEST(Medial, RelaxationCountsNeighboursAtLeastAsFar) {
  // Brute force on a random field, every k.
  const Vec3i dims(9, 8, 7);
  Rng rng(4);
  std::vector<float> d(static_cast<std::size_t>(dims.prod()));
  for (auto& x : d) x = static_cast<float>(rng.below(5));
  for (int k : {0, 1, 2, 5, 13, 26}) {
    std::vector<std::uint8_t> flags(d.size(), 0);
    markMedial(d, dims, k, flags, 2);
    for (std::size_t v = 0; v < d.size(); ++v) {
      const Vec3i p(static_cast<int>(v % 9), static_cast<int>(v / 9 % 8), static_cast<int>(v / 72));
      int uphill = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Vec3i q = p + Vec3i(dx, dy, dz);
            if ((dx || dy || dz) && (q.array() >= 0).all() && (q.array() < dims.array()).all())
              uphill += d[q.x() + 9 * (q.y() + 8 * q.z())] >= d[v];
          }
      ASSERT_EQ((flags[v] & kVoxelMedial) != 0, d[v] > 0 && uphill <= k) << v << " k " << k;
    }
  }
}

TEST(PassageFrame, AcrossAFlatRoomAndAlongACorridor) {
  // A flat room (41 x 41 x 9, walls all round): in its middle the only strong direction is z,
  // slot-like. A square corridor (41 x 9 x 9): the weak direction is x, tube-like. Off the
  // centre line (one voxel aside) the frames hold too: they do not need the medial ridge.
  // Passages one voxel wide (41 x 3 x 3, 41 x 41 x 3) have no gradient inside (every
  // difference meets walls on both sides): the frame comes from where the walls are, and must
  // say the same, at any stencil spacing.
  const VoxelMap flat = emptyRoom({41, 41, 9}, 2);
  const VoxelMap corridor = emptyRoom({41, 9, 9}, 2);
  const VoxelMap thin_slot = emptyRoom({41, 41, 3}, 2);
  const VoxelMap thin_tube = emptyRoom({41, 3, 3}, 2);
  struct Case {
    const VoxelMap* map;
    Vec3i voxel;
    bool slot;  // slot: axis 0 along z; tube: axis 2 along x
    int spacing;
  };
  for (const Case& k :
       {Case{&flat, {20, 20, 4}, true, 2}, Case{&flat, {20, 21, 3}, true, 2},
        Case{&corridor, {20, 4, 4}, false, 2}, Case{&corridor, {20, 5, 4}, false, 2},
        Case{&thin_slot, {20, 20, 1}, true, 1}, Case{&thin_slot, {20, 20, 1}, true, 2},
        Case{&thin_tube, {20, 1, 1}, false, 1}, Case{&thin_tube, {20, 1, 1}, false, 2}}) {
    const PassageFrame f = k.map->passageFrame(k.map->grid().linear(k.voxel), k.spacing);
    ASSERT_TRUE(f.valid) << k.voxel.transpose();
    const double gap01 = f.strength[0] - f.strength[1], gap12 = f.strength[1] - f.strength[2];
    if (k.slot) {
      EXPECT_GT(std::abs(f.axes.col(0).z()), 0.99) << f.axes;
      EXPECT_GT(gap01, gap12) << f.strength;
      EXPECT_GE(f.strength[0], f.strength[1]);
      EXPECT_GE(f.strength[1], f.strength[2]);
      EXPECT_LE(f.strength[0], 1.0 + 1e-9);
    } else {
      EXPECT_GT(std::abs(f.axes.col(2).x()), 0.99) << f.axes;
      EXPECT_LT(gap01, gap12) << f.strength;
      EXPECT_NEAR(f.strength[2], 0.0, 1e-9);
    }
  }
  // An occupied voxel has no frame.
  const VoxelMap room = emptyRoom({9, 9, 9}, 2);
  EXPECT_FALSE(room.passageFrame(room.grid().linear(Vec3i(0, 4, 4)), 1).valid);
}

TEST(VoxelMap, MemoryRefusalMessage) {
  VoxelConfig cfg;
  cfg.cells_longest_axis = 10;
  cfg.memory_limit_bytes = 1000;
  try {
    (void)buildVoxelMap(TriangleMesh{}, Aabb(Vec3::Zero(), Vec3::Ones()), cfg);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "voxel map needs 4.88 KiB (10 x 10 x 10 voxels at 5 B per voxel), more than the "
                 "memory limit of 1000 B");
  }
  cfg.nearest_obstacle = cfg.medial_distance = true;
  EXPECT_EQ(cfg.bytesPerVoxel(), 13u);
}

TEST(VoxelMap, ConfigErrors) {
  auto message = [](VoxelConfig cfg) -> std::string {
    try {
      cfg.validate();
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  VoxelConfig c;
  c.relaxation = 27;
  EXPECT_EQ(message(c), "voxel config relaxation: must be in 0..26, got 27");
  c = {};
  c.cells_longest_axis = 0;
  EXPECT_EQ(message(c), "voxel config cells_longest_axis: must be at least 1, got 0");
  c = {};
  c.voxel_size_m = -1;
  EXPECT_EQ(message(c), "voxel config voxel_size_m: must be a finite number >= 0, got -1");
}

TEST(VoxelMap, ThreadCountDoesNotChangeTheResult) {
  Rng rng(8);
  TriangleMesh soup;
  for (int t = 0; t < 300; ++t) {
    const auto u = static_cast<std::uint32_t>(soup.vertices.size());
    const Vec3 a = rng.inBox(Aabb(Vec3::Zero(), Vec3(4, 3, 2)));
    for (int c = 0; c < 3; ++c)
      soup.vertices.push_back(a + 0.3 * Vec3(rng.normal(), rng.normal(), rng.normal()));
    soup.triangles.push_back({u, u + 1, u + 2});
  }
  soup.append(makeBox(Vec3(1, 1, 0.5), Vec3(2, 2, 1.5)));
  VoxelConfig cfg;
  cfg.cells_longest_axis = 47;
  cfg.nearest_obstacle = cfg.medial_distance = true;
  cfg.threads = 1;
  const VoxelMap a = buildVoxelMap(soup, soup.bounds(), cfg);
  cfg.threads = 2;
  const VoxelMap b = buildVoxelMap(soup, soup.bounds(), cfg);
  ASSERT_TRUE(std::equal(a.flags().begin(), a.flags().end(), b.flags().begin()));
  ASSERT_TRUE(std::equal(a.distance().begin(), a.distance().end(), b.distance().begin()));
  ASSERT_TRUE(std::equal(a.nearestObstacle().begin(), a.nearestObstacle().end(),
                         b.nearestObstacle().begin()));
  ASSERT_TRUE(
      std::equal(a.medialDistance().begin(), a.medialDistance().end(), b.medialDistance().begin()));
  EXPECT_GT(a.stats().filled_voxels, 0u);
  EXPECT_EQ(a.stats().occupied_voxels + a.stats().free_voxels, a.grid().voxelCount());
  // Distances are to the nearest occupied voxel's centre.
  const auto& g = a.grid();
  for (std::size_t v = 0; v < g.voxelCount(); v += 7) {
    const std::size_t o = a.nearestObstacle()[v];
    ASSERT_TRUE(a.occupied(o));
    ASSERT_NEAR(a.distance()[v], (g.centre(v) - g.centre(o)).norm(), 1e-5);
  }
}

TEST(VoxelMap, QueriesMatchAScan) {
  VoxelConfig cfg;
  cfg.voxel_size_m = 0.5;
  cfg.medial_distance = true;
  TriangleMesh world = makeBox(Vec3(1, 1, 1), Vec3(2, 3, 2));
  world.append(makeBox(Vec3(3, 0, 0), Vec3(3.2, 4, 4)));
  const VoxelMap map = buildVoxelMap(world, Aabb(Vec3::Zero(), Vec3(5, 4, 4)), cfg);
  const auto& g = map.grid();
  VoxelQuery q;
  q.min_clearance_m = 0.7;
  q.max_clearance_m = 1.2;
  q.box_world = Aabb(Vec3(0.3, 0.2, -1), Vec3(2.6, 3.9, 2.75));
  q.max_medial_distance_m = 1.0;
  std::vector<std::size_t> expect;
  for (std::size_t v = 0; v < g.voxelCount(); ++v) {
    const Vec3 c = g.centre(v);
    const float d = map.distance()[v];
    if (!map.occupied(v) && d >= 0.7 && d <= 1.2 && q.box_world->contains(c) &&
        map.medialDistance()[v] <= 1.0)
      expect.push_back(v);
  }
  EXPECT_FALSE(expect.empty());
  EXPECT_EQ(map.select(q), expect);
  std::vector<std::size_t> medial;
  for (std::size_t v = 0; v < g.voxelCount(); ++v)
    if (map.flags()[v] & kVoxelMedial) medial.push_back(v);
  EXPECT_EQ(map.medialVoxels(), medial);
  EXPECT_EQ(map.stats().medial_voxels, medial.size());
  EXPECT_EQ(map.clearanceAt(Vec3(-1, 0, 0)), 0.0);
  EXPECT_TRUE(map.occupiedAt(Vec3(1.5, 2, 1.5)));  // inside the filled box
  EXPECT_FALSE(map.occupiedAt(Vec3(0.25, 0.25, 0.25)));
}

// The OMPL.app worlds are mostly parallel walls: their medial sets are sheets of tied voxels,
// which the report's definition only keeps with a larger relaxation (Easy: none at k = 2).
TEST(VoxelMap, OmplAppWorldsSmoke) {
  const std::pair<const char*, int> cases[] = {{"Easy_env.dae", 8}, {"cubicles_env.dae", 2}};
  for (const auto& [file, relaxation] : cases) {
    const auto loaded = loadMesh(std::filesystem::path(VOXPRM_DATA_DIR) / "omplapp" / file);
    VoxelConfig cfg;
    cfg.cells_longest_axis = 64;
    cfg.relaxation = relaxation;
    const VoxelMap map = buildVoxelMap(loaded.mesh, loaded.mesh.bounds(), cfg);
    EXPECT_EQ(map.grid().dims().maxCoeff(), 64) << file;
    EXPECT_GT(map.stats().surface_voxels, 0u) << file;
    EXPECT_GT(map.stats().free_voxels, 0u) << file;
    EXPECT_GT(map.stats().medial_voxels, 0u) << file;
    EXPECT_GT(map.stats().max_clearance_m, 0.0) << file;
    EXPECT_LT(map.stats().max_clearance_m, loaded.mesh.bounds().extent().norm()) << file;
    for (std::size_t v : map.medialVoxels()) ASSERT_GT(map.distance()[v], 0.0f);
  }
}

}  // namespace
}  // namespace voxprm
