// Fuzz target: TUM trajectory text -> parseTrajectory.
//
// InputError is an accepted outcome; anything else that escapes, a sanitizer report, or a broken
// invariant aborts. Invariants: finite values, strictly increasing times, unit quaternions (to
// rounding); oracle: formatTrajectory's text parses back to the same poses bit for bit.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "voxprm/core/error.h"
#include "voxprm/sensor/trajectory.h"

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "sensor_tum: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<voxprm::StampedPose> poses;
  try {
    poses = voxprm::parseTrajectory(std::string_view(reinterpret_cast<const char*>(data), size),
                                    "fuzz.txt");
  } catch (const voxprm::InputError&) {
    return 0;
  }
  if (poses.empty()) fail("no poses without an error");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& s = poses[i];
    if (!std::isfinite(s.time) || !s.pose.p.allFinite() || !s.pose.q.coeffs().allFinite())
      fail("a non-finite value was returned");
    if (i > 0 && !(s.time > poses[i - 1].time)) fail("times do not increase");
    if (std::abs(s.pose.q.squaredNorm() - 1.0) > 1e-15) fail("a quaternion is not of unit length");
  }
  std::vector<voxprm::StampedPose> again;
  try {
    again = voxprm::parseTrajectory(voxprm::formatTrajectory(poses), "again.txt");
  } catch (const voxprm::InputError& e) {
    fail(std::string("the written trajectory does not read back: ") + e.what());
  }
  if (again.size() != poses.size()) fail("the round trip changed the pose count");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double a[8] = {poses[i].time,       poses[i].pose.p.x(), poses[i].pose.p.y(),
                         poses[i].pose.p.z(), poses[i].pose.q.x(), poses[i].pose.q.y(),
                         poses[i].pose.q.z(), poses[i].pose.q.w()};
    const double b[8] = {again[i].time,       again[i].pose.p.x(), again[i].pose.p.y(),
                         again[i].pose.p.z(), again[i].pose.q.x(), again[i].pose.q.y(),
                         again[i].pose.q.z(), again[i].pose.q.w()};
    if (std::memcmp(a, b, sizeof a) != 0) fail("the round trip changed pose " + std::to_string(i));
  }
  return 0;
}
