#pragma once
// Medial voxels: the local maxima of a distance field over the 26-neighbourhood.
#include <cstddef>
#include <cstdint>
#include <span>

#include "voxprm/core/types.h"

namespace voxprm {

/// Sets kVoxelMedial on every medial voxel and clears it elsewhere. A voxel v is medial when
/// its distance d = distance[v] is positive and finite and at most `relaxation` of its 26
/// neighbours have distance >= d; neighbours outside the grid count as obstacles (distance 0,
/// so they never count). relaxation 0 keeps only strict peaks; 2 keeps the centre lines of
/// corridors; larger values keep more. A grid without obstacles (distance +inf) has no medial
/// voxels. Ties count as "at least as far": a ridge two voxels wide (an even-width corridor) or
/// a medial sheet (between parallel walls) has many tied neighbours and needs a larger k.
/// O(26 voxels), vectorized over rows; parallel over z slabs, independent of `threads`.
/// @param distance one value per voxel, linear index i + nx (j + ny k), any unit.
/// @pre 0 <= relaxation <= 26; distance.size() == flags.size() == nx ny nz.
/// @return the number of medial voxels.
std::size_t markMedial(std::span<const float> distance, const Vec3i& dims, int relaxation,
                       std::span<std::uint8_t> flags, unsigned threads);

}  // namespace voxprm
