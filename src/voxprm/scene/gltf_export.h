#pragma once
// glTF 2.0 binary (.glb) export of a scene (opens in Blender, three.js, assimp).
#include <filesystem>
#include <string>

#include "voxprm/scene/scene.h"

namespace voxprm {

/// The .glb file of a scene, as bytes: a 12-byte header, a JSON chunk and one BIN chunk holding
/// the single buffer. Meshes: "world" (indexed triangles, grey), "robot" (indexed triangles in the
/// robot frame) drawn by one node per robot copy with the pose as translation + rotation
/// (ExportOptions::robot_poses copies under a "path" node, then "start" in green and "goal" in
/// red, sharing the robot's accessors), one POINTS primitive per non-empty point set and one
/// LINES primitive per non-empty line set, each with a COLOR_0 attribute (linear RGB floats)
/// and an unlit material (KHR_materials_unlit, optional). Coordinates are written unchanged
/// (no axis conversion), as 32-bit floats; indices as 32-bit unsigned integers. Every POSITION
/// accessor carries min and max. @pre checkScene(scene) holds (it is called).
[[nodiscard]] std::string glbBytes(const Scene& scene, const ExportOptions& options = {});

/// Writes glbBytes atomically. @throws InputError when the file cannot be written.
void writeGlb(const std::filesystem::path& file, const Scene& scene,
              const ExportOptions& options = {});

/// sRGB (0..255) to linear [0, 1], the colour space of glTF's colours.
[[nodiscard]] double srgbToLinear(std::uint8_t c);

}  // namespace voxprm
