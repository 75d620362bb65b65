// Planning: voxprm.plan solves a problem as `voxprm plan` does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "interrupt.h"
#include "voxel_map.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/names.h"
#include "voxprm/core/timer.h"
#include "voxprm/planning/planner.h"
#include "voxprm/planning/stats_fields.h"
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

// Integers arrive as std::int64_t (a negative count reaches the range check instead of
// pybind11's TypeError for an unsigned) and the seed as any Python integer (seedArg).
PyPlanResult plan(const Problem& pb, const std::string& sampler, const std::string& planner,
                  const py::object& seed_arg, std::int64_t threads_arg,
                  std::optional<double> time_limit_s, std::int64_t resolution_arg,
                  std::int64_t relaxation_arg) {
  // Cheap checks first, so that bad arguments fail before the voxel map is built.
  if (time_limit_s) requireTimeLimit("time_limit", *time_limit_s);
  const std::uint64_t seed = seedArg(seed_arg, "seed");
  requireThreadCount("threads", threads_arg);
  if (resolution_arg != 0) requireInRange("resolution", resolution_arg, kResolutionRange);
  if (relaxation_arg != -1) requireInRange("relaxation", relaxation_arg, kRelaxationRange);
  const auto threads = static_cast<unsigned>(threads_arg);
  const auto resolution = static_cast<int>(resolution_arg);
  const auto relaxation = static_cast<int>(relaxation_arg);
  requireKnown("planner", planner, plannerNames());
  requireKnown("sampler", sampler.substr(0, sampler.find(':')), samplerNames());
  const double limit_s = time_limit_s.value_or(defaultTimeLimitSeconds(pb));

  PlanResult r;
  std::shared_ptr<const VoxelMap> map;
  std::size_t medial_voxels = 0;
  CheckCounters checks;
  double time_s = 0.0;
  runInterruptible([&](std::stop_token stop) {
    const Stopwatch wall;
    PlanningSetup setup(pb, {.sampler = sampler,
                             .threads = threads,
                             .resolution = resolution,
                             .relaxation = relaxation});
    PlannerConfig config;
    config.threads = threads;
    config.seed = seed;
    auto p = makePlanner(planner, setup.planningContext(), config);
    r = p->solve(Deadline(limit_s - wall.seconds(), std::move(stop)));
    time_s = wall.seconds();
    checks = setup.checker().counters();  // the set-up's start and goal checks and the solve
    medial_voxels = setup.sampler().medial_voxels;
    map = setup.sampler().voxel_map;
  });
  PyPlanResult out;
  out.status = std::string(toString(r.status));
  out.message = r.message;
  out.path = pathArray(r.path);
  out.planner = planner;
  out.sampler = sampler;
  out.seed = seed;
  out.voxel_map = map ? py::cast(PyVoxelMap(map)) : py::none();
  py::dict& d = out.stats;
  d["time_limit_s"] = limit_s;
  d["time_s"] = time_s;
  d["medial_voxels"] = medial_voxels;
  putFields(d, checks);
  putFields(d, r.stats);  // its preprocess_s: the set-up's
  putAlias(d, "collision_checks", "state_checks");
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
        py::arg("planner") = kDefaultPlanner, py::arg("seed") = 1, py::arg("threads") = 2,
        py::arg("time_limit") = py::none(), py::arg("resolution") = 0, py::arg("relaxation") = -1,
        "Solves the problem as `voxprm plan` does: time_limit seconds for everything after "
        "loading (default: the cfg's, else 60; a limit too large for the clock, such as 1e308 "
        "or inf, is no limit); resolution (2..2048) and relaxation (0..26) tune the voxel "
        "samplers (0 / -1 = their own); threads 1..8 x the hardware threads; seed any integer "
        "in 0..2^64 - 1, all 64 bits used. Same seed, same path. Out-of-range values raise "
        "InputError (a ValueError) with the CLI's message, e.g. 'seed: must be a non-negative "
        "integer below 2^64, got -5'. Ctrl-C (KeyboardInterrupt) stops it; other Python threads "
        "run while it plans.");
}

}  // namespace voxprm::python
