// voxprm view: writes a problem (and optionally a path) as 3D files: a self-contained HTML
// viewer, glTF binary and PLY. The same Scene exporters serve `voxprm plan --html`.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "output_paths.h"
#include "voxprm/core/checks.h"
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
  // Integers as std::int64_t (planner_options.h); checkOptions puts them in range.
  std::int64_t poses{10};
  double duration_s{10.0};
  bool medial{false};
  std::int64_t resolution{96};
  std::int64_t relaxation{6};
  bool border_obstacle{false};
  bool json{false};
};

/// What view wrote.
struct ViewReport {
  std::string title{};
  std::size_t world_triangles{0}, robot_triangles{0}, path_states{0};
  struct Medial {
    std::size_t voxels{0};
    std::string dims{};  // "nx x ny x nz"
    double voxel_size_m{0.0};
  };
  std::optional<Medial> medial{};  // with --medial
  struct File {
    std::string path{};
    const char* format{""};  // "HTML viewer", "glTF binary", "PLY"
    std::optional<std::uintmax_t> bytes{};
  };
  std::vector<File> files{};
};

void checkOptions(const ViewOptions& o) {
  if (o.html.empty() && o.glb.empty() && o.ply.empty())
    throw InputError("view: nothing to write: give --html, --glb and/or --ply");
  requireInRange("--poses", o.poses, {0, 10000});
  if (!(o.duration_s > 0 && o.duration_s <= 1e6)) {
    std::ostringstream m;
    m << "--duration: must be in (0, 1e6] seconds, got " << o.duration_s;
    throw InputError(m.str());
  }
  requireInRange("--resolution", o.resolution, kResolutionRange);
  requireInRange("--relaxation", o.relaxation, kRelaxationRange);
  requireOutputFile("--html", o.html);
  requireOutputFile("--glb", o.glb);
  requireOutputFile("--ply", o.ply);
  // Fail before the (slow) mesh loading when the viewer cannot be written anyway.
  if (!o.html.empty() && !htmlViewerAvailable())
    throw InputError("voxprm was built without the web viewer (npm not found at build time)");
}

/// Builds the scene and writes the files `o` asks for.
ViewReport computeView(const ViewOptions& o) {
  checkOptions(o);
  const Problem problem = loadProblem(o.cfg);
  std::vector<Pose> path;
  if (!o.path.empty()) path = readPath(o.path);
  Scene scene = sceneFromProblem(problem, path);
  ViewReport r;
  if (o.medial) {
    // The same box and grid as `voxprm voxelize <cfg>`: the cfg's volume.
    VoxelConfig cfg;
    cfg.cells_longest_axis = static_cast<int>(o.resolution);
    cfg.relaxation = static_cast<int>(o.relaxation);
    cfg.border_as_obstacle = o.border_obstacle;
    const VoxelMap map = buildVoxelMap(problem.world, problem.volume_cfg, cfg);
    scene.point_sets.push_back(medialPointSet(map));
    r.medial = ViewReport::Medial{.voxels = map.stats().medial_voxels,
                                  .dims = map.grid().dimsString(),
                                  .voxel_size_m = map.voxelSize()};
  }
  r.title = scene.title;
  r.world_triangles = scene.world.size();
  r.robot_triangles = scene.robot.size();
  r.path_states = scene.path.size();
  auto written = [&](const std::string& file, const char* format) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
    r.files.push_back({.path = file,
                       .format = format,
                       .bytes = ec ? std::nullopt : std::optional<std::uintmax_t>(bytes)});
  };
  const ExportOptions exports{.robot_poses = static_cast<std::size_t>(o.poses)};
  if (!o.html.empty()) {
    writeOutput("--html", [&] {
      writeHtmlViewer(
          o.html, scene,
          {.duration_s = o.duration_s, .ghost_poses = static_cast<std::size_t>(o.poses)});
    });
    written(o.html, "HTML viewer");
  }
  if (!o.glb.empty()) {
    writeOutput("--glb", [&] { writeGlb(o.glb, scene, exports); });
    written(o.glb, "glTF binary");
  }
  if (!o.ply.empty()) {
    writeOutput("--ply", [&] { writePly(o.ply, scene, exports); });
    written(o.ply, "PLY");
  }
  return r;
}

void printJson(const ViewReport& r) {
  nlohmann::json j;
  j["scene"] = r.title;
  j["world_triangles"] = r.world_triangles;
  j["robot_triangles"] = r.robot_triangles;
  j["path_states"] = r.path_states;
  if (r.medial)
    j["medial"] = {{"medial_voxels", r.medial->voxels},
                   {"dims", r.medial->dims},
                   {"voxel_size_m", r.medial->voxel_size_m}};
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : r.files)
    files.push_back({{"path", f.path},
                     {"format", f.format},
                     {"bytes", f.bytes ? nlohmann::json(*f.bytes) : nlohmann::json(nullptr)}});
  j["files"] = files;
  std::cout << j.dump() << "\n";
}

std::string sizeText(const std::optional<std::uintmax_t>& bytes) {
  if (!bytes) return "?";
  if (*bytes >= 10 * 1024) return std::to_string((*bytes + 512) / 1024) + " KiB";
  return std::to_string(*bytes) + " bytes";
}

void printText(const ViewReport& r) {
  if (r.medial)
    std::cout << "medial voxels: " << r.medial->voxels << " of " << r.medial->dims << " voxels ("
              << r.medial->voxel_size_m << " per voxel)\n";
  std::cout << "scene '" << r.title << "': world " << r.world_triangles << " triangles, robot "
            << r.robot_triangles << " triangles, path " << r.path_states << " states\n";
  for (const auto& f : r.files)
    std::cout << "wrote " << f.path << " (" << f.format << ", " << sizeText(f.bytes) << ")\n";
}

int runView(const ViewOptions& o) {
  printReport(computeView(o), o.json);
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
                     "viewer; 0..10000)")
          ->capture_default_str();
      sub.add_option("--duration", o->duration_s,
                     "seconds of the viewer's animation at 1x (0 < seconds <= 1e6)")
          ->capture_default_str();
      sub.add_flag("--medial", o->medial,
                   "voxelize the world over the cfg's volume and add the medial voxels, coloured "
                   "by clearance");
      sub.add_option("--resolution", o->resolution,
                     "voxels along the volume's longest axis (2..2048)")
          ->capture_default_str();
      sub.add_option("--relaxation", o->relaxation, "medial relaxation k in 0..26")
          ->capture_default_str();
      sub.add_flag("--border-obstacle", o->border_obstacle,
                   "with --medial: the volume's faces count as obstacles");
      sub.add_flag("--json", o->json, "print one JSON object");
      sub.footer("Exit status: 0 written, 2 bad input.");
      return [o] { return runView(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
