#pragma once
// The voxel workspace: occupancy, distance to obstacles, medial voxels and the queries a
// voxel-guided sampler needs, built in one call from a world mesh and a box.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "voxprm/core/memory.h"
#include "voxprm/core/progress.h"
#include "voxprm/geometry/mesh.h"
#include "voxprm/voxel/distance.h"
#include "voxprm/voxel/grid.h"
#include "voxprm/voxel/huge_pages.h"
#include "voxprm/voxel/voxel_field.h"

namespace voxprm {

/// How to build a VoxelMap. Validated by buildVoxelMap (validate()).
struct VoxelConfig {
  /// Voxel edge in metres; when > 0 it is used and cells_longest_axis is ignored.
  double voxel_size_m{0.0};
  /// Voxels along the box's longest axis (used when voxel_size_m == 0).
  int cells_longest_axis{128};
  Metric metric{Metric::euclidean};
  /// Medial relaxation k in 0..26 (see markMedial).
  int relaxation{2};
  /// Fill closed shells (see fillSolid).
  bool fill_solid{true};
  /// Extra outside seeds for the solid fill (world points in free space).
  std::vector<Vec3> free_seeds_world{};
  /// Mark the grid's faces as obstacles (the report's stage two).
  bool border_as_obstacle{false};
  /// Keep the index of each voxel's nearest occupied voxel (+4 B per voxel).
  bool nearest_obstacle{false};
  /// Compute the distance from the medial voxels (+4 B per voxel).
  bool medial_distance{false};
  /// Worker threads, 0 = all hardware threads (at most maxThreads(), core/checks.h). Results do
  /// not depend on it.
  unsigned threads{0};
  /// Counts voxels x stages as the build goes (a progress bar on a terminal); not owned, may be
  /// null. Stages: voxelize, fill, distance, medial, and the medial distance when asked for, so
  /// the total is voxels x stageCount().
  Progress* progress{nullptr};
  /// The map is refused (InputError) when its buffers would need more than this.
  std::uint64_t memory_limit_bytes{kDefaultMemoryLimitBytes};

  /// @throws InputError in the shared form (core/checks.h) naming the field, e.g. "voxel config
  ///         relaxation: must be in 0..26, got 27": voxel_size_m negative or not finite,
  ///         cells_longest_axis < 1 (when voxel_size_m is 0), relaxation outside 0..26,
  ///         threads outside 0..maxThreads().
  void validate() const;
  /// Build stages counted by `progress`.
  [[nodiscard]] int stageCount() const { return medial_distance ? 5 : 4; }
  /// Bytes per voxel of the map's buffers: 1 (flags) + 4 (distance) + 4 per option.
  [[nodiscard]] std::uint64_t bytesPerVoxel() const;
};

/// What building the map did and cost. Times in seconds (wall clock), memory in bytes.
struct VoxelMapStats {
  std::size_t surface_voxels{0};  ///< occupied by triangle overlap
  std::size_t filled_voxels{0};   ///< occupied by the solid fill
  std::size_t border_voxels{0};   ///< occupied by border_as_obstacle (not already occupied)
  std::size_t occupied_voxels{0};
  std::size_t free_voxels{0};
  std::size_t medial_voxels{0};
  /// Largest distance of a voxel to an obstacle (metres), +inf when nothing is occupied.
  double max_clearance_m{0.0};
  double voxelize_s{0.0}, fill_s{0.0}, distance_s{0.0}, medial_s{0.0}, medial_distance_s{0.0},
      total_s{0.0};
  /// Bytes of the map's buffers (computed before allocating; also the peak of the build:
  /// every pass works in place, with per-thread scratch of a few cache lines per row).
  std::uint64_t buffer_bytes{0};
  /// The part of buffer_bytes each stage allocates: flags (voxelize), distance and
  /// nearest-obstacle (distance), medial distance. The medial stage allocates nothing.
  std::uint64_t flags_bytes{0}, distance_bytes{0}, nearest_bytes{0}, medial_distance_bytes{0};
};

/// A dense voxel map of a world: the VoxelField of one grid, one buffer per field. Buffers are
/// indexed by the grid's linear index (i + nx (j + ny k)); see GridGeometry for voxel boxes and
/// centres.
///
/// Distance: the Euclidean (or chessboard) distance in metres from each voxel's centre to the
/// centre of the nearest occupied voxel; occupied voxels have 0. The true clearance of a
/// voxel's centre to the obstacle surface lies within half a voxel diagonal of it. With no
/// occupied voxel every distance is +inf.
class VoxelMap final : public VoxelField {
 public:
  [[nodiscard]] const GridGeometry& grid() const override { return grid_; }
  [[nodiscard]] Metric metric() const override { return metric_; }
  [[nodiscard]] int relaxation() const override { return relaxation_; }
  [[nodiscard]] const VoxelMapStats& stats() const { return stats_; }

