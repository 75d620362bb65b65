#pragma once
// Internal to the scene layer: the pieces every exporter draws, in one order, so that the PLY,
// the glTF file and the HTML viewer show the same objects.
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "voxprm/scene/scene.h"

namespace voxprm::detail {

static_assert(std::endian::native == std::endian::little,
              "the binary exporters write the host's bytes as little-endian");

/// One placed copy of the robot mesh.
struct RobotInstance {
  std::string name;  ///< "path_000", "start", "goal"
  Pose pose;
  Rgb8 color;
};

/// Path copies (options.robot_poses along the path), then start, then goal.
std::vector<RobotInstance> robotInstances(const Scene& scene, const ExportOptions& options);

/// Appends the raw bytes of a trivially copyable value.
template <class T>
void appendRaw(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace voxprm::detail
