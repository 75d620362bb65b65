#pragma once
// What the samplers, the clearance certificate and the planner read from a voxel map of the
// workspace, whatever stores it: the grid (point <-> voxel), occupancy, the distance field, the
// medial voxels and the medial distance, counts, and candidate lists (select). The dense
// VoxelMap is one implementation; a rolling window that follows a sensor, or a sparse map of a
// large world, can stand in without the planner knowing which.
//
// Voxels are named by the linear index of grid() (i + nx (j + ny k)); an implementation that
// stores them otherwise (circular offsets, hashed blocks) maps that index to its storage.
// Distances are in metres, from a voxel's centre to the centre of the nearest occupied voxel
// (0 for an occupied voxel, +inf when nothing is occupied). Implementations are immutable while
// they are read, and every const member may be called from several threads at once.
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "voxprm/core/types.h"
#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/grid.h"

namespace voxprm {

/// Selection criteria of VoxelField::select; all given criteria must hold.
struct VoxelQuery {
  bool free_only{true};  ///< skip occupied voxels
  bool medial_only{false};
  /// Closed clearance range (metres).
  double min_clearance_m{-std::numeric_limits<double>::infinity()};
  double max_clearance_m{std::numeric_limits<double>::infinity()};
  /// Only voxels within this distance (metres) of the medial voxels. @pre the map was built
  /// with medial_distance when finite.
  double max_medial_distance_m{std::numeric_limits<double>::infinity()};
  /// Only voxels whose centre lies in this closed world box.
  std::optional<Aabb> box_world;
};

/// The local shape of free space about a voxel, from the distance field (see passageFrame).
struct PassageFrame {
  /// Columns: unit eigenvectors of the structure tensor, strongest first. Across a slot between
  /// two walls the first is the walls' normal; along a tube the third is the tube's axis.
  Eigen::Matrix3d axes{Eigen::Matrix3d::Identity()};
  /// The tensor's eigenvalues, descending, in [0, 1] for an exact field (|gradient| <= 1). A
  /// slot gives about (1, 0, 0), a tube (1/2, 1/2, 0); from the walls of a one-voxel passage
  /// (see passageFrame) smaller values of the same pattern: about (0.22, 0, 0) and
  /// (1/12, 1/12, 0). Compare strengths with each other, not across frames.
  Vec3 strength{Vec3::Zero()};
  /// False for an occupied voxel, and when neither a gradient could be taken nor the
  /// 26-neighbourhood has some (not all) voxels occupied.
  bool valid{false};
};

class VoxelField {
 public:
  virtual ~VoxelField() = default;

  [[nodiscard]] virtual const GridGeometry& grid() const = 0;
  [[nodiscard]] double voxelSize() const { return grid().voxelSize(); }
  [[nodiscard]] virtual Metric metric() const = 0;
  /// The medial axis' relaxation factor the medial voxels were marked with (0..26).
  [[nodiscard]] virtual int relaxation() const = 0;

  /// @pre id < grid().voxelCount() for these per-voxel reads
  [[nodiscard]] virtual bool occupied(std::size_t id) const = 0;
  [[nodiscard]] virtual bool medial(std::size_t id) const = 0;
  /// Distance (metres) from voxel id's centre to the nearest occupied voxel's centre.
  [[nodiscard]] virtual double voxelDistance(std::size_t id) const = 0;
  /// Whether the distance from the medial voxels is kept (voxelMedialDistance).
  [[nodiscard]] virtual bool hasMedialDistance() const = 0;
  /// Distance (metres) from voxel id's centre to the nearest medial voxel's (+inf when there
  /// is none); straight-line, obstacles not considered. @pre hasMedialDistance()
  [[nodiscard]] virtual double voxelMedialDistance(std::size_t id) const = 0;
  [[nodiscard]] virtual std::size_t freeVoxelCount() const = 0;
  [[nodiscard]] virtual std::size_t medialVoxelCount() const = 0;

  /// Linear indices (ascending) of the voxels meeting every criterion.
  /// @pre hasMedialDistance() when query.max_medial_distance_m is finite
  [[nodiscard]] virtual std::vector<std::size_t> select(const VoxelQuery& query) const = 0;
  /// Linear indices (ascending) of the medial voxels: select with medial_only.
  [[nodiscard]] std::vector<std::size_t> medialVoxels() const;

  /// Distance (metres) of the voxel containing p_world; 0 outside the grid (outside counts as
  /// obstacle).
  [[nodiscard]] double clearanceAt(const Vec3& p_world) const;
  /// Distance from the medial voxels of the voxel containing p_world; +inf outside the grid.
  /// @pre hasMedialDistance()
  [[nodiscard]] double medialDistanceAt(const Vec3& p_world) const;
  /// Occupancy of the voxel containing p_world; true outside the grid.
  [[nodiscard]] bool occupiedAt(const Vec3& p_world) const;

  /// The structure tensor of the distance field about free voxel `id`: the mean of g g^T over
  /// the free voxels of a 3x3x3 stencil of spacing `spacing` voxels around it, g the distance
  /// gradient by central differences (voxel units, so |g| <= 1), skipping voxels whose
  /// differences leave the grid. Where that tensor is weak (trace < 0.05: inside a passage one
  /// voxel wide every difference meets walls on both sides) the frame comes instead from the
  /// occupied voxels of the 26-neighbourhood: the anisotropic part of the mean of u u^T over
  /// their unit directions u, shifted so that its weakest eigenvalue is 0. O(27 x 6) reads and a
  /// 3x3 eigen-decomposition.
  /// @pre id < voxel count, spacing >= 1
  [[nodiscard]] virtual PassageFrame passageFrame(std::size_t id, int spacing) const;
};

}  // namespace voxprm
