#pragma once
// A map built from range scans in a window that moves with the sensor: clamped log-odds
// occupancy with free-space clearing along every ray, and the window's exact distance field
// kept up to date incrementally.
//
// Geometry. A fixed world lattice: lattice voxel (I, J, K) is the cell origin + [I, I+1) h x
// [J, J+1) h x [K, K+1) h. The window holds the lattice voxels lo + [0, n) per axis; moving the
// window changes lo by whole voxels, so a world point's lattice voxel never changes and world
// <-> voxel conversion is exact across moves. Storage is circular (IncrementalEdt's layout): a
// move by m voxels resets the m slabs that leave (they come back unknown) and copies nothing.
//
// Occupancy (as OctoMap, Hornung et al., Autonomous Robots 2013, with its defaults): each voxel
// holds the log-odds of being occupied, or unknown (never observed). A scan's rays are walked
// voxel by voxel (ray_walk.h); the end voxel of a ray that hit gains `hit`, every voxel it passed
// loses `miss` (a voxel that is both in one scan counts as a hit, as OctoMap's insertPointCloud
// does); values are clamped to [clamp_min, clamp_max], so that an obstacle that moves away is
// cleared after a bounded number of scans through its old place. Rays longer than max_range
// clear up to max_range and do not hit. A voxel is occupied when its log-odds exceed
// `occupied_above`. The distance field's sites are the occupied voxels, and the unknown ones too
// when `unknown_is_occupied`.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/voxel/grid.h"
#include "voxprm/voxel/incremental_edt.h"
#include "voxprm/voxel/voxel_field.h"

namespace voxprm {

/// log(p / (1 - p)).
[[nodiscard]] inline float logOdds(double p) { return static_cast<float>(std::log(p / (1 - p))); }

struct RollingMapConfig {
  Vec3i dims{128, 128, 64};  ///< window voxels per axis
  double voxel_size{1.0};    ///< h, in the world's units
  Vec3 lattice_origin{Vec3::Zero()};
  // OctoMap's defaults (octomap::OccupancyOcTreeBase): hit 0.7, miss 0.4, clamping 0.1192 and
  // 0.971, occupancy threshold 0.5.
  float hit{logOdds(0.7)};
  float miss{logOdds(0.4)};  ///< negative
  float clamp_min{logOdds(0.1192)};
  float clamp_max{logOdds(0.971)};
  float occupied_above{0.0f};
  double min_range{0.0};  ///< points nearer the sensor are dropped (the robot itself)
  double max_range{std::numeric_limits<double>::infinity()};
  bool unknown_is_occupied{false};
  std::uint32_t truncation{0};  ///< of the distance field, in voxels (0: exact everywhere)
  /// The medial axis' relaxation factor (0..26; see medial.h's markMedial).
  int relaxation{2};
  /// Keep the distance from the medial voxels too (a second incremental field).
  bool medial_distance{false};
};

/// What one scan did.
struct ScanStats {
  std::uint64_t points{0};
  std::uint64_t dropped_near{0};     ///< nearer than min_range
  std::uint64_t dropped_invalid{0};  ///< a NaN or infinite coordinate
  std::uint64_t max_range_rays{0};   ///< longer than max_range: cleared, no hit
  std::uint64_t hit_voxels{0};       ///< distinct voxels hit in the window
  std::uint64_t free_voxels{0};      ///< distinct voxels passed (and not hit)
  std::uint64_t cells_walked{0};     ///< voxels visited by the ray walks
  std::uint64_t site_changes{0};     ///< voxels that became or stopped being sites
};

/// Also a VoxelField (the samplers' and the certificate's view): its grid() is the window at
/// its current place, voxel ids are the window's logical linear indices, an obstacle is a site
/// (occupied, or unknown when unknown_is_occupied), distances are sqrt(d^2) h in float as
/// VoxelMap's (min(d, T) h with truncation). Read it between updates, not during one.
class RollingMap final : public VoxelField {
 public:
  /// A window of unknown voxels centred on `centre_world`. @pre config.voxel_size > 0
  RollingMap(const RollingMapConfig& config, const Vec3& centre_world);

  [[nodiscard]] const RollingMapConfig& config() const { return config_; }
  [[nodiscard]] const Vec3i& dims() const { return config_.dims; }
  /// The lattice voxel holding `p_world` (floor((p - origin) / h)).
  [[nodiscard]] Vec3i latticeVoxel(const Vec3& p_world) const;
  /// The centre of lattice voxel `c`.
  [[nodiscard]] Vec3 centre(const Vec3i& c) const;
  /// The lattice voxel of the window's logical voxel 0.
  [[nodiscard]] const Vec3i& windowLow() const { return lo_; }
  /// Whether lattice voxel `c` is in the window.
  [[nodiscard]] bool inWindow(const Vec3i& c) const;

  /// Moves the window so that `centre_world`'s voxel is at logical n / 2 (per axis). The slabs
  /// that leave are dropped and come back unknown. @return the move, in voxels
  Vec3i moveTo(const Vec3& centre_world);
  /// moveTo(centre_world) when centre_world's voxel is more than `slack` voxels from the
  /// window's centre voxel on some axis, else nothing (a window that follows the sensor in
  /// steps of about slack voxels). @pre slack >= 0
  Vec3i moveTo(const Vec3& centre_world, int slack);

  /// Sets a voxel's log-odds directly (NaN: unknown), as a prior map or a test does.
  /// @pre inWindow(c)
  void setLogOdds(const Vec3i& c, float log_odds);

  /// Integrates one scan taken at `sensor` (T_world_sensor): points in the sensor frame.
  ScanStats integrate(const Pose& sensor, std::span<const Vec3> points_sensor);

