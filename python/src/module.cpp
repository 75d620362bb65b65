// voxprm's Python module (_voxprm, imported through the voxprm package): problems, voxel maps
// whose grids are NumPy views of the C++ buffers, planning with any sampler and planner, path
// validation and multi-query roadmaps (build, save, load, query). Bad input raises
// voxprm.InputError, a ValueError with the library's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "voxprm/collision/path_check.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/planning_setup.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"
#include "voxprm/sampling/sampler_registry.h"
#include "voxprm/voxel/voxel_map.h"

namespace py = pybind11;

namespace voxprm::python {
namespace {

using PoseArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array_t<double> vec3Array(const Vec3& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

/// [x y z qx qy qz qw], the order of OMPL.app's path files.
void writePose(const Pose& x, double* out) {
  const double v[7] = {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()};
  std::copy(v, v + 7, out);
}

py::array_t<double> poseArray(const Pose& x) {
  py::array_t<double> a(7);
  writePose(x, a.mutable_data());
  return a;
}

py::array_t<double> pathArray(const std::vector<Pose>& path) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), py::ssize_t{7}});
  for (std::size_t i = 0; i < path.size(); ++i) writePose(path[i], a.mutable_data() + 7 * i);
  return a;
}

/// A pose from 7 finite numbers; the quaternion must have norm 1 within 1e-3 (as path files).
Pose poseFrom(const double* v, const std::string& what) {
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(v[i])) throw InputError(what + ": bad number " + number(v[i]));
  Quat q(v[6], v[3], v[4], v[5]);
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-3)
    throw InputError(what + ": quaternion norm " + number(n) + " is not 1");
  q.coeffs() /= n;
  return Pose{Vec3(v[0], v[1], v[2]), q};
}

Pose poseArg(const PoseArray& a, const std::string& what) {
  if (a.ndim() != 1 || a.shape(0) != 7)
    throw InputError(what + ": expected 7 numbers [x y z qx qy qz qw], got shape " + shapeText(a));
  return poseFrom(a.data(), what);
}

std::vector<Pose> pathArg(const PoseArray& a) {
  if (a.ndim() != 2 || a.shape(1) != 7)
    throw InputError("path: expected an (N, 7) array of [x y z qx qy qz qw] rows, got shape " +
                     shapeText(a));
  std::vector<Pose> path;
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    path.push_back(poseFrom(a.data() + 7 * i, "path row " + std::to_string(i)));
  return path;
}

