#pragma once
// Conversions between the library's values and Python's: poses, paths and meshes as NumPy
// arrays, and the checks on arrays passed in.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm::python {

namespace py = pybind11;

using PoseArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `v` as an ostream writes it (for messages).
[[nodiscard]] std::string number(double v);
/// "(2, 3)", "(7,)": an array's shape as NumPy prints it.
[[nodiscard]] std::string shapeText(const py::array& a);
[[nodiscard]] py::array_t<double> vec3Array(const Vec3& v);
/// [x y z qx qy qz qw], the order of OMPL.app's path files.
[[nodiscard]] py::array_t<double> poseArray(const Pose& x);
/// (N, 7) rows as poseArray.
[[nodiscard]] py::array_t<double> pathArray(const std::vector<Pose>& path);
/// A pose from 7 finite numbers; the quaternion must have norm 1 within 1e-3 (as path files).
/// @throws InputError "<what>: must be 7 finite numbers [x y z qx qy qz qw], got <v>" /
///         "<what>: quaternion norm <n> is not 1"
[[nodiscard]] Pose poseFrom(const double* v, const std::string& what);
/// @throws InputError "<what>: expected 7 numbers [x y z qx qy qz qw], got shape <shape>", or
///         as poseFrom
[[nodiscard]] Pose poseArg(const PoseArray& a, const std::string& what);
/// @throws InputError "path: expected an (N, 7) array of [x y z qx qy qz qw] rows, got shape
///         <shape>", or as poseFrom for "path row <i>"
[[nodiscard]] std::vector<Pose> pathArg(const PoseArray& a);
/// A seed keyword argument: any Python integer (int, NumPy's) in 0..2^64 - 1, as the CLI's
/// --seed. @throws py::type_error "<name>: must be an integer, got <type>" for a non-integer;
///         InputError (a ValueError) "<name>: must be a non-negative integer below 2^64, got <v>"
[[nodiscard]] std::uint64_t seedArg(const py::handle& v, const std::string& name);
/// (vertices (V, 3) float64, triangles (T, 3) uint32), copies.
[[nodiscard]] py::tuple meshArrays(const TriangleMesh& mesh);
/// (min, max) as two arrays of 3.
[[nodiscard]] py::tuple boxTuple(const Aabb& b);

}  // namespace voxprm::python
