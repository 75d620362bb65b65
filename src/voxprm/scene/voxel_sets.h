#pragma once
// Scene content from a voxel map: the medial voxels as points coloured by clearance.
#include <cstddef>
#include <string>

#include "voxprm/scene/scene.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

/// The medial voxels of `map` as a point set at the voxel centres (world frame), with the
/// distance field (metres to the nearest occupied voxel centre) as the per-point scalar, so the
/// exporters colour them by clearance through viridis. When there are more than `max_points`
/// medial voxels, every ceil(n / max_points)-th one (in linear index order) is kept, so big maps
/// stay viewable; the name then says so ("medial voxels (1 in 3)").
/// @pre max_points > 0.
[[nodiscard]] PointSet medialPointSet(const VoxelMap& map, std::size_t max_points = 200000,
                                      const std::string& name = "medial voxels");

}  // namespace voxprm