py::tuple meshArrays(const TriangleMesh& mesh) {
  py::array_t<double> v({static_cast<py::ssize_t>(mesh.vertices.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) v.mutable_data()[3 * i + c] = mesh.vertices[i][c];
  py::array_t<std::uint32_t> t({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) t.mutable_data()[3 * i + c] = mesh.triangles[i][c];
  return py::make_tuple(v, t);
}

py::tuple boxTuple(const Aabb& b) { return py::make_tuple(vec3Array(b.min), vec3Array(b.max)); }

// ---- Voxel maps ----------------------------------------------------------------------------

/// A VoxelMap held by Python. Its flags, distance and medial-distance buffers are exposed as
/// read-only NumPy views (no copy; the array's base is this object, which keeps the map alive).
/// Occupancy and medial are bits of the one flag byte per voxel, which NumPy cannot view as
/// booleans: each is unpacked once, on first access, into a byte mask this object owns.
class PyVoxelMap {
 public:
  explicit PyVoxelMap(std::shared_ptr<const VoxelMap> map) : map_(std::move(map)) {}
  [[nodiscard]] const VoxelMap& map() const { return *map_; }

  [[nodiscard]] const std::vector<std::uint8_t>& mask(std::uint8_t bit) {
    std::optional<std::vector<std::uint8_t>>& m = bit == kVoxelOccupied ? occupancy_ : medial_;
    if (!m) {
      const std::span<const std::uint8_t> flags = map_->flags();
      m.emplace(flags.size());
      for (std::size_t i = 0; i < flags.size(); ++i) (*m)[i] = (flags[i] & bit) ? 1 : 0;
    }
    return *m;
  }

 private:
  std::shared_ptr<const VoxelMap> map_;
  std::optional<std::vector<std::uint8_t>> occupancy_, medial_;
};

/// A read-only (nz, ny, nx) C-order view of one value per voxel, owned by `owner`.
py::object gridView(const py::dtype& dtype, const void* data, std::size_t size,
                    const GridGeometry& g, py::handle owner) {
  if (size == 0) return py::none();
  VOXPRM_DEMAND(size == g.voxelCount(), "voxel buffer size differs from the grid's");
  const Vec3i& d = g.dims();
  py::array a(dtype, std::vector<py::ssize_t>{d.z(), d.y(), d.x()}, {}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::dict voxelStats(const VoxelMapStats& s) {
  py::dict d;
  d["surface_voxels"] = s.surface_voxels;
  d["filled_voxels"] = s.filled_voxels;
  d["border_voxels"] = s.border_voxels;
  d["occupied_voxels"] = s.occupied_voxels;
  d["free_voxels"] = s.free_voxels;
  d["medial_voxels"] = s.medial_voxels;
  d["max_clearance"] = s.max_clearance_m;
  d["voxelize_s"] = s.voxelize_s;
  d["fill_s"] = s.fill_s;
  d["distance_s"] = s.distance_s;
  d["medial_s"] = s.medial_s;
  d["medial_distance_s"] = s.medial_distance_s;
  d["total_s"] = s.total_s;
  d["buffer_bytes"] = s.buffer_bytes;
  return d;
}

PyVoxelMap voxelize(const Problem& pb, int resolution, std::optional<double> voxel_size,
                    int relaxation, bool medial_distance, unsigned threads) {
  if (resolution < 1)
    throw InputError("resolution: must be a positive integer, got " + std::to_string(resolution));
  if (voxel_size && !(*voxel_size > 0.0 && std::isfinite(*voxel_size)))
    throw InputError("voxel_size: must be a positive number of metres, got " + number(*voxel_size));
  if (relaxation < 0 || relaxation > 26)
    throw InputError("relaxation: must be in 0..26, got " + std::to_string(relaxation));
  if (threads == 0) throw InputError("threads: must be at least 1, got 0");
  VoxelConfig cfg;
  cfg.cells_longest_axis = resolution;
  cfg.voxel_size_m = voxel_size.value_or(0.0);
  cfg.relaxation = relaxation;
  cfg.medial_distance = medial_distance;
  cfg.threads = threads;
  // As the voxel samplers build theirs: over the state space's bounds, start and goal free.
  cfg.free_seeds_world = {pb.start.p, pb.goal.p};
  py::gil_scoped_release release;
  return PyVoxelMap(std::make_shared<const VoxelMap>(buildVoxelMap(pb.world, pb.bounds, cfg)));
}

// ---- Planning ------------------------------------------------------------------------------

struct PyPlanResult {
  std::string status;
  std::string message;
  py::array_t<double> path;
  py::dict stats;
  py::object voxel_map;  ///< the voxel sampler's map (None for other samplers)
  std::string planner, sampler;
  std::uint64_t seed{0};
  [[nodiscard]] bool solved() const { return status == toString(PlanStatus::kSolved); }
};

PyPlanResult plan(const Problem& pb, const std::string& sampler, const std::string& planner,
                  std::uint64_t seed, unsigned threads, std::optional<double> time_limit_s,
                  int resolution, int relaxation) {
  // Cheap checks first, so that bad arguments fail before the voxel map is built.
  if (time_limit_s && !(*time_limit_s > 0.0 && std::isfinite(*time_limit_s)))
    throw InputError("time_limit: must be a positive number of seconds, got " +
                     number(*time_limit_s));
  requireKnown("planner", planner, plannerNames());
  requireKnown("sampler", sampler.substr(0, sampler.find(':')), samplerNames());
  const double limit_s = time_limit_s.value_or(defaultTimeLimitSeconds(pb));

  PlanResult r;
  std::shared_ptr<const VoxelMap> map;
  std::size_t medial_voxels = 0;
  std::uint64_t checks = 0, fcl = 0, motions = 0, certified_states = 0, certified_motions = 0,
                triangle_checks = 0, skipped_states = 0;
  double time_s = 0.0, preprocess_s = 0.0;
  {
    py::gil_scoped_release release;
    const Stopwatch wall;
    PlanningSetup setup(pb, {.sampler = sampler,
                             .threads = threads,
                             .resolution = resolution,
                             .relaxation = relaxation});
    PlannerConfig config;
    config.threads = threads;
    config.seed = seed;
    auto p = makePlanner(planner, setup.planningContext(), config);
    r = p->solve(Deadline(limit_s - wall.seconds()));
    time_s = wall.seconds();
    preprocess_s = setup.preprocessSeconds();
    const CollisionChecker& c = setup.checker();
    checks = c.stateChecks();
    fcl = c.fclCalls();
    motions = c.motionChecks();
    certified_states = c.certifiedStates();
    certified_motions = c.certifiedMotions();
    triangle_checks = c.triangleChecks();
    skipped_states = c.skippedStates();
    medial_voxels = setup.sampler().medial_voxels;
    map = setup.sampler().voxel_map;
  }
  PyPlanResult out;
  out.status = std::string(toString(r.status));
  out.message = r.message;
  out.path = pathArray(r.path);
  out.planner = planner;
  out.sampler = sampler;
  out.seed = seed;
  out.voxel_map = map ? py::cast(PyVoxelMap(map)) : py::none();
  const PlanStats& s = r.stats;
  py::dict& d = out.stats;
  d["time_limit_s"] = limit_s;
  d["time_s"] = time_s;
  d["preprocess_s"] = preprocess_s;
  d["collision_checks"] = checks;
  d["fcl_calls"] = fcl;
  d["motion_checks"] = motions;
  d["certified_states"] = certified_states;
  d["certified_motions"] = certified_motions;
  d["triangle_checks"] = triangle_checks;
  d["skipped_states"] = skipped_states;
  d["medial_voxels"] = medial_voxels;
  d["roadmap_vertices"] = s.roadmap_vertices;
  d["roadmap_edges"] = s.roadmap_edges;
  d["samples"] = s.samples_drawn;
  d["batches"] = s.batches;
  d["expansions"] = s.expansions;
  d["sampling_s"] = s.sampling_s;
  d["connect_s"] = s.connect_s;
  d["query_s"] = s.query_s;
  d["queries"] = s.queries;
  d["rejected_paths"] = s.rejected_paths;
  d["path_length"] = s.path_length;
  d["path_states"] = s.path_states;
  return out;
}

// ---- Validation ----------------------------------------------------------------------------

struct PyPathCheck {
  bool valid{true};
  std::size_t states{0}, invalid_states{0}, motions{0}, invalid_motions{0};
  py::object first_collision;
  double start_distance{0.0}, goal_distance{0.0};
};

PyPathCheck validate(const Problem& pb, const PoseArray& path_array, double resolution_scale) {
  if (!(resolution_scale > 0 && resolution_scale <= 1e6))
    throw InputError("resolution_scale: must be in (0, 1e6], got " + number(resolution_scale));
  const std::vector<Pose> path = pathArg(path_array);
  PathCheck r;
  double start_gap = 0.0, goal_gap = 0.0;
  {
    py::gil_scoped_release release;
    const Se3Space space(pb.bounds);
    const CollisionChecker checker(pb.robot, pb.world, space);
    r = checkPath(checker, path, resolution_scale);
    if (!path.empty()) {
      start_gap = space.distance(path.front(), pb.start);
      goal_gap = space.distance(path.back(), pb.goal);
    }
  }
  PyPathCheck out;
  out.valid = r.valid();
  out.states = r.states;
  out.invalid_states = r.invalid_states;
  out.motions = r.motions;
  out.invalid_motions = r.invalid_motions;
  out.start_distance = start_gap;
  out.goal_distance = goal_gap;
  if (r.first) {
    py::dict f;
    f["segment"] = r.first->segment;
    f["t"] = r.first->t;
    f["state"] = r.first->state ? py::cast(*r.first->state) : py::none();
    f["reason"] = describe(r.first->reason);  // "out of bounds" or "in contact"
    f["pose"] = poseArray(r.first->pose);
    out.first_collision = f;
  } else {
    out.first_collision = py::none();
  }
  return out;
}

// ---- Roadmaps ------------------------------------------------------------------------------

/// Deadline for "no time limit" (Deadline needs a finite number): about 115 days.
constexpr double kNoTimeLimitS = 1e7;

void requireTimeLimit(const std::optional<double>& t) {
  if (t && !(*t > 0.0 && *t <= kNoTimeLimitS))
    throw InputError("time_limit: must be a positive number of seconds, got " + number(*t));
}

py::dict planStats(const PlanStats& s) {
  py::dict d;
  d["state_checks"] = s.checks.state_checks;
  d["fcl_calls"] = s.checks.fcl_calls;
  d["motion_checks"] = s.checks.motion_checks;
  d["roadmap_vertices"] = s.roadmap_vertices;
  d["roadmap_edges"] = s.roadmap_edges;
  d["batches"] = s.batches;
  d["expansions"] = s.expansions;
  d["samples"] = s.samples_drawn;
  d["sampling_s"] = s.sampling_s;
  d["connect_s"] = s.connect_s;
  d["query_s"] = s.query_s;
  d["queries"] = s.queries;
  d["rejected_paths"] = s.rejected_paths;
  return d;
}

struct PyQueryResult {
  std::string status;
  std::string message;
  py::array_t<double> path;
  py::dict stats;
  [[nodiscard]] bool solved() const { return status == toString(QueryStatus::kSolved); }
};

/// A problem's multi-query roadmap held by Python; keeps its problem alive. Queries and saves
/// run without the GIL and RoadmapPlanner is not thread-safe, so every use holds mutex().
class PyRoadmap {
 public:
  PyRoadmap(std::shared_ptr<const Problem> problem, std::unique_ptr<ProblemRoadmap> roadmap)
      : problem_(std::move(problem)), roadmap_(std::move(roadmap)) {}
  /// @pre mutex() held
  [[nodiscard]] ProblemRoadmap& get() { return *roadmap_; }
  [[nodiscard]] const ProblemRoadmap& get() const { return *roadmap_; }
  [[nodiscard]] std::mutex& mutex() const { return *mutex_; }
  py::dict build_stats;  ///< what build_roadmap's growth did (empty for a loaded roadmap)

 private:
  std::shared_ptr<const Problem> problem_;  // before roadmap_: destroyed after it
  std::unique_ptr<ProblemRoadmap> roadmap_;
  std::unique_ptr<std::mutex> mutex_{std::make_unique<std::mutex>()};  // movable holder
};

PyRoadmap buildRoadmap(std::shared_ptr<const Problem> pb, std::optional<std::uint64_t> samples,
                       std::optional<double> time_limit_s, const RoadmapOptions& options) {
  if (!samples && !time_limit_s)
    throw InputError("build_roadmap: give samples, time_limit or both");
  if (samples && *samples == 0) throw InputError("samples: must be at least 1, got 0");
  requireTimeLimit(time_limit_s);
  requireKnown("planner", options.planner, plannerNames());
  requireKnown("sampler", options.sampler.substr(0, options.sampler.find(':')), samplerNames());
  std::unique_ptr<ProblemRoadmap> rm;
  PlanStats stats;
  double grow_s = 0.0;
  {
    py::gil_scoped_release release;
    const Stopwatch wall;
    rm = std::make_unique<ProblemRoadmap>(*pb, options);
    const Deadline deadline(time_limit_s.value_or(kNoTimeLimitS) - wall.seconds());
    const Stopwatch grow;
    if (samples)
      (void)rm->planner().growTo(*samples, deadline, stats);
    else
      (void)rm->planner().growFor(deadline, stats);
    grow_s = grow.seconds();
  }
  PyRoadmap out(std::move(pb), std::move(rm));
  out.build_stats = planStats(stats);
  out.build_stats["preprocess_s"] = out.get().preprocessSeconds();
  out.build_stats["grow_s"] = grow_s;
  // The checker's counters over preparation and growth.
  const CollisionChecker& c = out.get().checker();
  out.build_stats["state_checks"] = c.stateChecks();
  out.build_stats["fcl_calls"] = c.fclCalls();
  out.build_stats["motion_checks"] = c.motionChecks();
  out.build_stats["certified_states"] = c.certifiedStates();
  out.build_stats["certified_motions"] = c.certifiedMotions();
  out.build_stats["triangle_checks"] = c.triangleChecks();
  out.build_stats["skipped_states"] = c.skippedStates();
  return out;
}

PyRoadmap loadRoadmap(const std::filesystem::path& file, std::shared_ptr<const Problem> pb,
                      unsigned threads) {
  std::unique_ptr<ProblemRoadmap> rm;
  {
    py::gil_scoped_release release;
    rm = ProblemRoadmap::load(file, *pb, threads);
  }
  return PyRoadmap(std::move(pb), std::move(rm));
}

PyQueryResult queryRoadmap(PyRoadmap& self, const PoseArray& start, const PoseArray& goal,
                           double time_limit_s, bool grow) {
  const Pose a = poseArg(start, "start"), b = poseArg(goal, "goal");
  requireTimeLimit(time_limit_s);
  QueryResult r;
  {
    py::gil_scoped_release release;
    const std::lock_guard lock(self.mutex());
    r = self.get().planner().query(a, b, Deadline(time_limit_s), grow);
  }
  PyQueryResult out;
  out.status = std::string(toString(r.status));
  out.message = r.message;
  out.path = pathArray(r.path);
  const QueryStats& q = r.stats;
  out.stats = planStats(q.search);
  out.stats["validate_s"] = q.validate_s;
  out.stats["connect_s"] = q.connect_s;
  out.stats["search_s"] = q.search_s;
  out.stats["grow_s"] = q.grow_s;
  out.stats["total_s"] = q.total_s;
  out.stats["start_edges"] = q.start_edges;
  out.stats["goal_edges"] = q.goal_edges;
  out.stats["connection_checks"] = q.connection_checks;
  out.stats["batches_added"] = q.batches_added;
  out.stats["path_length"] = q.path_length;
  return out;
}

}  // namespace

void bindAll(py::module_& m) {
  // InputError is a ValueError carrying the library's one-line message.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.def("samplers", &samplerNames, "The valid-state samplers' names.");
  m.def("planners", &plannerNames, "The planners' names.");

  py::class_<Problem, std::shared_ptr<Problem>>(m, "Problem",
                                                "An OMPL.app rigid-body problem (a .cfg file).")
      .def_readonly("name", &Problem::name)
      .def_property_readonly("cfg_path", [](const Problem& p) { return p.cfg_path.string(); })
      .def_property_readonly("robot_path", [](const Problem& p) { return p.robot_path.string(); })
      .def_property_readonly("world_path", [](const Problem& p) { return p.world_path.string(); })
      .def_property_readonly(
          "start", [](const Problem& p) { return poseArray(p.start); },
          "Start pose [x y z qx qy qz qw] (float64, shape (7,)).")
      .def_property_readonly(
          "goal", [](const Problem& p) { return poseArray(p.goal); }, "Goal pose, as start.")
      .def_property_readonly(
          "bounds", [](const Problem& p) { return boxTuple(p.bounds); },
          "(min, max) of the state space's positions: the cfg's volume grown to contain start "
          "and goal, as OMPL.app.")
      .def_property_readonly(
          "volume", [](const Problem& p) { return boxTuple(p.volume_cfg); },
          "(min, max) of the cfg's volume as written.")
      .def_property_readonly("robot_triangles",
                             [](const Problem& p) { return p.robot.triangles.size(); })
      .def_property_readonly("world_triangles",
                             [](const Problem& p) { return p.world.triangles.size(); })
      .def_property_readonly("robot_vertices",
                             [](const Problem& p) { return p.robot.vertices.size(); })
      .def_property_readonly("world_vertices",
                             [](const Problem& p) { return p.world.vertices.size(); })
      .def_property_readonly(
          "time_limit",
          [](const Problem& p) -> std::optional<double> {
            if (p.time_limit_s > 0.0) return p.time_limit_s;
            return std::nullopt;
          },
          "[benchmark] time_limit in seconds, None when the cfg has none.")
      .def(
          "robot_mesh", [](const Problem& p) { return meshArrays(p.robot); },
          "(vertices (V, 3) float64, triangles (T, 3) uint32) of the robot in its own frame "
          "(reference point at the origin), copies.")
      .def(
          "world_mesh", [](const Problem& p) { return meshArrays(p.world); },
          "(vertices (V, 3) float64, triangles (T, 3) uint32) of the world, copies.")
      .def_readonly("sampler_hint", &Problem::sampler_hint)
      .def_readonly("planners", &Problem::planners)
      .def_readonly("warnings", &Problem::warnings)
      .def("__repr__", [](const Problem& p) {
        return "<voxprm.Problem '" + p.name + "': robot " +
               std::to_string(p.robot.triangles.size()) + " triangles, world " +
               std::to_string(p.world.triangles.size()) + " triangles>";
      });

  m.def(
      "load_problem",
      [](const std::filesystem::path& cfg) {
        py::gil_scoped_release release;
        return std::make_shared<Problem>(loadProblem(cfg));
      },
      py::arg("cfg"),
      "Reads an OMPL.app .cfg and its meshes. Raises InputError (a ValueError) naming the "
      "file, key and value for bad input.");

  py::class_<PyVoxelMap>(m, "VoxelMap", R"doc(A dense voxel map of a problem's world.

Grids are read-only NumPy arrays of shape (nz, ny, nx) in C order: arr[k, j, i] is voxel
(i, j, k), which covers origin + [i, i+1] x [j, j+1] x [k, k+1] * voxel_size and whose centre is
origin + (i + 0.5, j + 0.5, k + 0.5) * voxel_size. flags, distance and medial_distance are views
of the map's own buffers (no copy; each array's base is this object, which keeps them alive).)doc")
      .def_property_readonly(
          "flags",
          [](py::object self) {
            const VoxelMap& map = self.cast<PyVoxelMap&>().map();
            return gridView(py::dtype::of<std::uint8_t>(), map.flags().data(), map.flags().size(),
                            map.grid(), self);
          },
          "uint8 per voxel: bit 1 occupied, bit 2 medial (the map's buffer, no copy).")
      .def_property_readonly(
          "distance",
          [](py::object self) {
            const VoxelMap& map = self.cast<PyVoxelMap&>().map();
            return gridView(py::dtype::of<float>(), map.distance().data(), map.distance().size(),
                            map.grid(), self);
          },
          "float32 per voxel: distance (metres) from the voxel's centre to the nearest occupied "
          "voxel's centre, 0 when occupied, inf when nothing is (the map's buffer, no copy).")
      .def_property_readonly(
          "medial_distance",
          [](py::object self) {
            const VoxelMap& map = self.cast<PyVoxelMap&>().map();
            return gridView(py::dtype::of<float>(), map.medialDistance().data(),
                            map.medialDistance().size(), map.grid(), self);
          },
          "float32 per voxel: distance (metres) to the nearest medial voxel; None unless built "
          "with medial_distance=True (the map's buffer, no copy).")
      .def_property_readonly(
          "occupancy",
          [](py::object self) {
            PyVoxelMap& m = self.cast<PyVoxelMap&>();
            const auto& mask = m.mask(kVoxelOccupied);
            return gridView(py::dtype("bool"), mask.data(), mask.size(), m.map().grid(), self);
          },
          "bool per voxel: occupied (unpacked from flags once, then owned by this object).")
      .def_property_readonly(
          "medial",
          [](py::object self) {
            PyVoxelMap& m = self.cast<PyVoxelMap&>();
            const auto& mask = m.mask(kVoxelMedial);
            return gridView(py::dtype("bool"), mask.data(), mask.size(), m.map().grid(), self);
          },
          "bool per voxel: medial (unpacked from flags once, then owned by this object).")
      .def_property_readonly(
          "shape",
          [](const PyVoxelMap& m) {
            const Vec3i& d = m.map().grid().dims();
            return py::make_tuple(d.z(), d.y(), d.x());
          },
          "(nz, ny, nx), the arrays' shape.")
      .def_property_readonly(
          "dims",
          [](const PyVoxelMap& m) {
            const Vec3i& d = m.map().grid().dims();
            return py::make_tuple(d.x(), d.y(), d.z());
          },
          "(nx, ny, nz), voxels per world axis.")
      .def_property_readonly(
          "origin", [](const PyVoxelMap& m) { return vec3Array(m.map().grid().origin()); },
          "World position of the grid's min corner (metres).")
      .def_property_readonly(
          "voxel_size", [](const PyVoxelMap& m) { return m.map().voxelSize(); },
          "Voxel edge (metres).")
      .def_property_readonly(
          "bounds", [](const PyVoxelMap& m) { return boxTuple(m.map().grid().bounds()); },
          "(min, max) of the box the voxels cover.")
      .def_property_readonly("relaxation", [](const PyVoxelMap& m) { return m.map().relaxation(); })
      .def_property_readonly("stats",
                             [](const PyVoxelMap& m) { return voxelStats(m.map().stats()); })
      .def(
          "index",
          [](const PyVoxelMap& m, const std::array<double, 3>& p) -> py::object {
            const GridGeometry& g = m.map().grid();
            const Vec3 p_world(p[0], p[1], p[2]);
            if (!g.linearAt(p_world)) return py::none();
            const Vec3i ijk = g.voxelContaining(p_world).cwiseMin(g.dims() - Vec3i::Ones());
            return py::make_tuple(ijk.z(), ijk.y(), ijk.x());
          },
          py::arg("point"),
          "The array index (k, j, i) of the voxel containing a world point, None outside.")
      .def(
          "centre",
          [](const PyVoxelMap& m, int k, int j, int i) {
            return vec3Array(m.map().grid().centre(Vec3i(i, j, k)));
          },
          py::arg("k"), py::arg("j"), py::arg("i"),
          "World centre of the voxel at array index (k, j, i).")
      .def("__repr__", [](const PyVoxelMap& m) {
        return "<voxprm.VoxelMap " + m.map().grid().dimsString() + " voxels of " +
               number(m.map().voxelSize()) + ">";
      });

  m.def("voxelize", &voxelize, py::arg("problem"), py::kw_only(), py::arg("resolution") = 128,
        py::arg("voxel_size") = py::none(), py::arg("relaxation") = 2,
        py::arg("medial_distance") = false, py::arg("threads") = 2,
        "Builds the voxel map of a problem's world over its bounds (start and goal seed the "
        "solid fill, as the voxel samplers do): `resolution` voxels along the longest axis, or "
        "cubes of `voxel_size` metres when given; medial voxels with relaxation 0..26.");

  py::class_<PyPlanResult>(m, "PlanResult", "What voxprm.plan found.")
      .def_readonly("status", &PyPlanResult::status,
                    "'solved', 'timeout', 'invalid start' or 'invalid goal'.")
      .def_property_readonly("solved", &PyPlanResult::solved)
      .def_readonly("message", &PyPlanResult::message)
      .def_readonly("path", &PyPlanResult::path,
                    "(N, 7) float64, rows [x y z qx qy qz qw] from start to goal (N = 0 unsolved).")
      .def_readonly("stats", &PyPlanResult::stats)
      .def_readonly("voxel_map", &PyPlanResult::voxel_map,
                    "The voxel sampler's VoxelMap (None for samplers without one).")
      .def_readonly("planner", &PyPlanResult::planner)
      .def_readonly("sampler", &PyPlanResult::sampler)
      .def_readonly("seed", &PyPlanResult::seed)
      .def("__repr__", [](const PyPlanResult& r) {
        return "<voxprm.PlanResult " + r.status + ", " + std::to_string(r.path.shape(0)) +
               " states>";
      });

  m.def("plan", &plan, py::arg("problem"), py::kw_only(), py::arg("sampler") = "voxel",
        py::arg("planner") = "prm", py::arg("seed") = 1, py::arg("threads") = 2,
        py::arg("time_limit") = py::none(), py::arg("resolution") = 0, py::arg("relaxation") = -1,
        "Solves the problem as `voxprm plan` does: time_limit seconds for everything after "
        "loading (default: the cfg's, else 60); resolution/relaxation tune the voxel samplers "
        "(0 / -1 = their own). Same seed, same path.");

  py::class_<PyPathCheck>(m, "PathCheck", "What voxprm.validate found.")
      .def_readonly("valid", &PyPathCheck::valid)
      .def_readonly("states", &PyPathCheck::states)
      .def_readonly("invalid_states", &PyPathCheck::invalid_states)
      .def_readonly("motions", &PyPathCheck::motions)
      .def_readonly("invalid_motions", &PyPathCheck::invalid_motions)
      .def_readonly("first_collision", &PyPathCheck::first_collision,
                    "None, or {segment, t, state, reason, pose} of the first invalid state.")
      .def_readonly("start_distance", &PyPathCheck::start_distance,
                    "SE(3) distance of the path's first state from the problem's start.")
      .def_readonly("goal_distance", &PyPathCheck::goal_distance)
      .def("__bool__", [](const PyPathCheck& c) { return c.valid; })
      .def("__repr__", [](const PyPathCheck& c) {
        return std::string("<voxprm.PathCheck ") + (c.valid ? "valid" : "INVALID") + ", " +
               std::to_string(c.states) + " states>";
      });

  m.def("validate", &validate, py::arg("problem"), py::arg("path"), py::kw_only(),
        py::arg("resolution_scale") = 1.0,
        "Checks every state and every motion of an (N, 7) path with FCL, as `voxprm validate`: "
        "resolution_scale scales OMPL's longest valid segment (0.1 = 10x finer).");

  py::class_<PyQueryResult>(m, "QueryResult", "What Roadmap.query_result found.")
      .def_readonly("status", &PyQueryResult::status,
                    "'solved', 'disconnected', 'timeout', 'invalid start' or 'invalid goal'.")
      .def_property_readonly("solved", &PyQueryResult::solved)
      .def_readonly("message", &PyQueryResult::message)
      .def_readonly("path", &PyQueryResult::path,
                    "(N, 7) float64 from the start to the goal pose (N = 0 unsolved).")
      .def_readonly("stats", &PyQueryResult::stats)
      .def("__repr__", [](const PyQueryResult& r) {
        return "<voxprm.QueryResult " + r.status + ", " + std::to_string(r.path.shape(0)) +
               " states>";
      });

  py::class_<PyRoadmap>(m, "Roadmap",
                        "A problem's multi-query roadmap (build_roadmap or load_roadmap).")
      .def(
          "save",
          [](const PyRoadmap& r, const std::filesystem::path& file) {
            py::gil_scoped_release release;
            const std::lock_guard lock(r.mutex());
            r.get().save(file);
          },
          py::arg("path"),
          "Writes the .vxr file atomically (temporary name, fsync, rename), with the voxel map.")
      .def("query_result", &queryRoadmap, py::arg("start"), py::arg("goal"), py::kw_only(),
           py::arg("time_limit") = 10.0, py::arg("grow") = false,
           "Connects start and goal ([x y z qx qy qz qw] each) to the roadmap, A*, shortcut, "
           "re-validation. With grow=True, adds batches until connected or time_limit passes "
           "(they stay). Start and goal never stay in the roadmap.")
      .def(
          "query",
          [](PyRoadmap& r, const PoseArray& start, const PoseArray& goal, double time_limit_s,
             bool grow) { return queryRoadmap(r, start, goal, time_limit_s, grow).path; },
          py::arg("start"), py::arg("goal"), py::kw_only(), py::arg("time_limit") = 10.0,
          py::arg("grow") = false,
          "query_result(...).path: the (N, 7) path, empty (0, 7) when there is none.")
      .def_property_readonly("vertices",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());
                               return r.get().planner().roadmap().vertexCount();
                             })
      .def_property_readonly("edges",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());
                               return r.get().planner().roadmap().edgeCount();
                             })
      .def_property_readonly("components",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());
                               return r.get().planner().componentCount();
                             })
      .def_property_readonly("samples_drawn",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());
                               return r.get().planner().samplesDrawn();
                             })
      .def_property_readonly(
          "poses",
          [](const PyRoadmap& r) {
            const std::lock_guard lock(r.mutex());

            const Roadmap& map = r.get().planner().roadmap();
            std::vector<Pose> poses;
            for (std::uint32_t v = 0; v < map.vertexCount(); ++v) poses.push_back(map.pose(v));
            return pathArray(poses);
          },
          "(V, 7) float64, the vertices' poses (a copy).")
      .def_property_readonly(
          "edge_list",
          [](const PyRoadmap& r) {
            const std::lock_guard lock(r.mutex());

            const std::vector<RoadmapEdge> edges = r.get().planner().edges();
            py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
            for (std::size_t i = 0; i < edges.size(); ++i) {
              a.mutable_data()[2 * i] = edges[i].u;
              a.mutable_data()[2 * i + 1] = edges[i].v;
            }
            return a;
          },
          "(E, 2) uint32 vertex pairs u < v (a copy).")
      .def_property_readonly("options",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());

                               const RoadmapOptions& o = r.get().options();
                               py::dict d;
                               d["planner"] = o.planner;
                               d["sampler"] = o.sampler;
                               d["resolution"] = o.resolution;
                               d["relaxation"] = o.relaxation;
                               d["seed"] = o.seed;
                               d["neighbors"] = o.neighbors;
                               d["neighbor_rotation_weight"] = o.neighbor_rotation_weight;
                               d["batch_size"] = o.batch_size;
                               d["threads"] = o.threads;
                               return d;
                             })
      .def_property_readonly(
          "voxel_map",
          [](const PyRoadmap& r) -> py::object {
            const std::lock_guard lock(r.mutex());

            const auto& map = r.get().sampler().voxel_map;
            return map ? py::cast(PyVoxelMap(map)) : py::none();
          },
          "The voxel map the roadmap was built on (None for samplers without one).")
      .def_readonly("build_stats", &PyRoadmap::build_stats)
      .def_property_readonly("preprocess_s",
                             [](const PyRoadmap& r) {
                               const std::lock_guard lock(r.mutex());
                               return r.get().preprocessSeconds();
                             })
      .def("__repr__", [](const PyRoadmap& r) {
        const std::lock_guard lock(r.mutex());

        const Roadmap& map = r.get().planner().roadmap();
        return "<voxprm.Roadmap " + std::to_string(map.vertexCount()) + " vertices, " +
               std::to_string(map.edgeCount()) + " edges>";
      });

  m.def(
      "build_roadmap",
      [](std::shared_ptr<const Problem> pb, std::optional<std::uint64_t> samples,
         std::optional<double> time_limit, const std::string& planner, const std::string& sampler,
         std::uint64_t seed, unsigned threads, int resolution, int relaxation) {
        RoadmapOptions o;
        o.planner = planner;
        o.sampler = sampler;
        o.seed = seed;
        o.threads = threads;
        o.resolution = resolution;
        o.relaxation = relaxation;
        return buildRoadmap(std::move(pb), samples, time_limit, o);
      },
      py::arg("problem"), py::kw_only(), py::arg("samples") = py::none(),
      py::arg("time_limit") = py::none(), py::arg("planner") = "prm", py::arg("sampler") = "voxel",
      py::arg("seed") = 1, py::arg("threads") = 2, py::arg("resolution") = 0,
      py::arg("relaxation") = -1,
      "Grows a multi-query roadmap (no start or goal) in whole batches until `samples` samples "
      "were drawn or `time_limit` seconds passed, whichever comes first (give one or both).");

  m.def("load_roadmap", &loadRoadmap, py::arg("path"), py::arg("problem"), py::kw_only(),
        py::arg("threads") = 2,
        "Reads a .vxr file for `problem`; refuses a file built for another problem (InputError).");
}

}  // namespace voxprm::python

PYBIND11_MODULE(_voxprm, m) {
  m.doc() = "voxprm: voxel-guided PRM planning for rigid bodies (C++ core).";
  m.attr("__version__") = VOXPRM_VERSION;
  voxprm::python::bindAll(m);
}
