#pragma once
// PNG images of voxel map slices: distance to obstacles as a heat map with a colour bar in
// metres, obstacles grey, medial voxels white.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "voxprm/voxel/voxel_field.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

/// The axis a slice is perpendicular to.
enum class SliceAxis { x, y, z };

using Rgb = std::array<std::uint8_t, 3>;
inline constexpr Rgb kObstacleRgb{90, 90, 90};
inline constexpr Rgb kMedialRgb{255, 255, 255};
inline constexpr Rgb kBackgroundRgb{0, 0, 0};
/// Never observed (a sensor map's unknown voxels).
inline constexpr Rgb kUnknownRgb{40, 20, 50};

/// Heat-map colour of t in [0, 1] (clamped): dark blue (0, next to obstacles) through
/// blue, green, yellow to red (1, the largest clearance).
[[nodiscard]] Rgb heatColour(double t);

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct SliceImage {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgb;
  /// Where the slice is drawn: voxel (u, v) of the slice (u, v as in renderSlice) fills the
  /// square of side voxel_px at column slice_x + u voxel_px, row slice_y + (rows - 1 - v)
  /// voxel_px (v grows upwards).
  int slice_x{0}, slice_y{0}, voxel_px{1}, columns{0}, rows{0};

  [[nodiscard]] Rgb pixel(int x, int y) const {
    const std::size_t at = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[at], rgb[at + 1], rgb[at + 2]};
  }
  /// The pixel at the centre of slice voxel (u, v).
  [[nodiscard]] Rgb voxelPixel(int u, int v) const {
    return pixel(slice_x + u * voxel_px + voxel_px / 2,
                 slice_y + (rows - 1 - v) * voxel_px + voxel_px / 2);
  }
};

/// Renders the slice of `map` perpendicular to `axis` at voxel index `index` along it. The
/// slice's horizontal/vertical voxel axes (u, v) are (i, j) for a z slice, (i, k) for y, and
/// (j, k) for x. Free voxels are coloured heatColour(distance / max_clearance), occupied ones
/// kObstacleRgb, medial ones kMedialRgb. Voxels are drawn as squares of an integer number of
/// pixels (so that the slice is at least about 512 pixels across), with a colour bar on the
/// right labelled 0, half and the largest clearance in metres, and swatches for obstacles and
/// medial voxels. @throws InputError when index is outside the grid along axis.
[[nodiscard]] SliceImage renderSlice(const VoxelMap& map, SliceAxis axis, int index);

/// The same for any voxel field (a sensor map's window): colours as above, the heat map over
/// [0, max_clearance] (metres), and voxels for which `unknown` (when given) is true drawn
/// kUnknownRgb, with a swatch for them under the colour bar. Unknown takes precedence over
/// occupied, occupied over medial.
[[nodiscard]] SliceImage renderSlice(const VoxelField& field, SliceAxis axis, int index,
                                     double max_clearance,
                                     const std::function<bool(std::size_t)>& unknown = {});

/// The PNG file bytes of an image (8-bit RGB, no interlace).
[[nodiscard]] std::string encodePng(const SliceImage& image);

/// Writes `<dir>/<stem>_slice_{x,y,z}.png`: one slice per axis through the voxel containing
/// `at_world`, or through the middle of the grid when it is not given (or outside the grid).
/// Creates `dir` when missing. @return the files written. @throws InputError when a file
/// cannot be written.
std::vector<std::filesystem::path> writeSlicePngs(const VoxelMap& map,
                                                  const std::filesystem::path& dir,
                                                  const std::string& stem,
                                                  const std::optional<Vec3>& at_world = {});

}  // namespace voxprm
