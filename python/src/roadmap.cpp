// Multi-query roadmaps: build_roadmap, load_roadmap, and a Roadmap's save and queries.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "interrupt.h"
#include "voxel_map.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/stats_fields.h"
#include "voxprm/problem/problem.h"
#include "voxprm/problem/roadmap_file.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm::python {
namespace {

/// No time limit: Deadline saturates, so infinity never expires.
constexpr double kNoTimeLimitS = std::numeric_limits<double>::infinity();

/// A time_limit keyword: positive; past the clock's range (inf too) no limit.
void requireTimeLimitArg(const std::optional<double>& t) {
  if (t) requireTimeLimit("time_limit", *t);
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

PyRoadmap buildRoadmap(std::shared_ptr<const Problem> pb, std::optional<std::int64_t> samples_arg,
                       std::optional<double> time_limit_s, const RoadmapOptions& options) {
  if (!samples_arg && !time_limit_s)
    throw InputError("build_roadmap: give samples, time_limit or both");
  // As `voxprm roadmap build --samples`: a roadmap's vertices have 32-bit ids.
  if (samples_arg) requireInRange("samples", *samples_arg, {1, UINT32_MAX});
  std::optional<std::uint64_t> samples;
  if (samples_arg) samples = static_cast<std::uint64_t>(*samples_arg);
  requireTimeLimitArg(time_limit_s);
  requireKnown("planner", options.planner, roadmapPlannerNames());
  requireKnown("sampler", options.sampler.substr(0, options.sampler.find(':')), samplerNames());
  std::unique_ptr<ProblemRoadmap> rm;
  PlanStats stats;
  double grow_s = 0.0;
  runInterruptible([&](std::stop_token stop) {
    const Stopwatch wall;
    rm = std::make_unique<ProblemRoadmap>(*pb, options);
    const Deadline deadline(time_limit_s.value_or(kNoTimeLimitS) - wall.seconds(), std::move(stop));
    const Stopwatch grow;
    if (samples)
      (void)rm->planner().growTo(*samples, deadline, stats);
    else
      (void)rm->planner().growFor(deadline, stats);
    grow_s = grow.seconds();
  });
  stats.preprocess_s = rm->preprocessSeconds();
  PyRoadmap out(std::move(pb), std::move(rm));
  // The checker's counts over preparation (start and goal, the sampler) and growth.
  putFields(out.build_stats, out.get().checker().counters());
  putFields(out.build_stats, stats);
  out.build_stats["grow_s"] = grow_s;
  return out;
}

PyRoadmap loadRoadmap(const std::filesystem::path& file, std::shared_ptr<const Problem> pb,
                      std::int64_t threads_arg) {
  requireThreadCount("threads", threads_arg);
  const auto threads = static_cast<unsigned>(threads_arg);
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
  requireTimeLimitArg(time_limit_s);
  QueryResult r;
  runInterruptible([&](std::stop_token stop) {
    const std::lock_guard lock(self.mutex());
    r = self.get().planner().query(a, b, Deadline(time_limit_s, std::move(stop)), grow);
  });
  PyQueryResult out;
  out.status = std::string(toString(r.status));
  out.message = r.message;
  out.path = pathArray(r.path);
  putFields(out.stats, r.stats);
  return out;
}

/// A read-only property of a roadmap, read under its mutex: f(const ProblemRoadmap&).
template <class F>
auto locked(F f) {
  return [f](const PyRoadmap& r) {
    const std::lock_guard lock(r.mutex());
    return f(r.get());
  };
}

py::array_t<double> posesArray(const ProblemRoadmap& r) {
  const Roadmap& map = r.planner().roadmap();
  std::vector<Pose> poses;
  for (std::uint32_t v = 0; v < map.vertexCount(); ++v) poses.push_back(map.pose(v));
  return pathArray(poses);
}

py::array_t<std::uint32_t> edgeArray(const ProblemRoadmap& r) {
  const std::vector<RoadmapEdge> edges = r.planner().edges();
  py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
  for (std::size_t i = 0; i < edges.size(); ++i) {
    a.mutable_data()[2 * i] = edges[i].u;
    a.mutable_data()[2 * i + 1] = edges[i].v;
  }
  return a;
}

py::dict optionsDict(const ProblemRoadmap& r) {
  const RoadmapOptions& o = r.options();
  py::dict d;
  d["planner"] = o.planner;
  d["sampler"] = o.sampler;
  d["resolution"] = o.resolution;
  d["relaxation"] = o.relaxation;
  d["seed"] = o.seed;
  d["neighbors"] = o.neighbors;
  d["neighbor_rotation_weight"] = o.neighbor_rotation_weight;
  d["cycles"] = o.cycle_stretch;
  d["batch_size"] = o.batch_size;
  d["threads"] = o.threads;
  return d;
}

void bindQueryResult(py::module_& m) {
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
}

void bindRoadmapClass(py::module_& m) {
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
           "(they stay; a time_limit too large for the clock, such as 1e308 or inf, is no "
           "limit). Start and goal never stay in the roadmap.")
      .def(
          "query",
          [](PyRoadmap& r, const PoseArray& start, const PoseArray& goal, double time_limit_s,
             bool grow) { return queryRoadmap(r, start, goal, time_limit_s, grow).path; },
          py::arg("start"), py::arg("goal"), py::kw_only(), py::arg("time_limit") = 10.0,
          py::arg("grow") = false,
          "query_result(...).path: the (N, 7) path, empty (0, 7) when there is none (time_limit "
          "as query_result's).")
      .def_property_readonly("vertices", locked([](const ProblemRoadmap& r) {
                               return r.planner().roadmap().vertexCount();
                             }))
      .def_property_readonly("edges", locked([](const ProblemRoadmap& r) {
                               return r.planner().roadmap().edgeCount();
                             }))
      .def_property_readonly("components", locked([](const ProblemRoadmap& r) {
                               return r.planner().componentCount();
                             }))
      .def_property_readonly("samples_drawn", locked([](const ProblemRoadmap& r) {
                               return r.planner().samplesDrawn();
                             }))
      .def_property_readonly("poses", locked(posesArray),
                             "(V, 7) float64, the vertices' poses (a copy).")
      .def_property_readonly("edge_list", locked(edgeArray),
                             "(E, 2) uint32 vertex pairs u < v (a copy).")
      .def_property_readonly("options", locked(optionsDict))
      .def_property_readonly(
          "voxel_map", locked([](const ProblemRoadmap& r) -> py::object {
            const auto& map = r.sampler().voxel_map;
            return map ? py::cast(PyVoxelMap(map)) : py::none();
          }),
          "The voxel map the roadmap was built on (None for samplers without one).")
      .def_readonly("build_stats", &PyRoadmap::build_stats)
      .def_property_readonly("preprocess_s",
                             locked([](const ProblemRoadmap& r) { return r.preprocessSeconds(); }))
      .def("__repr__", locked([](const ProblemRoadmap& r) {
             const Roadmap& map = r.planner().roadmap();
             return "<voxprm.Roadmap " + std::to_string(map.vertexCount()) + " vertices, " +
                    std::to_string(map.edgeCount()) + " edges>";
           }));
}

}  // namespace

