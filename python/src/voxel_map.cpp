// Voxel maps: grids as read-only NumPy views of the map's buffers, and voxelize.
#include "voxel_map.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "bindings.h"
#include "convert.h"
#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/problem/problem.h"

namespace voxprm::python {
namespace {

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

// Integers as std::int64_t: a negative count reaches the range check (plan.cpp's rule).
PyVoxelMap voxelize(const Problem& pb, std::int64_t resolution, std::optional<double> voxel_size,
                    std::int64_t relaxation, bool medial_distance, std::int64_t threads) {
  requireInRange("resolution", resolution, kVoxelizeResolutionRange);
  if (voxel_size && !(*voxel_size > 0.0 && std::isfinite(*voxel_size)))
    throw InputError("voxel_size: must be a positive number of metres, got " + number(*voxel_size));
  requireInRange("relaxation", relaxation, kRelaxationRange);
  requireThreadCount("threads", threads);
  VoxelConfig cfg;
  cfg.cells_longest_axis = static_cast<int>(resolution);
  cfg.voxel_size_m = voxel_size.value_or(0.0);
  cfg.relaxation = static_cast<int>(relaxation);
  cfg.medial_distance = medial_distance;
  cfg.threads = static_cast<unsigned>(threads);
  // As the voxel samplers build theirs: over the state space's bounds, start and goal free.
  cfg.free_seeds_world = {pb.start.p, pb.goal.p};
  py::gil_scoped_release release;
  return PyVoxelMap(std::make_shared<const VoxelMap>(buildVoxelMap(pb.world, pb.bounds, cfg)));
}

/// A property viewing one of the map's buffers: buffer(map) is a span of one value per voxel.
template <class Buffer>
auto bufferView(Buffer buffer) {
  return [buffer](py::object self) {
    const VoxelMap& map = self.cast<PyVoxelMap&>().map();
    const auto values = buffer(map);
    using T = std::remove_cv_t<typename decltype(values)::element_type>;
    return gridView(py::dtype::of<T>(), values.data(), values.size(), map.grid(), self);
  };
}

/// A property viewing one flag bit as a bool mask (PyVoxelMap::mask).
auto maskView(std::uint8_t bit) {
  return [bit](py::object self) {
    PyVoxelMap& m = self.cast<PyVoxelMap&>();
    const auto& mask = m.mask(bit);
    return gridView(py::dtype("bool"), mask.data(), mask.size(), m.map().grid(), self);
  };
}

}  // namespace

void bindVoxelMap(py::module_& m) {
  py::class_<PyVoxelMap>(m, "VoxelMap", R"doc(A dense voxel map of a problem's world.

Grids are read-only NumPy arrays of shape (nz, ny, nx) in C order: arr[k, j, i] is voxel
(i, j, k), which covers origin + [i, i+1] x [j, j+1] x [k, k+1] * voxel_size and whose centre is
origin + (i + 0.5, j + 0.5, k + 0.5) * voxel_size. flags, distance and medial_distance are views
of the map's own buffers (no copy; each array's base is this object, which keeps them alive).)doc")
      .def_property_readonly(
          "flags", bufferView([](const VoxelMap& map) { return map.flags(); }),
          "uint8 per voxel: bit 1 occupied, bit 2 medial (the map's buffer, no copy).")
      .def_property_readonly(
          "distance", bufferView([](const VoxelMap& map) { return map.distance(); }),
          "float32 per voxel: distance (metres) from the voxel's centre to the nearest occupied "
          "voxel's centre, 0 when occupied, inf when nothing is (the map's buffer, no copy).")
      .def_property_readonly(
          "medial_distance", bufferView([](const VoxelMap& map) { return map.medialDistance(); }),
          "float32 per voxel: distance (metres) to the nearest medial voxel; None unless built "
          "with medial_distance=True (the map's buffer, no copy).")
      .def_property_readonly(
          "occupancy", maskView(kVoxelOccupied),
          "bool per voxel: occupied (unpacked from flags once, then owned by this object).")
      .def_property_readonly(
          "medial", maskView(kVoxelMedial),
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
          [](const PyVoxelMap& m, std::int64_t k, std::int64_t j, std::int64_t i) {
            const Vec3i& d = m.map().grid().dims();
            requireInRange("k", k, {0, d.z() - 1});
            requireInRange("j", j, {0, d.y() - 1});
            requireInRange("i", i, {0, d.x() - 1});
            return vec3Array(m.map().grid().centre(
                Vec3i(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k))));
          },
          py::arg("k"), py::arg("j"), py::arg("i"),
          "World centre of the voxel at array index (k, j, i); each index within the shape "
          "(InputError otherwise).")
      .def("__repr__", [](const PyVoxelMap& m) {
        return "<voxprm.VoxelMap " + m.map().grid().dimsString() + " voxels of " +
               number(m.map().voxelSize()) + ">";
      });

  m.def("voxelize", &voxelize, py::arg("problem"), py::kw_only(), py::arg("resolution") = 128,
        py::arg("voxel_size") = py::none(), py::arg("relaxation") = 2,
        py::arg("medial_distance") = false, py::arg("threads") = 2,
        "Builds the voxel map of a problem's world over its bounds (start and goal seed the "
        "solid fill, as the voxel samplers do): `resolution` (1..4096) voxels along the longest "
        "axis, or cubes of `voxel_size` metres when given; medial voxels with relaxation 0..26; "
        "threads 1..8 x the hardware threads.");
}

}  // namespace voxprm::python
