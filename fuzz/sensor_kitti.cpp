// Fuzz target: KITTI .bin bytes -> parsePointCloud.
//
// InputError is an accepted outcome only for a size that is not a multiple of 16 or a record
// with an infinite coordinate; anything else aborts. Oracle: the cloud written back as KITTI
// (encodePointCloud) is exactly the input's records without those that have a NaN coordinate,
// and the skipped count is their number; the PLY round trip of sensor_ply holds too.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "sensor_cloud_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto cloud =
      voxprm::fuzz::checkCloudReader(bytes, voxprm::PointCloudFormat::kitti, "sensor_kitti");
  bool infinite = false;
  std::string kept;
  std::uint64_t nan_records = 0;
  for (std::size_t r = 0; r + 16 <= size && size % 16 == 0; r += 16) {
    float v[4];
    std::memcpy(v, data + r, 16);
    if (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2])) {
      ++nan_records;
      continue;
    }
    infinite = infinite || std::isinf(v[0]) || std::isinf(v[1]) || std::isinf(v[2]);
    kept.append(bytes.substr(r, 16));
  }
  const bool should_fail = size % 16 != 0 || infinite;
  if (cloud.has_value() == should_fail) voxprm::fuzz::fail("sensor_kitti", "wrong verdict");
  if (!cloud) return 0;
  if (cloud->skipped_no_return != nan_records)
    voxprm::fuzz::fail("sensor_kitti", "wrong no-return count");
  if (voxprm::encodePointCloud(*cloud, voxprm::PointCloudFormat::kitti) != kept)
    voxprm::fuzz::fail("sensor_kitti", "written records differ from the input's");
  return 0;
}
