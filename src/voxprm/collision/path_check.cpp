#include "voxprm/collision/path_check.h"

#include "voxprm/core/error.h"

namespace voxprm {

PathCheck checkPath(const CollisionChecker& checker, std::span<const Pose> path,
                    double segment_scale) {
  PathCheck r;
  r.states = path.size();
  r.motions = path.empty() ? 0 : path.size() - 1;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Validity v = checker.classify(path[i]);
    if (v == Validity::kValid) continue;
    if (r.invalid_states++ == 0) {
      const bool last = i + 1 == path.size() && i > 0;
      r.first = PathFault{last ? i - 1 : i, last ? 1.0 : 0.0, i, path[i], v};
    }
  }
  std::optional<std::size_t> first_motion;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (checker.checkMotion(path[i], path[i + 1], segment_scale)) continue;
    if (r.invalid_motions++ == 0) first_motion = i;
  }
  if (first_motion) {
    const std::size_t m = *first_motion;
    const MotionFault f = checker.firstInvalid(path[m], path[m + 1], segment_scale);
    VOXPRM_DEMAND(!f.valid, "checkMotion and firstInvalid disagree");
    // An invalid path state at or before this point was already found by the state pass.
    if (!r.first ||
        static_cast<double>(m) + f.t < static_cast<double>(r.first->segment) + r.first->t) {
      std::optional<std::size_t> state;
      if (f.index == f.segments) state = m + 1;
      r.first = PathFault{m, f.t, state, f.pose, f.reason};
    }
  }
  return r;
}

bool isPathValid(const CollisionChecker& checker, std::span<const Pose> path,
                 double segment_scale) {
  for (const Pose& x : path)
    if (!checker.isValid(x)) return false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    if (!checker.checkMotion(path[i], path[i + 1], segment_scale)) return false;
  return true;
}

}  // namespace voxprm
