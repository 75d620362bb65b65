// voxprm voxelize: builds the voxel map of a problem's world (or of a mesh file) and reports
// grid size, occupied/free/medial counts, the largest clearance, time and memory per stage;
// writes PNG slices and, with --npy, the grids as NumPy files.
#include <cmath>
#include <filesystem>
#include <iomanip>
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
#include "voxprm/core/memory.h"
#include "voxprm/core/progress.h"
#include "voxprm/geometry/mesh_io.h"
#include "voxprm/problem/problem.h"
#include "voxprm/viz/npy.h"
#include "voxprm/viz/slice_png.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm::cli {
namespace {

struct VoxelizeOptions {
  std::string input;
  // Integers as std::int64_t (planner_options.h); checkOptions puts them in range.
  std::int64_t resolution{128};
  std::optional<double> voxel_size;
  std::string metric{"euclidean"};
  std::int64_t relaxation{2};
  bool border_obstacle{false};
  bool no_fill{false};
  bool medial_distance{false};
  std::int64_t threads{0};
  std::optional<double> max_memory_mb;
  std::string out_dir;
  std::vector<double> slice_at;
  std::vector<std::string> slices;  // "z=0.4": one slice per entry, at a world coordinate
  bool npy{false};
  bool json{false};
};

struct SliceSpec {
  SliceAxis axis;
  double position;
  std::string text;
};

// "z=0.4" -> (z, 0.4). @throws InputError naming the option and value.
std::vector<SliceSpec> parseSlices(const std::vector<std::string>& specs) {
  std::vector<SliceSpec> out;
  for (const auto& t : specs) {
    const bool ok_axis = t.size() > 2 && t[1] == '=' && (t[0] == 'x' || t[0] == 'y' || t[0] == 'z');
    double v = 0;
    std::size_t used = 0;
    bool ok_value = false;
    if (ok_axis) {
      try {
        v = std::stod(t.substr(2), &used);
        ok_value = used == t.size() - 2 && std::isfinite(v);
      } catch (const std::exception&) {
        ok_value = false;
      }
    }
    if (!ok_axis || !ok_value)
      throw InputError(
          "--slice: expected AXIS=POSITION such as z=0.4 (axis x, y or z, position in "
          "metres), got '" +
          t + "'");
    out.push_back({static_cast<SliceAxis>(t[0] - 'x'), v, t});
  }
  return out;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The world to voxelize and the box to grid.
struct Input {
  std::string kind;  // "cfg" or "mesh"
  std::string name;
  TriangleMesh world;
  Aabb box;
  bool pad{false};  // mesh files: pad the box by one voxel
};

Input readInput(const std::string& file) {
  Input in;
  const std::filesystem::path path(file);
  if (path.extension() == ".cfg") {
    Problem pb = loadProblem(path);
    in.kind = "cfg";
    in.name = pb.name;
    in.world = std::move(pb.world);
    in.box = pb.volume_cfg;
  } else {
    LoadedMesh m = loadMesh(path);
    in.kind = "mesh";
    in.name = path.stem().string();
    in.world = std::move(m.mesh);
    in.box = in.world.bounds();
    in.pad = true;
  }
  return in;
}

void checkOptions(const VoxelizeOptions& o) {
  requireInRange("--resolution", o.resolution, kVoxelizeResolutionRange);
  if (o.voxel_size && !(*o.voxel_size > 0.0 && std::isfinite(*o.voxel_size)))
    throw InputError("--voxel-size: must be a positive number of metres, got " +
                     number(*o.voxel_size));
  requireInRange("--relaxation", o.relaxation, kRelaxationRange);
  if (o.metric != "euclidean" && o.metric != "chessboard")
    throw InputError("--metric: unknown metric '" + o.metric +
                     "' (expected euclidean or chessboard)");
  // A limit past 2^64 bytes (inf too) is no limit, as a time limit past the clock's range.
  if (o.max_memory_mb && !(*o.max_memory_mb > 0.0))
    throw InputError("--max-memory-mb: must be a positive number, got " + number(*o.max_memory_mb));
  requireThreadCount("--threads", o.threads, 0);
  for (const double v : o.slice_at)
    if (!std::isfinite(v))
      throw InputError("--slice-at: must be 3 finite numbers (X Y Z in metres), got " + number(v));
  (void)parseSlices(o.slices);
  requireOutputFolder("--out-dir", o.out_dir);
}

struct Stage {
  const char* name;
  double seconds;
  std::uint64_t bytes;
};

/// What voxelize built and wrote.
struct VoxelizeReport {
  std::string input{}, kind{}, name{};  // kind "cfg" or "mesh"
  std::size_t triangles{0};
  GridGeometry grid;
  Metric metric{Metric::euclidean};
  int relaxation{0};
  bool fill_solid{true}, border_obstacle{false};
  VoxelMapStats stats{};
  std::vector<Stage> stages{};  // time and bytes allocated per stage
  std::uint64_t peak_rss_bytes{0};
  std::vector<std::filesystem::path> files{};
  [[nodiscard]] double bytesPerVoxel() const {
    return static_cast<double>(stats.buffer_bytes) / static_cast<double>(grid.voxelCount());
  }
};

/// The PNG slices (all three through a point, or the --slice ones) and the .npy grids.
std::vector<std::filesystem::path> writeFiles(const VoxelizeOptions& o, const Input& in,
                                              const VoxelMap& map, bool medial_distance) {
  const GridGeometry& g = map.grid();
  const std::filesystem::path out_dir = o.out_dir.empty()
                                            ? std::filesystem::path("voxprm-out") / in.name
                                            : std::filesystem::path(o.out_dir);
  std::optional<Vec3> at;
  if (o.slice_at.size() == 3) at = Vec3(o.slice_at[0], o.slice_at[1], o.slice_at[2]);
  if (at && o.slices.empty() && !g.linearAt(*at)) {
    const Aabb& b = g.bounds();
    std::ostringstream m;
    m << "--slice-at " << at->x() << " " << at->y() << " " << at->z()
      << ": outside the grid, which spans (" << b.min.x() << ", " << b.min.y() << ", " << b.min.z()
      << ") .. (" << b.max.x() << ", " << b.max.y() << ", " << b.max.z() << ")";
    throw InputError(m.str());
  }
  // Every slice is checked before the first is written.
  std::vector<std::pair<const SliceSpec*, int>> at_index;
  const std::vector<SliceSpec> specs = parseSlices(o.slices);
  for (const SliceSpec& spec : specs) {
    const int a = static_cast<int>(spec.axis);
    Vec3 p = g.bounds().center();
    p[a] = spec.position;
    const int index = g.voxelContaining(p)[a];
    if (index < 0 || index >= g.dims()[a]) {
      std::ostringstream m;
      m << "--slice " << spec.text << ": outside the grid, which spans " << g.bounds().min[a]
        << " .. " << g.bounds().max[a] << " along that axis";
      throw InputError(m.str());
    }
    at_index.emplace_back(&spec, index);
  }
  const OutputFolder folder("--out-dir", out_dir);
  std::vector<std::filesystem::path> files;
  writeOutput("--out-dir", [&] {
    if (specs.empty()) files = writeSlicePngs(map, out_dir, in.name, at);
    for (const auto& [spec, index] : at_index) {
      files.push_back(out_dir / (in.name + "_slice_" + spec->text + ".png"));
      writeFileAtomic(files.back(), encodePng(renderSlice(map, spec->axis, index)));
    }
    if (o.npy) {
      files.push_back(out_dir / (in.name + "_occupancy.npy"));
      writeOccupancyNpy(files.back(), map);
      files.push_back(out_dir / (in.name + "_distance.npy"));
      writeDistanceNpy(files.back(), map);
      files.push_back(out_dir / (in.name + "_medial.npy"));
      writeMedialNpy(files.back(), map);
      if (medial_distance) {
        files.push_back(out_dir / (in.name + "_medial_distance.npy"));
        writeFileAtomic(files.back(), npyBytes(map.medialDistance(), npyShape(g)));
      }
    }
  });
  return files;
}

/// Builds the voxel map and writes its images and grids.
VoxelizeReport computeVoxelize(const VoxelizeOptions& o) {
  checkOptions(o);
  const Input in = readInput(o.input);

  VoxelConfig cfg;
  cfg.metric = parseMetric(o.metric);
  cfg.relaxation = static_cast<int>(o.relaxation);
  cfg.border_as_obstacle = o.border_obstacle;
  cfg.fill_solid = !o.no_fill;
  cfg.medial_distance = o.medial_distance;
  cfg.threads = static_cast<unsigned>(o.threads);
  if (o.max_memory_mb) {
    const double bytes = *o.max_memory_mb * 1024.0 * 1024.0;
    // 2^64 as a double: a limit at or past it is no limit (converting it would overflow).
    cfg.memory_limit_bytes = bytes < 0x1p64 ? static_cast<std::uint64_t>(bytes) : UINT64_MAX;
  }
  Aabb box = in.box;
  if (o.voxel_size) {
    cfg.voxel_size_m = *o.voxel_size;
  } else if (in.pad) {
    // The voxel size comes from the mesh's own box; the padding adds a voxel on each side.
    VoxelConfig unpadded;
    unpadded.cells_longest_axis = static_cast<int>(o.resolution);
    cfg.voxel_size_m = voxelGridFor(box, unpadded).voxelSize();
  } else {
    cfg.cells_longest_axis = static_cast<int>(o.resolution);
  }
  if (in.pad && cfg.voxel_size_m > 0.0) {
    box.min.array() -= cfg.voxel_size_m;
    box.max.array() += cfg.voxel_size_m;
  }
  Progress progress(
      "voxel map",
      voxelGridFor(box, cfg).voxelCount() * static_cast<std::uint64_t>(cfg.stageCount()),
      !quiet() && !o.json);
  cfg.progress = &progress;
  const VoxelMap map = buildVoxelMap(in.world, box, cfg);
  progress.finish();
  const VoxelMapStats& st = map.stats();
  std::vector<Stage> stages = {{"voxelize", st.voxelize_s, st.flags_bytes},
                               {"fill", st.fill_s, 0},
                               {"distance", st.distance_s, st.distance_bytes + st.nearest_bytes},
                               {"medial", st.medial_s, 0}};
  if (cfg.medial_distance)
    stages.push_back({"medial_distance", st.medial_distance_s, st.medial_distance_bytes});
  std::vector<std::filesystem::path> files = writeFiles(o, in, map, cfg.medial_distance);
  return {.input = o.input,
          .kind = in.kind,
          .name = in.name,
          .triangles = in.world.size(),
          .grid = map.grid(),
          .metric = cfg.metric,
          .relaxation = cfg.relaxation,
          .fill_solid = cfg.fill_solid,
          .border_obstacle = cfg.border_as_obstacle,
          .stats = st,
          .stages = std::move(stages),
          .peak_rss_bytes = peakRssBytes(),
          .files = std::move(files)};
}

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

void printJson(const VoxelizeReport& r) {
  const GridGeometry& g = r.grid;
  const VoxelMapStats& st = r.stats;
  nlohmann::json j;
  j["input"] = r.input;
  j["kind"] = r.kind;
  j["name"] = r.name;
  j["triangles"] = r.triangles;
  j["grid"] = {{"dims", {g.dims().x(), g.dims().y(), g.dims().z()}},
               {"voxels", g.voxelCount()},
               {"voxel_size_m", g.voxelSize()},
               {"min", vec(g.bounds().min)},
               {"max", vec(g.bounds().max)}};
  j["metric"] = std::string(metricName(r.metric));
  j["relaxation"] = r.relaxation;
  j["fill_solid"] = r.fill_solid;
  j["border_obstacle"] = r.border_obstacle;
  j["surface_voxels"] = st.surface_voxels;
  j["filled_voxels"] = st.filled_voxels;
  j["border_voxels"] = st.border_voxels;
  j["occupied_voxels"] = st.occupied_voxels;
  j["free_voxels"] = st.free_voxels;
  j["medial_voxels"] = st.medial_voxels;
  j["max_clearance_m"] = std::isfinite(st.max_clearance_m) ? nlohmann::json(st.max_clearance_m)
                                                           : nlohmann::json(nullptr);
  nlohmann::json js = nlohmann::json::array();
  for (const Stage& s : r.stages)
    js.push_back({{"name", s.name}, {"seconds", s.seconds}, {"bytes", s.bytes}});
  j["stages"] = js;
  j["total_seconds"] = st.total_s;
  j["buffer_bytes"] = st.buffer_bytes;
  j["bytes_per_voxel"] = r.bytesPerVoxel();
  j["peak_rss_bytes"] = r.peak_rss_bytes;
  nlohmann::json jf = nlohmann::json::array();
  for (const auto& f : r.files) jf.push_back(f.string());
  j["files"] = jf;
  std::cout << j.dump() << "\n";
}

void printText(const VoxelizeReport& r) {
  const GridGeometry& g = r.grid;
  const VoxelMapStats& st = r.stats;
  const bool finite = std::isfinite(st.max_clearance_m);
  std::cout << "input:     " << r.input << " (" << r.kind << " '" << r.name << "', " << r.triangles
            << " triangles)\n"
            << "grid:      " << g.dimsString() << " = " << g.voxelCount() << " voxels of "
            << g.voxelSize() << " m over [" << g.bounds().min.transpose() << "] .. ["
            << g.bounds().max.transpose() << "]\n"
            << "occupied:  " << st.occupied_voxels << " (surface " << st.surface_voxels
            << ", filled " << st.filled_voxels << ", border " << st.border_voxels << ")\n"
            << "free:      " << st.free_voxels << "\n"
            << "medial:    " << st.medial_voxels << " (relaxation " << r.relaxation << ", "
            << metricName(r.metric) << " distance)\n"
            << "clearance: max "
            << (finite ? number(st.max_clearance_m) + " m" : "inf (no obstacle)") << "\n";
  std::cout << "stages:   ";
  for (const Stage& s : r.stages)
    std::cout << " " << s.name << " " << std::fixed << std::setprecision(3) << s.seconds << " s"
              << (s.bytes ? " (+" + formatBytes(s.bytes) + ")" : "") << ";";
  std::cout << std::defaultfloat << " total " << std::setprecision(3) << st.total_s << " s\n"
            << std::setprecision(6) << "memory:    " << formatBytes(st.buffer_bytes) << " ("
            << std::setprecision(3) << r.bytesPerVoxel() << " B per voxel), peak RSS "
            << formatBytes(r.peak_rss_bytes) << "\n";
  for (std::size_t i = 0; i < r.files.size(); ++i)
    std::cout << (i == 0 ? "wrote:     " : "           ") << r.files[i].string() << "\n";
}

int runVoxelize(const VoxelizeOptions& o) {
  printReport(computeVoxelize(o), o.json);
  return kExitSolved;
}

const Registrar reg(
    "voxelize",
    "Voxelize a problem's world or a mesh: occupancy, distance field, medial voxels, images", 10,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<VoxelizeOptions>();
      sub.add_option("input", o->input,
                     "OMPL.app problem (.cfg: grid over its volume) or a mesh file (grid over its "
                     "bounding box padded by one voxel on each side)")
          ->required();
      auto* res = sub.add_option("--resolution", o->resolution,
                                 "voxels along the longest axis of the box (a mesh file's box "
                                 "before padding, so its grid has 2 more; 1..4096)")
                      ->capture_default_str();
      auto* vs = sub.add_option("--voxel-size", o->voxel_size, "voxel edge in metres");
      res->excludes(vs);
      sub.add_option("--metric", o->metric, "euclidean or chessboard (26-neighbour steps)")
          ->capture_default_str();
      sub.add_option("--relaxation", o->relaxation,
                     "medial voxel: at most K of its 26 neighbours at least as far (0..26)")
          ->capture_default_str();
      sub.add_flag("--border-obstacle", o->border_obstacle, "the grid's faces are obstacles");
      sub.add_flag("--no-fill", o->no_fill, "do not fill the inside of closed meshes");
      sub.add_flag("--medial-distance", o->medial_distance,
                   "also compute the distance from the medial voxels");
      sub.add_option("--threads", o->threads,
                     "worker threads (0 = all cores; 0.." + std::to_string(maxThreads()) + ": " +
                         std::to_string(kThreadsPerHardwareThread) + " x the hardware threads)")
          ->capture_default_str();
      sub.add_option("--max-memory-mb", o->max_memory_mb,
                     "refuse grids whose buffers need more (MiB; default 8192; a limit past "
                     "2^64 bytes, such as inf, is none)");
      sub.add_option("--out-dir", o->out_dir, "where to write files (default voxprm-out/<name>)");
      sub.add_option("--slice-at", o->slice_at,
                     "world point X Y Z the slices pass through (default: the grid's middle)")
          ->expected(3);
      sub.add_option("--slice", o->slices,
                     "write only these slices: AXIS=POSITION in world metres, e.g. z=-300 "
                     "(repeatable)");
      sub.add_flag(
          "--npy", o->npy,
          "also write <name>_{occupancy,distance,medial}.npy (and _medial_distance.npy), shape "
          "(nz, ny, nx): arr[k, j, i] is voxel (i, j, k)");
      sub.add_flag("--json", o->json, "print one JSON object and nothing else on stdout");
      sub.footer("Exit status: 0 done, 2 bad input.");
      return [o] { return runVoxelize(*o); };
    });

}  // namespace
}  // namespace voxprm::cli
