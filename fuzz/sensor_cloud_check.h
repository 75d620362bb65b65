#pragma once
// The checks the point cloud fuzz targets share (fuzz/sensor_*.cpp).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "voxprm/core/error.h"
#include "voxprm/sensor/point_cloud.h"

namespace voxprm::fuzz {

[[noreturn]] inline void fail(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", target, what.c_str());
  std::abort();
}

/// Whether n bytes at a and b are equal (memcmp, which must not see the null data of an empty
/// vector).
inline bool sameBytes(const void* a, const void* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n) == 0;
}

/// Parses `bytes` with a 64 MiB memory limit; returns the cloud, or none for an InputError.
/// Aborts when an invariant or the PLY round trip breaks.
inline std::optional<PointCloud> checkCloudReader(std::string_view bytes, PointCloudFormat format,
                                                  const char* target) {
  PointCloud cloud;
  try {
    cloud = parsePointCloud(bytes, format, "fuzz", std::uint64_t{64} << 20);
  } catch (const InputError&) {
    return std::nullopt;
  }
  for (const auto& p : cloud.points)
    if (!p.allFinite()) fail(target, "a non-finite point was returned");
  if (!cloud.intensity.empty() && cloud.intensity.size() != cloud.points.size())
    fail(target, "intensities do not match the points");
  const std::string ply = encodePointCloud(cloud, PointCloudFormat::ply);
  PointCloud again;
  try {
    again = parsePointCloud(ply, PointCloudFormat::ply, "fuzz-again.ply");
  } catch (const InputError& e) {
    fail(target, std::string("the written PLY does not read back: ") + e.what());
  }
  if (again.points.size() != cloud.points.size() ||
      again.intensity.size() != cloud.intensity.size() || again.skipped_no_return != 0 ||
      !sameBytes(again.points.data(), cloud.points.data(), cloud.points.size() * 12) ||
      !sameBytes(again.intensity.data(), cloud.intensity.data(), cloud.intensity.size() * 4))
    fail(target, "the PLY round trip changed the cloud");
  return cloud;
}

}  // namespace voxprm::fuzz