  /// Brings the distance field, the medial voxels and (when kept) the distance from them up to
  /// date. The medial flag of a voxel depends on its distance and its 26 neighbours', so it is
  /// recomputed for the voxels whose distance changed, their neighbours, and after a move the
  /// voxels of the window's new faces (whose outside neighbours changed).
  /// @return the physical slots whose distance changed (and every slot that entered)
  const std::vector<std::uint32_t>& updateDistance();
  /// A medial voxel, as of the last updateDistance(). @pre inWindow(c)
  [[nodiscard]] bool medialCell(const Vec3i& c) const { return medial_[slot(c)] != 0; }
  [[nodiscard]] std::size_t medialVoxelCount() const override { return medial_count_; }
  /// Squared distance in voxels to the nearest medial voxel (kNoSiteSquared when none).
  /// @pre config().medial_distance and inWindow(c)
  [[nodiscard]] std::uint32_t squaredMedialDistance(const Vec3i& c) const {
    return medial_edt_->squared(c - lo_);
  }

  /// Unknown (never observed since it entered the window). @pre inWindow(c)
  [[nodiscard]] bool unknown(const Vec3i& c) const { return std::isnan(odds_[slot(c)]); }
  /// Log-odds (NaN when unknown). @pre inWindow(c)
  [[nodiscard]] float logOddsAt(const Vec3i& c) const { return odds_[slot(c)]; }
  /// Observed occupied (log-odds above occupied_above). @pre inWindow(c)
  [[nodiscard]] bool occupiedCell(const Vec3i& c) const {
    return odds_[slot(c)] > config_.occupied_above;
  }
  /// Whether the distance field counts `c` as an obstacle. @pre inWindow(c)
  [[nodiscard]] bool site(const Vec3i& c) const { return edt_.site(c - lo_); }
  /// Squared distance in voxels to the nearest site, as of the last updateDistance().
  [[nodiscard]] std::uint32_t squaredDistance(const Vec3i& c) const {
    return edt_.squared(c - lo_);
  }
  [[nodiscard]] const IncrementalEdt& distanceField() const { return edt_; }
  // VoxelField, by the window's logical linear index.
  [[nodiscard]] const GridGeometry& grid() const override { return grid_; }
  [[nodiscard]] Metric metric() const override { return Metric::euclidean; }
  [[nodiscard]] int relaxation() const override { return config_.relaxation; }
  [[nodiscard]] bool occupied(std::size_t id) const override;
  [[nodiscard]] bool medial(std::size_t id) const override;
  [[nodiscard]] double voxelDistance(std::size_t id) const override;
  [[nodiscard]] bool hasMedialDistance() const override { return medial_edt_.has_value(); }
  [[nodiscard]] double voxelMedialDistance(std::size_t id) const override;
  [[nodiscard]] std::size_t freeVoxelCount() const override;
  [[nodiscard]] std::vector<std::size_t> select(const VoxelQuery& query) const override;

  /// Bytes of storage per voxel: the log-odds, a scan mark, the medial flag and the distance
  /// field's (twice with the medial distance).
  [[nodiscard]] std::size_t bytesPerVoxel() const {
    return 4 + 1 + 1 + IncrementalEdt::kBytesPerVoxel * (medial_edt_ ? 2 : 1);
  }

 private:
  [[nodiscard]] std::uint32_t slot(const Vec3i& c) const { return edt_.physical(c - lo_); }
  /// The physical slot of logical linear index id.
  [[nodiscard]] std::uint32_t slotOf(std::size_t id) const;
  /// sqrt(d^2) h as distanceTransform writes it (float), +inf for no site.
  [[nodiscard]] double metres(std::uint32_t squared) const;
  [[nodiscard]] bool siteOf(float odds) const {
    return std::isnan(odds) ? config_.unknown_is_occupied : odds > config_.occupied_above;
  }

  /// f(u) for each of logical voxel v's 26 neighbours inside the window.
  template <class F>
  void forEachNeighbour(const Vec3i& v, F&& f) const;
  /// Whether logical voxel v is a relaxed local maximum of the distance field.
  [[nodiscard]] bool medialAt(const Vec3i& v) const;
  /// updateDistance's re-test of the medial flags by chunks of 16 voxels of a physical row,
  /// for many changes (`changed`: the field's changed slots).
  void retestChunks(const std::vector<std::uint32_t>& changed);
  /// Sets the medial flag of physical slot q (logical u), keeping the count and the medial
  /// field's sites.
  void setMedial(std::uint32_t q, const Vec3i& u, std::uint8_t m);

  RollingMapConfig config_;
  Vec3i lo_;
  GridGeometry grid_;
  IncrementalEdt edt_;
  std::optional<IncrementalEdt> medial_edt_;
  std::vector<std::uint8_t> medial_;  // physical layout
  std::size_t medial_count_{0};
  std::vector<std::uint32_t> face_slots_;  // the window's new faces after moves (physical)
  std::vector<float> odds_;                // physical layout, NaN = unknown
  std::vector<std::uint8_t> mark_;         // per scan: 1 passed, 2 hit; bit 4 updateDistance's
  std::vector<std::uint32_t> hits_;        // integrate: the slots of the scan's hits
  // updateDistance's listed voxels to re-test: physical slots and logical coordinates.
  std::vector<std::uint32_t> retest_;
  std::vector<Vec3i> retest_at_;
  // retestChunks' marks: a bit per chunk of 16 voxels of each physical row, before and after
  // the dilation over the neighbour rows.
  std::vector<std::uint64_t> chunk_marks_, chunk_dilated_;
};

}  // namespace voxprm
