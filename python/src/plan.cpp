// Planning: voxprm.plan solves a problem as `voxprm plan` does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "voxel_map.h"
#include "voxprm/core/error.h"
#include "voxprm/core/names.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/planning_setup.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm::python {
namespace {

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

}  // namespace

void bindPlan(py::module_& m) {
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
}

}  // namespace voxprm::python
