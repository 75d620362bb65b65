#include "voxprm/scene/export_parts.h"

#include <cstdio>

namespace voxprm::detail {

std::vector<RobotInstance> robotInstances(const Scene& scene, const ExportOptions& options) {
  std::vector<RobotInstance> out;
  const std::vector<Pose> along = posesAlongPath(scene.path, options.robot_poses);
  for (std::size_t i = 0; i < along.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "path_%03zu", i);
    out.push_back({name, along[i], kRobotColor});
  }
  if (scene.start) out.push_back({"start", *scene.start, kStartColor});
  if (scene.goal) out.push_back({"goal", *scene.goal, kGoalColor});
  return out;
}

}  // namespace voxprm::detail
