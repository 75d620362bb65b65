#pragma once
// Distance transforms of voxel grids: exact Euclidean (Felzenszwalb-Huttenlocher) and exact
// chessboard (26-neighbour) distances, with the nearest-site index (feature transform).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "voxprm/core/types.h"

namespace voxprm {

/// The distance between voxel centres.
enum class Metric {
  euclidean,   ///< straight-line distance between centres
  chessboard,  ///< max(|di|, |dj|, |dk|): 26-neighbour steps, what a 26-neighbour BFS gives
};

/// "euclidean" / "chessboard".
[[nodiscard]] std::string_view metricName(Metric metric);
/// Parses metricName's output. @throws InputError "unknown metric '<name>' (expected
/// euclidean or chessboard)".
[[nodiscard]] Metric parseMetric(std::string_view name);

/// "No voxel" in a feature transform: the grid has no site.
inline constexpr std::uint32_t kNoVoxel = 0xFFFFFFFFu;

struct DistanceOptions {
  Metric metric{Metric::euclidean};
  /// Worker threads for the Euclidean transform (0 = all hardware threads). The chessboard
  /// transform is sequential. Results do not depend on the count.
  unsigned threads{0};
  /// Output squared distances in voxel units (an exact integer in float) instead of
  /// scale * distance.
  bool squared{false};
  /// Factor applied to the distance in voxel units (e.g. the voxel edge in metres).
  float scale{1.0f};
};

/// Distance from every voxel centre to the nearest site's centre, where a site is a voxel
/// with (flags[v] & site_bits) != 0. Sites get 0; when the grid has no site every voxel gets
/// +infinity (and kNoVoxel as its nearest site).
///
/// Euclidean: exact (squared distances are integers computed exactly; the distance is
/// sqrtf of that times scale), O(voxels), in place in `out` with per-thread scratch columns
/// only. Chessboard: exact two-pass chamfer, O(26 voxels), sequential.
/// @param dims grid dimensions (nx, ny, nz), linear index i + nx (j + ny k).
/// @param out one float per voxel, fully overwritten.
/// @param nearest empty, or one entry per voxel receiving the linear index of a nearest site
///        (ties broken deterministically).
/// @pre flags.size() == out.size() == nx ny nz < 2^32 when nearest is given; the largest
///      squared voxel distance is below 2^24 (GridGeometry guarantees it).
void distanceTransform(std::span<const std::uint8_t> flags, std::uint8_t site_bits,
                       const Vec3i& dims, const DistanceOptions& options, std::span<float> out,
                       std::span<std::uint32_t> nearest = {});

namespace detail {
/// The kernels of the Euclidean transform's passes, for tests and benchmarks; every one
/// gives the same distances and nearest sites. automatic: avx512 where the CPU has AVX-512 F, BW
/// and VL (checked at run time), else scalar.
enum class EdtKernel { automatic, scalar, avx512 };
/// Whether this build and CPU can run `kernel`.
[[nodiscard]] bool edtKernelAvailable(EdtKernel kernel);
/// distanceTransform with the given kernel, which must be available (InternalError if not).
void distanceTransformWith(EdtKernel kernel, std::span<const std::uint8_t> flags,
                           std::uint8_t site_bits, const Vec3i& dims,
                           const DistanceOptions& options, std::span<float> out,
                           std::span<std::uint32_t> nearest = {});

/// The y and z passes' lower envelope on up to 32 adjacent lines at once, with the AVX-512
/// kernel: line b's value q is block[q * step + b], a squared distance (an integer below 2^24
/// in float) or +inf (no site); each is replaced, in place, by min over q' of (q - q')^2 +
/// value(q'), exactly (+inf where the line has no finite value), the same as the transform's
/// passes. For callers that keep their own passes (IncrementalEdt). Only where
/// `available()`: an AVX-512 build and CPU.
class LineEnvelopes {
 public:
  static constexpr int kLines = 32;
  /// Scratch for lines of up to n values.
  explicit LineEnvelopes(int n);
  ~LineEnvelopes();
  LineEnvelopes(const LineEnvelopes&) = delete;
  LineEnvelopes& operator=(const LineEnvelopes&) = delete;
  [[nodiscard]] bool available() const { return impl_ != nullptr; }
  /// @pre available(), 1 <= n <= the constructor's n, 1 <= w <= kLines, step >= kLines
  void run(float* block, std::size_t step, int n, int w);

 private:
  struct Impl;
  int n_;
  std::unique_ptr<Impl> impl_;
};
}  // namespace detail

}  // namespace voxprm
