#pragma once
// Mesh loading through assimp, walking the scene graph exactly as OMPL.app does
// (omplapp/src/omplapp/geometry/detail/assimpUtil.cpp): node transforms multiplied parent times
// child from the root (which holds COLLADA's Z-up -> Y-up rotation), each mesh instance
// transformed in float, only 3-index faces kept as triangles.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "voxprm/geometry/mesh.h"

namespace voxprm {

struct LoadedMesh {
  /// Node-transformed triangles (world frame of the file), degenerate ones dropped.
  TriangleMesh mesh;
  /// Triangles read from the file (3-index faces), before dropping degenerate ones.
  std::size_t file_triangles{0};
  /// Zero-area triangles that were dropped.
  std::size_t degenerate_dropped{0};
  /// OMPL.app's reference point: the float mean of every node-transformed vertex of every mesh
  /// instance (point and line meshes and duplicates included).
  Vec3 vertex_mean{Vec3::Zero()};
  /// Vertices that entered vertex_mean.
  std::size_t mean_vertex_count{0};
};

/// Loads COLLADA, OBJ, STL, PLY, OFF (anything assimp 5.2 reads).
/// @throws InputError naming the file: missing, a directory, unreadable, unparsable, no
///         triangles, only degenerate triangles, or a non-finite vertex.
[[nodiscard]] LoadedMesh loadMesh(const std::filesystem::path& file);

/// Loads from bytes in memory. `format_hint` is the extension ("obj", "dae", ...);
/// `name` is used in error messages in place of a file name.
[[nodiscard]] LoadedMesh loadMeshFromMemory(std::span<const std::byte> bytes,
                                            const std::string& format_hint,
                                            const std::string& name);

}  // namespace voxprm
