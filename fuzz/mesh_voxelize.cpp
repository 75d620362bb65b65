// Fuzz target: mesh bytes -> loadMeshFromMemory (assimp) -> buildVoxelMap (exact voxelization,
// solid fill, distance field, medial voxels).
//
// The first input byte picks the format (OBJ, STL, PLY, OFF, COLLADA) and the options of the
// map; the rest is the file. InputError is an accepted outcome (a file assimp cannot read, no
// triangles, a degenerate box); anything else that escapes, a sanitizer report, or a broken
// invariant aborts. Invariants: the vertex mean is finite; occupied voxels are at distance 0 and
// free ones farther; a nearest obstacle is occupied; medial voxels are free; the counts add up.
// Without solid fill and border the occupancy is also checked voxel by voxel against the
// per-voxel triangle/box test over every triangle, in index space (as the voxelizer works)
// with the box grown or shrunk by 1e-6 voxel so that touching cases may go either way.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/voxel/voxel_map.h"
#include "voxprm/voxel/voxelize.h"

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "mesh_voxelize: %s\n", what.c_str());
  std::abort();
}

// Whether some triangle touches voxel ijk's box grown by `slack` voxels (index space).
bool anyTriangleTouches(const std::vector<std::array<voxprm::Vec3, 3>>& tris_index,
                        const voxprm::Vec3i& ijk, double slack) {
  const voxprm::Vec3 centre = ijk.cast<double>() + voxprm::Vec3::Constant(0.5);
  const voxprm::Vec3 half = voxprm::Vec3::Constant(0.5 + slack);
  for (const auto& t : tris_index)
    if (voxprm::triangleBoxOverlap(centre, half, t)) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  FuzzedDataProvider in(data, size);
  const std::uint8_t knobs = in.ConsumeIntegral<std::uint8_t>();
  const std::uint8_t knobs2 = in.ConsumeIntegral<std::uint8_t>();
  static constexpr const char* kFormats[] = {"obj", "stl", "ply", "off", "dae"};
  const std::string format = kFormats[knobs % 5];
  const std::vector<std::uint8_t> file = in.ConsumeRemainingBytes<std::uint8_t>();

  voxprm::LoadedMesh loaded;
  try {
    loaded = voxprm::loadMeshFromMemory(std::as_bytes(std::span(file)), format, "fuzz." + format);
  } catch (const voxprm::InputError&) {
    return 0;
  }
  const voxprm::TriangleMesh& mesh = loaded.mesh;
  if (mesh.empty()) fail("loader returned no triangles without an error");
  if (!loaded.vertex_mean.allFinite()) fail("loader returned a non-finite vertex mean");
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t)
      if (v >= mesh.vertices.size()) fail("triangle index out of range");

  voxprm::VoxelConfig cfg;
  cfg.cells_longest_axis = 2 + (knobs / 5) % 23;  // 2..24
  cfg.metric = (knobs2 & 1) ? voxprm::Metric::chessboard : voxprm::Metric::euclidean;
  cfg.fill_solid = (knobs2 & 2) != 0;
  cfg.border_as_obstacle = (knobs2 & 4) != 0;
  cfg.nearest_obstacle = (knobs2 & 8) != 0;
  cfg.medial_distance = (knobs2 & 16) != 0;
  cfg.threads = (knobs2 & 32) ? 2 : 1;
  cfg.relaxation = (knobs2 >> 6) * 3;
  cfg.memory_limit_bytes = std::uint64_t{64} << 20;
  voxprm::Aabb box = mesh.bounds();
  if (knobs2 & 128) {  // a box that cuts the mesh: triangles are clipped to the grid
    box.max = box.center();
  }
  std::optional<voxprm::VoxelMap> map;
  try {
    map.emplace(voxprm::buildVoxelMap(mesh, box, cfg));
  } catch (const voxprm::InputError&) {
    return 0;  // e.g. a box flat on every axis, or too large for exact float distances
  }

  const voxprm::GridGeometry& grid = map->grid();
  const auto flags = map->flags();
  const auto dist = map->distance();
  const auto nearest = map->nearestObstacle();
  std::size_t occupied = 0;
  for (std::size_t v = 0; v < grid.voxelCount(); ++v) {
    const bool occ = map->occupied(v);
    occupied += occ;
    if (occ && dist[v] != 0.0f) fail("occupied voxel " + std::to_string(v) + " has distance > 0");
    if (!occ && !(dist[v] > 0.0f)) fail("free voxel " + std::to_string(v) + " has distance 0");
    if (occ && map->medial(v)) fail("occupied voxel " + std::to_string(v) + " is medial");
    if (!nearest.empty() && nearest[v] != voxprm::kNoVoxel &&
        (nearest[v] >= grid.voxelCount() || !map->occupied(nearest[v])))
      fail("nearest obstacle of voxel " + std::to_string(v) + " is not occupied");
  }
  const auto& st = map->stats();
  if (st.occupied_voxels != occupied || st.free_voxels + occupied != grid.voxelCount())
    fail("voxel counts do not add up");
  (void)flags;

  // The per-voxel oracle for the surface voxelization, when it is cheap enough.
  if (!cfg.fill_solid && !cfg.border_as_obstacle &&
      grid.voxelCount() * mesh.size() <= std::size_t{1} << 21) {
    std::vector<std::array<voxprm::Vec3, 3>> tris_index;
    for (std::size_t t = 0; t < mesh.size(); ++t) {
      auto c = mesh.corners(t);
      for (auto& p : c) p = grid.toIndexSpace(p);
      tris_index.push_back(c);
    }
    for (std::size_t v = 0; v < grid.voxelCount(); ++v) {
      const voxprm::Vec3i ijk = grid.voxel(v);
      if (map->occupied(v) && !anyTriangleTouches(tris_index, ijk, 1e-6))
        fail("voxel " + std::to_string(v) + " is occupied but no triangle touches it");
      if (!map->occupied(v) && anyTriangleTouches(tris_index, ijk, -1e-6))
        fail("voxel " + std::to_string(v) + " is free but a triangle overlaps it");
    }
  }
  return 0;
}
