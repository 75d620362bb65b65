// Problems: an OMPL.app .cfg and its meshes; the samplers' and planners' names; InputError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "voxprm/core/error.h"
#include "voxprm/planning/planner.h"
#include "voxprm/problem/problem.h"
#include "voxprm/sampling/sampler_registry.h"

namespace voxprm::python {

void bindProblem(py::module_& m) {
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
}

}  // namespace voxprm::python
