#include "convert.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"

namespace voxprm::python {
namespace {

void writePose(const Pose& x, double* out) {
  const double v[7] = {x.p.x(), x.p.y(), x.p.z(), x.q.x(), x.q.y(), x.q.z(), x.q.w()};
  std::copy(v, v + 7, out);
}

}  // namespace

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

Pose poseFrom(const double* v, const std::string& what) {
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(v[i]))
      throw InputError(what + ": must be 7 finite numbers [x y z qx qy qz qw], got " +
                       number(v[i]));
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

std::uint64_t seedArg(const py::handle& v, const std::string& name) {
  // __index__: int and NumPy's integers, not floats or strings.
  if (!PyIndex_Check(v.ptr()))
    throw py::type_error(name + ": must be an integer, got " +
                         py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
  const auto i = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
  if (!i) throw py::error_already_set();
  return parseSeed(name, py::str(i).cast<std::string>());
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

}  // namespace voxprm::python
