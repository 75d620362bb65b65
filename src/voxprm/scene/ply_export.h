#pragma once
// PLY export of a scene (binary little-endian, readable by MeshLab, Blender and assimp).
#include <filesystem>
#include <string>

#include "voxprm/scene/scene.h"

namespace voxprm {

/// The PLY file of a scene, as bytes. One vertex list with colours (x y z float, red green blue
/// uchar) holds, in this order: the world mesh's vertices, each robot copy's vertices (robot
/// mesh transformed by the pose; ExportOptions::robot_poses copies along the path, then start
/// and goal), every point set's points, and two endpoints per line-set segment. Faces
/// (`list uchar int`) are the world's triangles then each robot copy's; `edge` elements
/// (vertex1 vertex2 int, red green blue uchar) are the line sets' segments. The header's
/// comments name the vertex, face and edge index range of every part. Elements with no entries
/// are left out. @pre checkScene(scene) holds (it is called). @throws InputError when the
/// vertex count does not fit a 32-bit PLY index.
[[nodiscard]] std::string plyBytes(const Scene& scene, const ExportOptions& options = {});

/// Writes plyBytes atomically. @throws InputError when the file cannot be written.
void writePly(const std::filesystem::path& file, const Scene& scene,
              const ExportOptions& options = {});

}  // namespace voxprm
