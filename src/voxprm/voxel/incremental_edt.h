#pragma once
// An exact squared Euclidean distance field over a fixed-size box of voxels whose sites (the
// occupied voxels) change over time, and which can move (a rolling window: circular storage, no
// voxel copied). After update(), every voxel's value equals, exactly, what a from-scratch
// transform of the current sites gives; the work follows the values that change (rows of changed
// sites, then the parts of columns and lines their changes reach), not the grid. The method and
// its proof open incremental_edt.cpp.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/voxel/distance.h"

namespace voxprm {

/// "No site in reach": the value of every voxel of a box without sites (and no truncation).
inline constexpr std::uint32_t kNoSiteSquared = 0xFFFFFFFFu;

struct IncrementalEdtOptions {
  /// 0: exact distances. T > 0: values are min(d^2, T^2), exact too, and a change propagates
  /// no further than T voxels, which bounds the work of an update.
  std::uint32_t truncation{0};
  /// Whether everything outside the box counts as a site (an unknown outside treated as
  /// occupied); otherwise the outside is empty space.
  bool outside_is_site{false};
  /// The y and z passes' recomputed lines (whole, their end runs, their windows) by the
  /// AVX-512 envelope (LineEnvelopes) where the CPU has it and there is no outside of sites: the
  /// same values; false keeps the scalar envelope (tests compare the two).
  bool simd{true};
};

/// The field lives in physical storage: voxel (i, j, k) of the box's logical coordinates
/// (0 <= i < nx, ...) is stored at physical (i + o_x mod n_x, ...), linear index
/// px + nx (py + ny pz), where o is the window's offset. shift() moves the box through the world
/// by changing o; a voxel of the world keeps its physical slot while it stays in the box.
class IncrementalEdt {
 public:
  /// An empty box (no sites). @pre 1 <= n_a <= 4096 per axis, nx ny nz < 2^32
  explicit IncrementalEdt(const Vec3i& dims, IncrementalEdtOptions options = {});

  [[nodiscard]] const Vec3i& dims() const { return dims_; }
  [[nodiscard]] const Vec3i& offset() const { return offset_; }
  [[nodiscard]] const IncrementalEdtOptions& options() const { return options_; }
  /// The physical linear index of logical voxel `v`. @pre 0 <= v < dims
  [[nodiscard]] std::uint32_t physical(const Vec3i& v) const;
  /// The logical coordinates of physical linear index `p`.
  [[nodiscard]] Vec3i logical(std::uint32_t p) const;

  /// Makes logical voxel `v` a site or not; takes effect at the next update().
  void setSite(const Vec3i& v, bool site);
  [[nodiscard]] bool site(const Vec3i& v) const { return sites_[physical(v)] != 0; }
  [[nodiscard]] bool siteAt(std::uint32_t p) const { return sites_[p] != 0; }
  /// The number of sites in the box.
  [[nodiscard]] std::size_t siteCount() const { return site_count_; }

  /// Moves the box by `by` voxels through the world: the voxel at logical v afterwards is the
  /// one that was at v + by. The slabs that leave the box are dropped; the slabs that enter take
  /// their place in the same physical slots, with site = `entering_site` (unknown space as
  /// occupied or free). Takes effect at the next update().
  /// @return the physical slots that entered (each once), for a map that shares the layout
  std::vector<std::uint32_t> shift(const Vec3i& by, bool entering_site);

  /// Brings the field up to date with every setSite and shift since the last update.
  /// @return the physical indices of the voxels whose value changed, plus every voxel that
  ///         entered the box (each once, in no particular order); valid until the next call.
  const std::vector<std::uint32_t>& update();

  /// The squared distance, in voxel units, from logical voxel v to its nearest site
  /// (min(d^2, T^2) with truncation; kNoSiteSquared when the box has no site and no truncation).
  [[nodiscard]] std::uint32_t squared(const Vec3i& v) const { return d_[physical(v)]; }
  /// The same by physical index.
  [[nodiscard]] std::uint32_t squaredAt(std::uint32_t p) const { return d_[p]; }
  /// The whole field by physical index (squaredAt(p) is squaredData()[p]).
  [[nodiscard]] const std::uint32_t* squaredData() const { return d_.data(); }
  /// The whole field in logical order (index i + nx (j + ny k)): for tests and output.
  [[nodiscard]] std::vector<std::uint32_t> logicalField() const;

