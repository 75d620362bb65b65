#pragma once
// Exact surface voxelization of triangle meshes, solid fill by flood fill, grid border marking.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "voxprm/geometry/mesh.h"
#include "voxprm/voxel/grid.h"

namespace voxprm {

/// Exact triangle / axis-aligned box overlap by the separating-axis test (Akenine-Moller 2001,
/// "Fast 3D triangle-box overlap testing"): 13 axes (3 box normals, the triangle normal, 9 edge
/// cross products). The box is closed, so touching counts as overlap.
/// @param box_centre centre of the box, @param half half of its edge lengths (>= 0), same
///        frame and units as the triangle corners.
[[nodiscard]] bool triangleBoxOverlap(const Vec3& box_centre, const Vec3& half,
                                      const std::array<Vec3, 3>& triangle);

/// Sets kVoxelOccupied on every voxel of `grid` whose closed box a triangle of `mesh` touches
/// (exact by triangleBoxOverlap; triangles partly or wholly outside the grid are clipped to
/// it). Only candidate voxels are tested: each triangle is clipped to each z slab and y row of
/// its bounding box and the voxels of the clipped polygon's x range are tested, so thin walls
/// and triangles much larger than a voxel are never missed and huge triangles cost what they
/// cover. Parallel over z slabs; the result does not depend on `threads`.
/// @param flags one byte per voxel (linear order of `grid`); other bits are kept.
/// @pre flags.size() == grid.voxelCount()
/// @return the number of voxels that became occupied.
std::size_t voxelizeSurface(const TriangleMesh& mesh, const GridGeometry& grid,
                            std::span<std::uint8_t> flags, unsigned threads);

/// World triangles by voxel: triangles[offsets[v], offsets[v + 1]) are the triangles (indices
/// into the mesh, ascending) whose surface touches voxel v's closed box widened by the slack.
struct TriangleBins {
  std::vector<std::uint32_t> offsets;  ///< voxelCount + 1 entries
  std::vector<std::uint32_t> triangles;
  [[nodiscard]] std::span<const std::uint32_t> at(std::size_t voxel) const {
    return {triangles.data() + offsets[voxel], triangles.data() + offsets[voxel + 1]};
  }
  [[nodiscard]] bool empty() const { return offsets.empty(); }
};

/// Bins `mesh`'s triangles into the voxels of `grid` they touch, by the same clipping and
/// separating-axis test as voxelizeSurface, each voxel widened by `slack_voxels` (in [0, 1))
/// on every side so that a triangle touching a voxel within rounding is listed there too.
/// Parts of triangles outside the grid are not listed. O(rows crossed + voxels touched) per
/// triangle; parallel over z slabs, the result does not depend on `threads`.
/// @throws InputError when the offsets (4 B per voxel) would exceed `memory_limit_bytes`, or
///         the build's peak (12 B per voxel-triangle pair and 8 B per voxel) would, or there
///         are 2^32 - 1 pairs or more.
[[nodiscard]] TriangleBins binTriangles(
    const TriangleMesh& mesh, const GridGeometry& grid, double slack_voxels, unsigned threads,
    std::uint64_t memory_limit_bytes = std::numeric_limits<std::uint64_t>::max());

/// Solid fill: flood-fills the free voxels 26-connected to the grid border (the outside) and to
/// the voxels containing `free_seeds_world` (seeds outside the grid or in occupied voxels are
/// ignored), then marks every free voxel that was not reached as occupied. An exact surface
/// voxelization of a closed (watertight) mesh separates its inside from the outside in
/// 26-connectivity (a path between two 26-adjacent voxel centres stays inside the two voxels,
/// so it cannot cross the surface without one of them being touched), so closed shells get
/// filled. An open mesh's "inside" leaks through its holes, is reached, and stays free. Free
/// pockets enclosed by occupied voxels become occupied even when not inside any mesh.
/// Scanline (span) flood fill, O(voxels): the flood is sequential, the final relabelling pass
/// runs on `threads` (0 = all cores).
/// @pre flags.size() == grid.voxelCount(); no bit other than kVoxelOccupied is set.
/// @return the number of voxels that became occupied.
std::size_t fillSolid(const GridGeometry& grid, std::span<std::uint8_t> flags,
                      std::span<const Vec3> free_seeds_world = {}, unsigned threads = 0);

/// Marks every voxel on the grid's six faces as occupied (the report's "stage two": the
/// workspace border is an obstacle). @return the number of voxels that became occupied.
std::size_t markBorderOccupied(const GridGeometry& grid, std::span<std::uint8_t> flags);

}  // namespace voxprm
