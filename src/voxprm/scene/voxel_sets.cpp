#include "voxprm/scene/voxel_sets.h"

#include "voxprm/core/error.h"

namespace voxprm {

PointSet medialPointSet(const VoxelMap& map, std::size_t max_points, const std::string& name) {
  VOXPRM_DEMAND(max_points > 0, "medialPointSet: max_points must be positive");
  const std::vector<std::size_t> ids = map.medialVoxels();
  const std::size_t stride = ids.empty() ? 1 : (ids.size() + max_points - 1) / max_points;
  PointSet set;
  set.name = stride > 1 ? name + " (1 in " + std::to_string(stride) + ")" : name;
  set.scalar_name = "clearance (world units)";
  set.positions.reserve(ids.size() / stride + 1);
  set.scalars.reserve(ids.size() / stride + 1);
  const auto distance = map.distance();
  for (std::size_t i = 0; i < ids.size(); i += stride) {
    set.positions.push_back(map.grid().centre(ids[i]));
    set.scalars.push_back(distance[ids[i]]);
  }
  set.point_size_px = 4.0;
  return set;
}

}  // namespace voxprm
