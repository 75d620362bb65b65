// Fuzz target: PLY bytes -> parsePointCloud (the hand-written PLY reader).
//
// InputError is an accepted outcome; anything else that escapes, a sanitizer report, or a broken
// invariant aborts. Invariants: every point is finite, the intensities are none or one per
// point; and the oracle: the cloud written as a binary PLY (encodePointCloud) reads back bit for
// bit, with no point skipped.
#include <cstdint>
#include <string_view>

#include "sensor_cloud_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  voxprm::fuzz::checkCloudReader(std::string_view(reinterpret_cast<const char*>(data), size),
                                 voxprm::PointCloudFormat::ply, "sensor_ply");
  return 0;
}