void bindRoadmap(py::module_& m) {
  bindQueryResult(m);
  bindRoadmapClass(m);

  m.def(
      "build_roadmap",
      [](std::shared_ptr<const Problem> pb, std::optional<std::int64_t> samples,
         std::optional<double> time_limit, const std::string& planner, const std::string& sampler,
         const py::object& seed, std::int64_t threads, std::int64_t resolution,
         std::int64_t relaxation, double cycles) {
        // Integers as std::int64_t, the seed as any Python integer (plan.cpp's rule).
        RoadmapOptions o;
        o.planner = planner;
        o.sampler = sampler;
        o.seed = seedArg(seed, "seed");
        requireThreadCount("threads", threads);
        if (resolution != 0) requireInRange("resolution", resolution, kResolutionRange);
        if (relaxation != -1) requireInRange("relaxation", relaxation, kRelaxationRange);
        o.threads = static_cast<unsigned>(threads);
        o.resolution = static_cast<int>(resolution);
        o.relaxation = static_cast<int>(relaxation);
        requireZeroOrAtLeast("cycles", cycles, 1.0);
        o.cycle_stretch = cycles;
        return buildRoadmap(std::move(pb), samples, time_limit, o);
      },
      py::arg("problem"), py::kw_only(), py::arg("samples") = py::none(),
      py::arg("time_limit") = py::none(), py::arg("planner") = "prm", py::arg("sampler") = "voxel",
      py::arg("seed") = 1, py::arg("threads") = 2, py::arg("resolution") = 0,
      py::arg("relaxation") = -1, py::arg("cycles") = RoadmapOptions::kDefaultCycleStretch,
      "Grows a multi-query roadmap (no start or goal) in whole batches until `samples` samples "
      "(1..2^32 - 1) were drawn or `time_limit` seconds passed, whichever comes first (give one "
      "or both; a time_limit too large for the clock, such as 1e308 or inf, is no limit). seed, "
      "threads, resolution and relaxation as voxprm.plan's; cycles as `voxprm roadmap build "
      "--cycles` (0, the default, = none). Ctrl-C (KeyboardInterrupt) stops "
      "it; other Python threads run while it grows.");

  m.def("load_roadmap", &loadRoadmap, py::arg("path"), py::arg("problem"), py::kw_only(),
        py::arg("threads") = 2,
        "Reads a .vxr file for `problem`; refuses a file built for another problem (InputError). "
        "threads 1..8 x the hardware threads.");
}

}  // namespace voxprm::python
