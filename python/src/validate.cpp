// Validation: voxprm.validate checks a path as `voxprm validate` does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/collision/path_check.h"
#include "voxprm/core/error.h"
#include "voxprm/core/se3.h"
#include "voxprm/problem/problem.h"

namespace voxprm::python {
namespace {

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
    const MeshChecker checker(pb.robot, pb.world, space);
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

}  // namespace

void bindValidate(py::module_& m) {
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
}

}  // namespace voxprm::python
