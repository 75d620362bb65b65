// voxprm's Python module (_voxprm, imported through the voxprm package): problems, voxel maps
// whose grids are NumPy views of the C++ buffers, planning with any sampler and planner, path
// validation and multi-query roadmaps (build, save, load, query). Bad input raises
// voxprm.InputError, a ValueError with the library's message. One file a topic (bindings.h).
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_voxprm, m) {
  m.doc() = "voxprm: voxel-guided PRM planning for rigid bodies (C++ core).";
  m.attr("__version__") = VOXPRM_VERSION;
  voxprm::python::bindProblem(m);
  voxprm::python::bindVoxelMap(m);
  voxprm::python::bindPlan(m);
  voxprm::python::bindValidate(m);
  voxprm::python::bindRoadmap(m);
}
