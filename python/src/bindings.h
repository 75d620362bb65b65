#pragma once
// The module's parts, one a file; PYBIND11_MODULE (module.cpp) calls them in this order, each
// part's types before the parts that use them.
#include <pybind11/pybind11.h>

namespace voxprm::python {

namespace py = pybind11;

/// InputError, samplers(), planners(), Problem and load_problem (problem.cpp).
void bindProblem(py::module_& m);
/// VoxelMap and voxelize (voxel_map.cpp).
void bindVoxelMap(py::module_& m);
/// PlanResult and plan (plan.cpp).
void bindPlan(py::module_& m);
/// PathCheck and validate (validate.cpp).
void bindValidate(py::module_& m);
/// QueryResult, Roadmap, build_roadmap and load_roadmap (roadmap.cpp).
void bindRoadmap(py::module_& m);

}  // namespace voxprm::python
