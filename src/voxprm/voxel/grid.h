#pragma once
// Dense voxel grid geometry: where voxels are in the world and how they are numbered.
// Index space (Vec3i ijk, linear indices) and world space (Vec3 p_world, metres) are kept apart:
// every conversion between them goes through this class.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "voxprm/core/types.h"

namespace voxprm {

/// Per-voxel flag bits shared by the voxel layer's passes (one byte per voxel).
inline constexpr std::uint8_t kVoxelOccupied = 1;  ///< touched by a triangle, filled, or border
inline constexpr std::uint8_t kVoxelMedial = 2;    ///< a local maximum of the distance field
inline constexpr std::uint8_t kVoxelVisited = 4;  ///< scratch bit of the flood fill (cleared after)

/// Largest squared voxel distance any grid may produce: distances are computed in float32,
/// which is exact for integers below 2^24.
inline constexpr std::int64_t kMaxSquaredVoxelDistance = (std::int64_t{1} << 24) - 1;

/// The geometry of a dense grid of cubic voxels of edge h over a box.
///
/// Voxel (i, j, k) covers [origin + (i, j, k) h, origin + (i+1, j+1, k+1) h] (closed) and its
/// centre is origin + (i + 0.5, j + 0.5, k + 0.5) h. The linear index is i + nx (j + ny k)
/// (x fastest, then y, then z). The grid covers the requested box: dims = ceil(extent / h) per
/// axis (with a 1e-9 voxel tolerance, so an extent that is a whole number of voxels up to
/// rounding adds no extra layer), at least 1; the covered box bounds() may reach past the
/// requested box's max by less than one voxel.
class GridGeometry {
 public:
  /// A grid of voxels of edge voxel_size_m over box.
  /// @throws InputError when the box is empty or not finite, voxel_size_m is not a positive
  ///         finite number, or the grid is too large (see GridGeometry(origin, h, dims)).
  [[nodiscard]] static GridGeometry fromVoxelSize(const Aabb& box, double voxel_size_m);
  /// A grid with `cells` voxels along the box's longest axis (h = longest extent / cells).
  /// @throws InputError when cells < 1, the box is empty, flat in every axis, or not finite.
  [[nodiscard]] static GridGeometry fromCellsLongestAxis(const Aabb& box, int cells);

  /// @throws InputError when h is not positive and finite, a dimension is < 1, or the largest
  ///         squared voxel distance sum((dims - 1)^2) exceeds kMaxSquaredVoxelDistance.
  GridGeometry(const Vec3& origin_world, double voxel_size_m, const Vec3i& dims);

  /// World position of the grid's min corner (metres).
  [[nodiscard]] const Vec3& origin() const { return origin_; }
  /// Voxel edge h (metres).
  [[nodiscard]] double voxelSize() const { return h_; }
  /// Voxels per axis (nx, ny, nz).
  [[nodiscard]] const Vec3i& dims() const { return dims_; }
  [[nodiscard]] std::size_t voxelCount() const { return count_; }
  /// Linear-index step of one voxel along y (nx) and along z (nx ny).
  [[nodiscard]] std::size_t strideY() const { return static_cast<std::size_t>(dims_.x()); }
  [[nodiscard]] std::size_t strideZ() const {
    return static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y());
  }
  /// The box the voxels cover: [origin, origin + dims h].
  [[nodiscard]] Aabb bounds() const;
  /// "nx x ny x nz".
  [[nodiscard]] std::string dimsString() const;

  /// True when ijk is a voxel of the grid.
  [[nodiscard]] bool contains(const Vec3i& ijk) const {
    return (ijk.array() >= 0).all() && (ijk.array() < dims_.array()).all();
  }
  /// @pre contains(ijk)
  [[nodiscard]] std::size_t linear(const Vec3i& ijk) const {
    return static_cast<std::size_t>(ijk.x()) +
           strideY() * (static_cast<std::size_t>(ijk.y()) +
                        static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(ijk.z()));
  }
  /// @pre linear_index < voxelCount()
  [[nodiscard]] Vec3i voxel(std::size_t linear_index) const {
    const auto nx = static_cast<std::size_t>(dims_.x()), ny = static_cast<std::size_t>(dims_.y());
    return {static_cast<int>(linear_index % nx), static_cast<int>((linear_index / nx) % ny),
            static_cast<int>(linear_index / (nx * ny))};
  }
  /// Continuous index-space coordinates of a world point: (p_world - origin) / h. Voxel ijk
  /// spans [ijk, ijk + 1] in these coordinates.
  [[nodiscard]] Vec3 toIndexSpace(const Vec3& p_world) const { return (p_world - origin_) / h_; }
  /// The voxel whose half-open cell [ijk, ijk + 1) contains p_world (may be outside the grid;
  /// a point on the covered box's max face maps to the last voxel).
  [[nodiscard]] Vec3i voxelContaining(const Vec3& p_world) const;
  /// Linear index of the voxel containing p_world, nullopt when p_world is outside bounds().
  [[nodiscard]] std::optional<std::size_t> linearAt(const Vec3& p_world) const;
  /// linearAt with the voxel's indices too, inline for hot lookups: false when p_world is
  /// outside bounds() (or not finite), else ijk (= voxelContaining) and its linear index are
  /// set.
  [[nodiscard]] bool locate(const Vec3& p_world, Vec3i& ijk, std::size_t& linear_index) const {
    const Vec3 q = toIndexSpace(p_world);
    for (int a = 0; a < 3; ++a) {
      // Written so that NaN fails too; the max face belongs to the last voxel (voxelContaining).
      if (!(q[a] >= 0.0 && q[a] <= static_cast<double>(dims_[a]))) return false;
      ijk[a] = std::min(static_cast<int>(q[a]), dims_[a] - 1);
    }
    linear_index = linear(ijk);
    return true;
  }
  /// Centre of voxel ijk in world space (ijk may be outside the grid).
  [[nodiscard]] Vec3 centre(const Vec3i& ijk) const {
    return origin_ + (ijk.cast<double>().array() + 0.5).matrix() * h_;
  }
  [[nodiscard]] Vec3 centre(std::size_t linear_index) const { return centre(voxel(linear_index)); }
  /// The closed box of voxel ijk in world space.
  [[nodiscard]] Aabb voxelBox(const Vec3i& ijk) const;

  friend bool operator==(const GridGeometry&, const GridGeometry&) = default;

 private:
  Vec3 origin_;
  double h_;
  Vec3i dims_;
  std::size_t count_;
};

}  // namespace voxprm