  /// One byte per voxel: kVoxelOccupied, kVoxelMedial bits.
  [[nodiscard]] std::span<const std::uint8_t> flags() const { return flags_; }
  /// Distance to the nearest occupied voxel (metres), one per voxel.
  [[nodiscard]] std::span<const float> distance() const { return distance_m_; }
  /// Distance to the nearest medial voxel (metres, same metric; +inf when there is none);
  /// empty unless built with medial_distance. Straight-line, obstacles not considered.
  [[nodiscard]] std::span<const float> medialDistance() const { return medial_distance_m_; }
  /// Linear index of a nearest occupied voxel (kNoVoxel when none); empty unless built with
  /// nearest_obstacle.
  [[nodiscard]] std::span<const std::uint32_t> nearestObstacle() const { return nearest_; }

  [[nodiscard]] bool occupied(std::size_t id) const override { return flags_[id] & kVoxelOccupied; }
  [[nodiscard]] bool medial(std::size_t id) const override { return flags_[id] & kVoxelMedial; }
  [[nodiscard]] double voxelDistance(std::size_t id) const override { return distance_m_[id]; }
  [[nodiscard]] bool hasMedialDistance() const override { return !medial_distance_m_.empty(); }
  [[nodiscard]] double voxelMedialDistance(std::size_t id) const override {
    return medial_distance_m_[id];
  }
  [[nodiscard]] std::size_t freeVoxelCount() const override { return stats_.free_voxels; }
  [[nodiscard]] std::size_t medialVoxelCount() const override { return stats_.medial_voxels; }
  /// VoxelField::passageFrame's method with the reads called directly.
  [[nodiscard]] PassageFrame passageFrame(std::size_t id, int spacing) const override;

  /// Linear indices (ascending) of the voxels meeting every criterion. O(voxels), or
  /// O(voxels in the box) with box_world.
  [[nodiscard]] std::vector<std::size_t> select(const VoxelQuery& query) const override;

  /// A map from fields saved earlier (a roadmap file): flags (kVoxelOccupied, kVoxelMedial),
  /// distance and, optionally, the medial distance (empty span: none). The stats' counts and
  /// max clearance are recomputed; build times and the nearest-obstacle field are absent.
  /// @pre flags.size() == distance.size() == grid.voxelCount(), medial_distance empty or the
  ///      same size (else InternalError)
  [[nodiscard]] static VoxelMap fromFields(const GridGeometry& grid, Metric metric, int relaxation,
                                           std::span<const std::uint8_t> flags,
                                           std::span<const float> distance_m,
                                           std::span<const float> medial_distance_m);

 private:
  friend VoxelMap buildVoxelMap(const TriangleMesh&, const Aabb&, const VoxelConfig&);
  explicit VoxelMap(GridGeometry grid) : grid_(std::move(grid)) {}

  GridGeometry grid_;
  Metric metric_{Metric::euclidean};
  int relaxation_{0};
  template <class T>
  using Buffer = std::vector<T, HugePageAllocator<T>>;
  Buffer<std::uint8_t> flags_;
  Buffer<float> distance_m_;
  Buffer<float> medial_distance_m_;
  Buffer<std::uint32_t> nearest_;
  VoxelMapStats stats_;
};

/// The bytes a map over `grid` built with `cfg` needs (its buffers).
[[nodiscard]] std::uint64_t voxelMapBytes(const GridGeometry& grid, const VoxelConfig& cfg);

/// The grid buildVoxelMap uses for `box` and `cfg` (by voxel_size_m or cells_longest_axis).
/// @throws InputError as GridGeometry's factories and VoxelConfig::validate.
[[nodiscard]] GridGeometry voxelGridFor(const Aabb& box, const VoxelConfig& cfg);

/// Voxelizes `world` over `box` (surface by exact triangle/box overlap, then the solid fill and
/// border if asked), computes the distance field, the medial voxels, and the optional fields.
/// @throws InputError for an invalid config or box, or when the map's buffers would exceed
///         cfg.memory_limit_bytes: "voxel map needs <bytes> (<nx> x <ny> x <nz> voxels at <b>
///         B per voxel), more than the memory limit of <limit>"; or when nearest_obstacle is
///         asked for a grid of 2^32 voxels or more.
[[nodiscard]] VoxelMap buildVoxelMap(const TriangleMesh& world, const Aabb& box,
                                     const VoxelConfig& cfg);

}  // namespace voxprm
