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
#include "voxprm/core/file_io.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/problem/problem.h"
#include "voxprm/scene/gltf_export.h"
#include "voxprm/scene/html_viewer.h"
#include "voxprm/scene/ply_export.h"
#include "voxprm/scene/scene.h"
#include "voxprm/scene/voxel_sets.h"
#include "voxprm/sensor/point_cloud.h"
#include "voxprm/sensor/trajectory.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm::cli {
namespace {

struct ViewOptions {
  std::string input;    // a .cfg, or a folder `voxprm map` wrote
  std::string problem;  // with a map folder: the world to draw
  std::string scans;    // with a map folder: the scans' folder, if it moved
  bool no_scans{false};
  std::int64_t max_points{200000};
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
  struct Map {
    std::string folder{};
    std::size_t occupied{0}, medial{0}, poses{0}, scans_shown{0}, scans{0}, scan_points{0};
    std::size_t scan_stride{1};
  };
  std::optional<Map> map{};  // a map folder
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
  requireInRange("--max-points", o.max_points, {1, 100000000});
  requireOutputFile("--html", o.html);
  requireOutputFile("--glb", o.glb);
  requireOutputFile("--ply", o.ply);
  // Fail before the (slow) mesh loading when the viewer cannot be written anyway.
  if (!o.html.empty() && !htmlViewerAvailable())
    throw InputError("voxprm was built without the web viewer (npm not found at build time)");
}

/// The map folder's map.json, its keys checked. @throws InputError "<file>: key '<k>': ..."
nlohmann::json readMapJson(const std::filesystem::path& file) {
  std::string text;
  try {
    text = readFile(file, "map file");
  } catch (const InputError&) {
    throw InputError("view: '" + file.parent_path().string() +
                     "' is neither a .cfg file nor a map folder (no map.json)");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not JSON: " + e.what());
  }
  auto bad = [&](const std::string& key, const std::string& want) -> InputError {
    const auto* at = &j;
    std::string shown = "missing";
    for (std::size_t from = 0;;) {
      const std::size_t dot = key.find('.', from);
      const std::string part = key.substr(from, dot - from);
      if (!at->is_object() || !at->contains(part)) break;
      at = &(*at)[part];
      if (dot == std::string::npos) {
        shown = at->dump();
        break;
      }
      from = dot + 1;
    }
    return InputError(file.string() + ": key '" + key + "': expected " + want + ", got " + shown);
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != "voxprm-map")
    throw bad("format", "\"voxprm-map\"");
  if (!j.contains("version") || j["version"] != 1) throw bad("version", "1");
  if (!j.contains("scans_dir") || !j["scans_dir"].is_string()) throw bad("scans_dir", "a string");
  if (!j.contains("voxel_size") || !j["voxel_size"].is_number() ||
      !(j["voxel_size"].get<double>() > 0))
    throw bad("voxel_size", "a positive number");
  for (const char* corner : {"min", "max"}) {
    const std::string key = std::string("window.") + corner;
    if (!j.contains("window") || !j["window"].is_object() || !j["window"].contains(corner))
      throw bad(key, "3 numbers");
    const auto& v = j["window"][corner];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
      throw bad(key, "3 numbers");
  }
  return j;
}

Vec3 vec3(const nlohmann::json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

/// The scene of a folder `voxprm map` wrote: its occupied and medial voxels, the window, the
/// sensor's trajectory and the scans in the world frame (with --problem, the world too).
Scene sceneFromMapFolder(const ViewOptions& o, ViewReport& r) {
  const std::filesystem::path dir(o.input);
  const nlohmann::json meta = readMapJson(dir / "map.json");
  const double h = meta["voxel_size"];
  Scene scene;
  if (!o.problem.empty()) {
    const Problem problem = loadProblem(o.problem);
    scene.world = problem.world;
    scene.title = problem.name + " map";
  } else {
    scene.title = "map " + dir.filename().string();
  }
  ViewReport::Map m;
  m.folder = dir.string();

  const PointCloud occupied = readPointCloud(dir / "occupied.ply");
  PointSet occ{.name = "occupied voxels"};
  for (const Vec3f& p : occupied.points) occ.positions.push_back(p.cast<double>());
  occ.color = {150, 150, 160};
  occ.point_size_px = 4.0;
  m.occupied = occ.positions.size();
  scene.point_sets.push_back(std::move(occ));

  const PointCloud medial = readPointCloud(dir / "medial.ply");
  PointSet med{.name = "medial voxels", .scalar_name = "clearance"};
  for (std::size_t i = 0; i < medial.points.size(); ++i) {
    med.positions.push_back(medial.points[i].cast<double>());
    med.scalars.push_back(i < medial.intensity.size() ? medial.intensity[i] : 0.0);
  }
  if (med.scalars.size() != med.positions.size()) med.scalars.clear();
  m.medial = med.positions.size();
  scene.point_sets.push_back(std::move(med));

  // The window's 12 edges.
  const Vec3 lo = vec3(meta["window"]["min"]), hi = vec3(meta["window"]["max"]);
  LineSet window{.name = "window", .color = {230, 200, 60}};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 4; ++c) {
      Vec3 p = lo, q;
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      if (c & 1) p[b] = hi[b];
      if (c & 2) p[d] = hi[d];
      q = p;
      q[a] = hi[a];
      window.segments.push_back({p, q});
    }
  scene.line_sets.push_back(std::move(window));

  const std::vector<StampedPose> poses = readTrajectory(dir / "trajectory.txt");
  m.poses = poses.size();
  LineSet track{.name = "trajectory", .color = {240, 140, 30}};
  for (std::size_t i = 0; i + 1 < poses.size(); ++i)
    track.segments.push_back({poses[i].pose.p, poses[i + 1].pose.p});
  scene.line_sets.push_back(std::move(track));
  for (const StampedPose& p : poses) scene.path.push_back(p.pose);
  // The sensor, drawn as a cube of two voxels moving along the trajectory.
  scene.robot = makeBox(Vec3::Constant(-h), Vec3::Constant(h));

  if (!o.no_scans) {
    // timings.json names each scan's file (in the scans folder) in the order of the poses.
    const std::filesystem::path timings_file = dir / "timings.json";
    nlohmann::json timings;
    try {
      timings = nlohmann::json::parse(readFile(timings_file, "timings file"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(timings_file.string() + ": not JSON: " + e.what());
    }
    if (!timings.is_object() || !timings.contains("scans") || !timings["scans"].is_array() ||
        timings["scans"].size() != poses.size())
      throw InputError(timings_file.string() + ": key 'scans': expected " +
                       std::to_string(poses.size()) + " records, one per pose of trajectory.txt");
    const std::filesystem::path scans_dir =
        o.scans.empty() ? std::filesystem::path(meta["scans_dir"].get<std::string>())
                        : std::filesystem::path(o.scans);
    std::size_t total = 0;
    for (const auto& rec : timings["scans"])
      if (rec.contains("points") && rec["points"].is_number_unsigned())
        total += rec["points"].get<std::size_t>();
    m.scans = poses.size();
    m.scan_points = total;
    // Whole scans, evenly spaced, so that at most max_points points are drawn.
    const std::size_t budget = static_cast<std::size_t>(o.max_points);
    m.scan_stride = std::max<std::size_t>(1, (total + budget - 1) / budget);
    PointSet pts{.name = m.scan_stride > 1 ? "scans (1 in " + std::to_string(m.scan_stride) + ")"
                                           : std::string("scans"),
                 .scalar_name = "time (s)",
                 .point_size_px = 2.0};
    for (std::size_t i = 0; i < poses.size(); i += m.scan_stride) {
      const auto& rec = timings["scans"][i];
      if (!rec.contains("file") || !rec["file"].is_string())
        throw InputError(timings_file.string() + ": key 'scans[" + std::to_string(i) +
                         "].file': expected a file name");
      const std::filesystem::path file = scans_dir / rec["file"].get<std::string>();
      if (!std::filesystem::exists(file))
        throw InputError("view: scan '" + file.string() + "' of map folder '" + dir.string() +
                         "' is missing (give the scans' folder with --scans, or --no-scans)");
      const PointCloud cloud = readPointCloud(file);
      for (const Vec3f& p : cloud.points) {
        if (pts.positions.size() >= budget) break;
        pts.positions.push_back(poses[i].pose.apply(p.cast<double>()));
        pts.scalars.push_back(poses[i].time);
      }
      ++m.scans_shown;
    }
    scene.point_sets.push_back(std::move(pts));
  }
  r.map = m;
  return scene;
}

/// Builds the scene and writes the files `o` asks for.
ViewReport computeView(const ViewOptions& o) {
  checkOptions(o);
  ViewReport r;
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(o.input, ec);
  if (!folder) {
    for (const auto& [option, given] :
         {std::pair<const char*, bool>{"--problem", !o.problem.empty()},
          {"--scans", !o.scans.empty()},
          {"--no-scans", o.no_scans}})
      if (given)
        throw InputError(std::string(option) + ": only with a map folder, and '" + o.input +
                         "' is not a folder");
  } else if (o.medial || !o.path.empty()) {
    throw InputError(std::string(o.medial ? "--medial" : "--path") +
                     ": only with a .cfg; a map folder has its medial voxels and trajectory");
  }
  Scene scene;
  std::optional<Problem> problem;
  if (folder) {
    scene = sceneFromMapFolder(o, r);
  } else {
    problem = loadProblem(o.input);
    std::vector<Pose> path;
    if (!o.path.empty()) path = readPath(o.path);
    scene = sceneFromProblem(*problem, path);
  }
  if (o.medial) {
    // The same box and grid as `voxprm voxelize <cfg>`: the cfg's volume.
    VoxelConfig cfg;
    cfg.cells_longest_axis = static_cast<int>(o.resolution);
    cfg.relaxation = static_cast<int>(o.relaxation);
    cfg.border_as_obstacle = o.border_obstacle;
    const VoxelMap map = buildVoxelMap(problem->world, problem->volume_cfg, cfg);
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
  if (r.map)
    j["map"] = {{"folder", r.map->folder},
                {"occupied_voxels", r.map->occupied},
                {"medial_voxels", r.map->medial},
                {"poses", r.map->poses},
                {"scans", r.map->scans},
                {"scans_shown", r.map->scans_shown},
                {"scan_points", r.map->scan_points},
                {"scan_stride", r.map->scan_stride}};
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
  if (r.map)
    std::cout << "map " << r.map->folder << ": " << r.map->occupied << " occupied and "
              << r.map->medial << " medial voxels, " << r.map->poses << " poses, "
              << r.map->scans_shown << " of " << r.map->scans << " scans shown\n";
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
      sub.add_option("input", o->input,
                     "OMPL.app problem (.cfg), or a folder `voxprm map` wrote (its occupied and "
                     "medial voxels, window, trajectory and scans)")
          ->required();
      sub.add_option("--problem", o->problem, "with a map folder: also draw this cfg's world");
      sub.add_option("--scans", o->scans,
                     "with a map folder: the scans' folder, when it is not where map.json says");
      sub.add_flag("--no-scans", o->no_scans, "with a map folder: do not draw the scans");
      sub.add_option("--max-points", o->max_points,
                     "with a map folder: draw at most this many scan points (whole scans, evenly "
                     "spaced; 1..1e8)")
          ->capture_default_str();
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
