// voxprm view: writes a problem (and optionally a path) as 3D files: a self-contained HTML
// viewer, glTF binary and PLY. The same Scene exporters serve `voxprm plan --html`.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "output_paths.h"
#include "voxprm/core/error.h"
#include "voxprm/problem/problem.h"
#include "voxprm/scene/gltf_export.h"
#include "voxprm/scene/html_viewer.h"
#include "voxprm/scene/ply_export.h"
#include "voxprm/scene/scene.h"
#include "voxprm/scene/voxel_sets.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm::cli {
namespace {

struct ViewOptions {
  std::string cfg;
  std::string path;
  std::string html;
  std::string glb;
  std::string ply;
  int poses{10};
  double duration_s{10.0};
  bool medial{false};
  int resolution{96};
  int relaxation{6};
  bool border_obstacle{false};
};

std::string sizeText(const std::filesystem::path& file) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) return "?";
  if (bytes >= 10 * 1024) return std::to_string((bytes + 512) / 1024) + " KiB";
  return std::to_string(bytes) + " bytes";
}

int runView(const ViewOptions& o) {
  if (o.html.empty() && o.glb.empty() && o.ply.empty())
    throw InputError("view: nothing to write: give --html, --glb and/or --ply");
  if (o.poses < 0 || o.poses > 10000)
    throw InputError("--poses: must be in [0, 10000], got " + std::to_string(o.poses));
  if (!(o.duration_s > 0 && o.duration_s <= 1e6)) {
    std::ostringstream m;
    m << "--duration: must be in (0, 1e6] seconds, got " << o.duration_s;
    throw InputError(m.str());
  }
  if (o.resolution < 1)
    throw InputError("--resolution: must be a positive integer, got " +
                     std::to_string(o.resolution));
  if (o.relaxation < 0 || o.relaxation > 26)
    throw InputError("--relaxation: must be in 0..26, got " + std::to_string(o.relaxation));
  requireOutputFile("--html", o.html);
  requireOutputFile("--glb", o.glb);
  requireOutputFile("--ply", o.ply);
  // Fail before the (slow) mesh loading when the viewer cannot be written anyway.
  if (!o.html.empty() && !htmlViewerAvailable())
    throw InputError("voxprm was built without the web viewer (npm not found at build time)");
  const Problem problem = loadProblem(o.cfg);
  std::vector<Pose> path;
  if (!o.path.empty()) path = readPath(o.path);
  Scene scene = sceneFromProblem(problem, path);
  if (o.medial) {
    // The same box and grid as `voxprm voxelize <cfg>`: the cfg's volume.
    VoxelConfig cfg;
    cfg.cells_longest_axis = o.resolution;
    cfg.relaxation = o.relaxation;
    cfg.border_as_obstacle = o.border_obstacle;
    const VoxelMap map = buildVoxelMap(problem.world, problem.volume_cfg, cfg);
    scene.point_sets.push_back(medialPointSet(map));
    std::cout << "medial voxels: " << map.stats().medial_voxels << " of " << map.grid().dimsString()
              << " voxels (" << map.voxelSize() << " per voxel)\n";
  }
  const ExportOptions exports{.robot_poses = static_cast<std::size_t>(o.poses)};

  std::cout << "scene '" << scene.title << "': world " << scene.world.size() << " triangles, robot "
            << scene.robot.size() << " triangles, path " << scene.path.size() << " states\n";
  if (!o.html.empty()) {
    writeHtmlViewer(o.html, scene,
                    {.duration_s = o.duration_s, .ghost_poses = static_cast<std::size_t>(o.poses)});
    std::cout << "wrote " << o.html << " (HTML viewer, " << sizeText(o.html) << ")\n";
  }
  if (!o.glb.empty()) {
    writeGlb(o.glb, scene, exports);
    std::cout << "wrote " << o.glb << " (glTF binary, " << sizeText(o.glb) << ")\n";
  }
  if (!o.ply.empty()) {
    writePly(o.ply, scene, exports);
    std::cout << "wrote " << o.ply << " (PLY, " << sizeText(o.ply) << ")\n";
  }
  return kExitSolved;
}

const Registrar reg(
    "view", "Write a problem and a path as an HTML viewer, glTF binary (.glb) and/or PLY", 40,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ViewOptions>();
      sub.add_option("cfg", o->cfg, "OMPL.app problem (.cfg)")->required();
      sub.add_option("--path", o->path, "path file: one 'x y z qx qy qz qw' line per state");
      sub.add_option("--html", o->html, "write a self-contained HTML viewer (opens offline)");
      sub.add_option("--glb", o->glb, "write glTF 2.0 binary (Blender, three.js, assimp)");
      sub.add_option("--ply", o->ply, "write binary PLY (MeshLab, Blender)");
      sub.add_option("--poses", o->poses,
                     "robot copies along the path in the .glb/.ply (and hidden ghosts in the "
                     "viewer)")
          ->capture_default_str();
      sub.add_option("--duration", o->duration_s, "seconds of the viewer's animation at 1x")
          ->capture_default_str();
      sub.add_flag("--medial", o->medial,
                   "voxelize the world over the cfg's volume and add the medial voxels, coloured "
                   "by clearance");
      sub.add_option("--resolution", o->resolution, "voxels along the volume's longest axis")
          ->capture_default_str();
      sub.add_option("--relaxation", o->relaxation, "medial relaxation k in 0..26")
          ->capture_default_str();
      sub.add_flag("--border-obstacle", o->border_obstacle,
                   "with --medial: the volume's faces count as obstacles");
      sub.footer("Exit status: 0 written, 2 bad input.");
      return [o] { return runView(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
