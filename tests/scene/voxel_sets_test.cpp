#include "voxprm/scene/voxel_sets.h"

#include <gtest/gtest.h>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {

VoxelMap roomWithPillar() {
  VoxelConfig cfg;
  cfg.cells_longest_axis = 20;
  cfg.relaxation = 2;
  cfg.border_as_obstacle = true;
  cfg.threads = 1;
  return buildVoxelMap(makeBox({-1, -1, -3}, {1, 1, 3}), Aabb{Vec3(-5, -5, -3), Vec3(5, 5, 3)},
                       cfg);
}

TEST(MedialPointSet, EveryMedialVoxelAtItsCentreWithItsClearance) {
  const VoxelMap map = roomWithPillar();
  const std::vector<std::size_t> ids = map.medialVoxels();
  ASSERT_GT(ids.size(), 10u);
  const PointSet set = medialPointSet(map);
  EXPECT_EQ(set.name, "medial voxels");
  EXPECT_EQ(set.scalar_name, "clearance (world units)");
  ASSERT_EQ(set.positions.size(), ids.size());
  ASSERT_EQ(set.scalars.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_TRUE(set.positions[i].isApprox(map.grid().centre(ids[i])));
    EXPECT_EQ(set.scalars[i], map.distance()[ids[i]]);
    EXPECT_TRUE(map.medial(ids[i]));
    EXPECT_GT(set.scalars[i], 0.0);
  }
  EXPECT_TRUE(set.colors.empty());  // coloured through the scalars
}

TEST(MedialPointSet, SubsamplesEveryKthWhenTooMany) {
  const VoxelMap map = roomWithPillar();
  const std::vector<std::size_t> ids = map.medialVoxels();
  const std::size_t max_points = ids.size() / 3;  // stride ceil(n / max) = 3 or 4
  const std::size_t stride = (ids.size() + max_points - 1) / max_points;
  const PointSet set = medialPointSet(map, max_points, "m");
  EXPECT_EQ(set.name, "m (1 in " + std::to_string(stride) + ")");
  EXPECT_LE(set.positions.size(), max_points);
  ASSERT_EQ(set.positions.size(), (ids.size() + stride - 1) / stride);
  for (std::size_t i = 0; i < set.positions.size(); ++i)
    EXPECT_TRUE(set.positions[i].isApprox(map.grid().centre(ids[i * stride])));
  EXPECT_THROW((void)medialPointSet(map, 0), InternalError);
}

}  // namespace
}  // namespace voxprm
