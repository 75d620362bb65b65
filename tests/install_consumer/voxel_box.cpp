// voxprm::voxel alone: a hollow box world built in code, voxelized; the distance field must
// be largest at the centre of the room and zero in its walls. Exit 0 when it is, 1 otherwise.
#include <cmath>
#include <cstdio>
#include <exception>

#include "voxprm/geometry/mesh.h"
#include "voxprm/voxel/voxel_map.h"

int main() {
  try {
    // A 10 m room: six 1 m thick walls around an 8 m cube of free space.
    voxprm::TriangleMesh world;
    const voxprm::Vec3 lo(0, 0, 0), hi(10, 10, 10);
    for (int axis = 0; axis < 3; ++axis) {
      voxprm::Vec3 a = lo, b = hi;
      b[axis] = 1;
      world.append(voxprm::makeBox(a, b));
      a[axis] = 9;
      b[axis] = 10;
      world.append(voxprm::makeBox(a, b));
    }
    voxprm::Aabb box;
    box.min = lo;
    box.max = hi;
    voxprm::VoxelConfig cfg;
    cfg.cells_longest_axis = 40;
    cfg.threads = 1;
    // 32 free voxels across: the centre is a 2 x 2 x 2 block of ties, each with 7 neighbours
    // as far from the walls (medial.h), so the medial relaxation must allow them.
    cfg.relaxation = 8;
    // The room is closed: the solid fill, which fills what it cannot reach from the grid's
    // border, starts from a point inside it too, so that only the walls are filled.
    cfg.free_seeds_world = {voxprm::Vec3(5, 5, 5)};
    const voxprm::VoxelMap map = voxprm::buildVoxelMap(world, box, cfg);
    const double centre = map.clearanceAt(voxprm::Vec3(5, 5, 5));
    const double wall = map.clearanceAt(voxprm::Vec3(0.5, 5, 5));
    const double near_wall = map.clearanceAt(voxprm::Vec3(2, 5, 5));
    std::printf(
        "voxel_box: %zu free voxels, %zu medial, clearance %.3f at the centre, %.3f in a "
        "wall, %.3f 1 m from a wall\n",
        map.stats().free_voxels, map.stats().medial_voxels, centre, wall, near_wall);
    // The room's centre is 4 m from each wall, to within a voxel (0.25 m).
    const bool ok = std::abs(centre - 4.0) < 0.5 && wall == 0.0 && near_wall < centre &&
                    map.stats().max_clearance_m == centre && map.stats().medial_voxels > 0;
    std::printf("voxel_box: %s\n", ok ? "all checks passed" : "FAILED");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxel_box: %s\n", e.what());
    return 1;
  }
}
