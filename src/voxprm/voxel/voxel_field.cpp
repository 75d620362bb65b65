#include "voxprm/voxel/voxel_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "voxprm/core/error.h"
#include "voxprm/voxel/passage_frame_impl.h"

namespace voxprm {

std::vector<std::size_t> VoxelField::medialVoxels() const {
  VoxelQuery q;
  q.medial_only = true;
  return select(q);
}

double VoxelField::clearanceAt(const Vec3& p_world) const {
  const GridGeometry& gd = grid();
  const auto id = gd.linearAt(p_world);
  return id ? static_cast<double>(voxelDistance(*id)) : 0.0;
}

double VoxelField::medialDistanceAt(const Vec3& p_world) const {
  const GridGeometry& gd = grid();
  VOXPRM_DEMAND(hasMedialDistance(), "the map was built without medial_distance");
  const auto id = gd.linearAt(p_world);
  return id ? static_cast<double>(voxelMedialDistance(*id))
            : std::numeric_limits<double>::infinity();
}

PassageFrame VoxelField::passageFrame(std::size_t id, int spacing) const {
  return passageFrameOf(*this, grid(), id, spacing);
}

bool VoxelField::occupiedAt(const Vec3& p_world) const {
  const GridGeometry& gd = grid();
  const auto id = gd.linearAt(p_world);
  return !id || occupied(*id);
}

}  // namespace voxprm
