#include "voxprm/voxel/grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "voxprm/core/error.h"

namespace voxprm {

namespace {

std::string boxString(const Aabb& box) {
  std::ostringstream s;
  s << "[" << box.min.x() << " " << box.min.y() << " " << box.min.z() << "] .. [" << box.max.x()
    << " " << box.max.y() << " " << box.max.z() << "]";
  return s.str();
}

void requireBox(const Aabb& box) {
  if (!box.min.allFinite() || !box.max.allFinite())
    throw InputError("voxel grid: box " + boxString(box) + " is not finite");
  if (box.empty()) throw InputError("voxel grid: box " + boxString(box) + " is empty");
}

// Cells needed to cover `extent` with voxels of edge h; the tolerance keeps an extent that is a
// whole number of voxels (up to rounding) from growing an extra layer.
double cellsFor(double extent, double h) { return std::max(1.0, std::ceil(extent / h - 1e-9)); }

}  // namespace

GridGeometry GridGeometry::fromVoxelSize(const Aabb& box, double voxel_size_m) {
  requireBox(box);
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) {
    std::ostringstream s;
    s << "voxel grid: voxel size " << voxel_size_m << " m is not a positive finite number";
    throw InputError(s.str());
  }
  const Vec3 e = box.extent();
  const double cx = cellsFor(e.x(), voxel_size_m), cy = cellsFor(e.y(), voxel_size_m),
               cz = cellsFor(e.z(), voxel_size_m);
  constexpr double kMaxCells = 1 << 24;
  if (cx > kMaxCells || cy > kMaxCells || cz > kMaxCells) {
    std::ostringstream s;
    s << "voxel grid: voxel size " << voxel_size_m << " m gives " << cx << " x " << cy << " x "
      << cz << " voxels over box " << boxString(box) << ", too many";
    throw InputError(s.str());
  }
  return GridGeometry(box.min, voxel_size_m,
                      Vec3i(static_cast<int>(cx), static_cast<int>(cy), static_cast<int>(cz)));
}

GridGeometry GridGeometry::fromCellsLongestAxis(const Aabb& box, int cells) {
  requireBox(box);
  if (cells < 1)
    throw InputError("voxel grid: cells along the longest axis " + std::to_string(cells) +
                     " is not a positive integer");
  const double longest = box.extent().maxCoeff();
  if (!(longest > 0.0))
    throw InputError("voxel grid: box " + boxString(box) + " has zero extent on every axis");
  return fromVoxelSize(box, longest / cells);
}

GridGeometry::GridGeometry(const Vec3& origin_world, double voxel_size_m, const Vec3i& dims)
    : origin_(origin_world), h_(voxel_size_m), dims_(dims), count_(0) {
  if (!(h_ > 0.0) || !std::isfinite(h_) || !origin_.allFinite())
    throw InputError("voxel grid: voxel size and origin must be finite and the size positive");
  if ((dims_.array() < 1).any()) throw InputError("voxel grid: " + dimsString() + " voxels");
  std::int64_t worst = 0;
  for (int a = 0; a < 3; ++a) worst += std::int64_t{dims_[a] - 1} * (dims_[a] - 1);
  if (worst > kMaxSquaredVoxelDistance)
    throw InputError("voxel grid: " + dimsString() +
                     " voxels is too large for exact float32 distances (the sum of (cells - 1)^2 "
                     "over the axes must stay below 2^24, e.g. 2365 cells per axis for a cube)");
  count_ = static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y()) *
           static_cast<std::size_t>(dims_.z());
}

Aabb GridGeometry::bounds() const {
  Aabb b;
  b.min = origin_;
  b.max = origin_ + dims_.cast<double>() * h_;
  return b;
}

std::string GridGeometry::dimsString() const {
  return std::to_string(dims_.x()) + " x " + std::to_string(dims_.y()) + " x " +
         std::to_string(dims_.z());
}

Vec3i GridGeometry::voxelContaining(const Vec3& p_world) const {
  const Vec3 q = toIndexSpace(p_world);
  Vec3i ijk;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(q[a]);
    // Clamp before converting so far-away points cannot overflow int.
    ijk[a] = static_cast<int>(std::clamp(f, -1.0, static_cast<double>(dims_[a])));
    if (ijk[a] == dims_[a] && q[a] <= dims_[a]) ijk[a] = dims_[a] - 1;  // on the max face
  }
  return ijk;
}

std::optional<std::size_t> GridGeometry::linearAt(const Vec3& p_world) const {
  Vec3i ijk = Vec3i::Zero();
  std::size_t id = 0;
  if (!locate(p_world, ijk, id)) return std::nullopt;
  return id;
}

Aabb GridGeometry::voxelBox(const Vec3i& ijk) const {
  Aabb b;
  b.min = origin_ + ijk.cast<double>() * h_;
  b.max = b.min + Vec3::Constant(h_);
  return b;
}

}  // namespace voxprm
