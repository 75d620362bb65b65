// Fuzz target: PCD bytes -> parsePointCloud (the hand-written PCD reader: ascii, binary and
// binary_compressed through liblzf).
//
// InputError is an accepted outcome; anything else that escapes, a sanitizer report, or a broken
// invariant aborts. Invariants and oracle as sensor_ply's: finite points, none or one intensity
// per point, and a bit-for-bit round trip through the binary PLY writer.
#include <cstdint>
#include <string_view>

#include "sensor_cloud_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  voxprm::fuzz::checkCloudReader(std::string_view(reinterpret_cast<const char*>(data), size),
                                 voxprm::PointCloudFormat::pcd, "sensor_pcd");
  return 0;
}