  /// The last update()'s work: lines each pass recomputed (x rows whole or over the span of
  /// their changed sites, y columns and z lines whole), lines it updated in part from their
  /// changed inputs, and the values those partial updates read.
  struct Work {
    std::uint64_t x_lines{0}, y_lines{0}, z_lines{0};
    std::uint64_t y_partial{0}, z_partial{0};
    std::uint64_t partial_reads{0};
    /// Lines of the passes along the axes the box moved along that recomputed only their ends.
    std::uint64_t end_lines{0};
    /// Lines of the y and z passes updated in part that recomputed a window of their outputs
    /// (raised inputs that held the envelope there).
    std::uint64_t y_windows{0}, z_windows{0};
  };
  [[nodiscard]] const Work& lastWork() const { return work_; }
  /// Bytes of storage per voxel (sites, two intermediate passes, the field).
  static constexpr std::size_t kBytesPerVoxel = 1 + 4 + 4 + 4;

 private:
  struct Scratch;
  void markAll(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list);
  static void mark(std::vector<std::uint8_t>& marks, std::vector<std::uint32_t>& list,
                   std::uint32_t line);
  void markChanged(std::uint32_t p);

  Vec3i dims_;
  Vec3i offset_{0, 0, 0};
  IncrementalEdtOptions options_;
  std::uint32_t clip_;  // T^2, or kNoSiteSquared
  std::vector<std::uint8_t> sites_;
  std::size_t site_count_{0};
  std::vector<std::uint32_t> g1_, g2_, d_;  // after the x pass, the y pass, the z pass
  // Lines to recompute per pass: x rows by (py, pz), y columns by (px, pz), z lines by (px, py).
  // x rows are recomputed whole, or with truncation over their span (xspan_); y columns and
  // z lines whole when marked (a shift, an entering slab), else from the list of their input
  // values that changed.
  std::vector<std::uint8_t> xmark_, ymark_, zmark_;
  // Per x row marked by setSite: the span of logical x its site changes took (lo > hi: none).
  static constexpr std::uint16_t kNoSpan = 0xFFFF;
  std::vector<std::uint16_t> xspan_lo_, xspan_hi_;
  bool x_moved_{false};  // a shift along x since the last update
  std::vector<std::uint32_t> xlist_, ylist_, zlist_;
  struct Change {
    std::uint32_t line;  ///< the y column or z line
    std::uint32_t q;     ///< logical position along it
    std::uint32_t old;   ///< the input value before this update
  };
  std::vector<Change> ychanges_, zchanges_;
  struct Window {
    std::uint32_t line;  ///< the y column or z line
    int lo, hi;          ///< logical outputs [lo, hi) to recompute
  };
  std::vector<Change> sorted_;              // the counting sort's output, kept
  std::vector<std::uint32_t> bucket_;       // its per-line counts
  std::vector<std::uint8_t> changed_mark_;  // changed_stamp_: in changed_ this update
  std::uint8_t changed_stamp_{0};
  std::vector<std::uint32_t> changed_;
  std::vector<std::uint32_t> entered_;  // physical slots that entered since the last update
  // Per axis, for shifts without a whole-line recompute (truncation, no outside of sites): since
  // the last update, whether the box moved along it, and how many logical positions at its low
  // and high ends hold inputs that may differ from those the stored outputs were computed from.
  bool ends_ok_{false};
  bool shifted_[3]{false, false, false};
  int in_lo_[3]{0, 0, 0}, in_hi_[3]{0, 0, 0};
  Work work_;
  std::unique_ptr<detail::LineEnvelopes> simd_env_;  // the AVX-512 envelope; null: scalar
  std::vector<float> simd_block_;
};

}  // namespace voxprm
