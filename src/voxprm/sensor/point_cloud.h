#pragma once
// Point clouds (range scans) from files, read by hand (docs/design.md says why not PCL):
//  - PLY: ASCII, binary little and big endian; the 'vertex' element's x, y, z (float or double)
//    and an optional 'intensity' (any scalar type); other properties and elements are skipped
//    (elements after 'vertex' are not read at all).
//  - PCD, as PCL writes it: DATA ascii, binary and binary_compressed (LZF, liblzf); FIELDS x y z
//    (TYPE F, COUNT 1) and an optional intensity (COUNT 1, any type); padding fields '_'.
//    VIEWPOINT must be the identity (the points are taken in the sensor frame; the sensor's pose
//    comes from the trajectory).
//  - KITTI .bin: float32 x, y, z, intensity records, little endian.
// A point with a NaN coordinate is a "no return" (as in PCL's organized clouds): it is skipped
// and counted. An infinite coordinate, or one beyond float's range, is an input error.
// Coordinates read as double are rounded to the nearest float.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/core/memory.h"
#include "voxprm/core/types.h"

namespace voxprm {

struct PointCloud {
  std::vector<Vec3f> points;
  std::vector<float> intensity;        ///< one per point, or empty when the file has none
  std::uint64_t skipped_no_return{0};  ///< points with a NaN coordinate, not in `points`
};

enum class PointCloudFormat { ply, pcd, kitti };

/// The format of `file` by its extension: .ply, .pcd, .bin (any case).
/// @throws InputError "cannot <action> point cloud file '<file>': unknown extension '<ext>'
///         (valid: .ply, .pcd, .bin)"
[[nodiscard]] PointCloudFormat pointCloudFormatOf(const std::filesystem::path& file,
                                                  const std::string& action = "read");

/// Reads a point cloud, choosing the format by the extension. The file's size and the points
/// its header declares are checked against `memory_limit_bytes` before they are allocated.
/// @throws InputError naming the file (and the line, for text) and the offending value.
[[nodiscard]] PointCloud readPointCloud(
    const std::filesystem::path& file, std::uint64_t memory_limit_bytes = kDefaultMemoryLimitBytes);

/// Parses a point cloud from bytes in memory; `name` stands for the file name in messages.
[[nodiscard]] PointCloud parsePointCloud(
    std::string_view bytes, PointCloudFormat format, const std::string& name,
    std::uint64_t memory_limit_bytes = kDefaultMemoryLimitBytes);

/// The bytes of `cloud` as a binary little-endian PLY (float x y z [intensity]) or a KITTI .bin
/// (intensity 0 when the cloud has none). @pre format != pcd; intensity empty or one per point
[[nodiscard]] std::string encodePointCloud(const PointCloud& cloud, PointCloudFormat format);

/// Writes `cloud` atomically (core/file_io.h writeFileAtomic) as .ply (binary little endian) or
/// .bin (KITTI), by the extension. @throws InputError for another extension or a failed write.
void writePointCloud(const std::filesystem::path& file, const PointCloud& cloud);

}  // namespace voxprm
