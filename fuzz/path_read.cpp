// Fuzz target: text -> readPath (.path, what `voxprm validate` and `view` read), with a
// round-trip oracle.
//
// A refusal must be one InputError line naming the file (reader_fuzz.h); anything else thrown, a
// sanitizer report, or a broken property aborts. Properties of an accepted file: at least one
// state, finite positions, unit quaternions (to 1e-12). Round trip: written by writePath and
// read again, the path has the same states, positions bit for bit (17 significant digits) and
// quaternions to 1e-15 (the reader normalizes again).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "reader_fuzz.h"
#include "voxprm/problem/problem.h"

namespace {

using voxprm::fuzz::fail;

void checkPath(const std::vector<voxprm::Pose>& path) {
  if (path.empty()) fail("accepted a path of no states");
  for (const voxprm::Pose& x : path) {
    if (!x.p.allFinite() || !x.q.coeffs().allFinite()) fail("accepted a non-finite state");
    if (!(std::abs(x.q.norm() - 1.0) <= 1e-12))
      fail("accepted a quaternion of norm " + std::to_string(x.q.norm()));
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  voxprm::fuzz::initScratch("path_read");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = voxprm::fuzz::writeInput(
      "input.path", std::string_view(reinterpret_cast<const char*>(data), size));
  std::vector<voxprm::Pose> path;
  if (!voxprm::fuzz::readsOrRefuses(file, [&] { path = voxprm::readPath(file); })) return 0;
  checkPath(path);

  const auto again = voxprm::fuzz::g_dir / "again.path";
  voxprm::writePath(again, path);
  std::vector<voxprm::Pose> back;
  if (!voxprm::fuzz::readsOrRefuses(again, [&] { back = voxprm::readPath(again); }))
    fail("refused the file its writer wrote");
  if (back.size() != path.size())
    fail("read back " + std::to_string(back.size()) + " states of " + std::to_string(path.size()));
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (back[i].p != path[i].p) fail("state " + std::to_string(i) + ": position changed");
    const double dq = (back[i].q.coeffs() - path[i].q.coeffs()).norm();
    if (!(dq <= 1e-15))
      fail("state " + std::to_string(i) + ": quaternion moved by " + std::to_string(dq));
  }
  return 0;
}
