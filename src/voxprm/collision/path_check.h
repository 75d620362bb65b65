#pragma once
// Whole-path validation: every state and every motion of a path, and where along the path the
// first invalid state lies. Used by `voxprm validate` and by planners re-checking a solution
// (e.g. at 10x finer resolution) before reporting it.
#include <cstddef>
#include <optional>
#include <span>

#include "voxprm/collision/collision_checker.h"

namespace voxprm {

/// The first invalid state in order along a path: on motion `segment` (from state `segment` to
/// `segment + 1`) at fraction `t`. A path state i is reported as segment i at t = 0, except the
/// last state of a path with motions, which is segment n-2 at t = 1.
struct PathFault {
  std::size_t segment{0};
  double t{0.0};
  std::optional<std::size_t> state;  ///< set when the invalid state is one of the path's states
  Pose pose;
  Validity reason{Validity::kInContact};
};

struct PathCheck {
  std::size_t states{0};
  std::size_t invalid_states{0};
  std::size_t motions{0};
  std::size_t invalid_motions{0};  ///< motions for which checkMotion is false
  std::optional<PathFault> first;  ///< the earliest invalid state; empty when the path is valid
  [[nodiscard]] bool valid() const { return !first.has_value(); }
};

/// Classifies every state and runs checkMotion on every consecutive pair at `segment_scale`
/// (1 = OMPL's default resolution), then locates the first invalid state along the path by
/// scanning the first failing motion's states in order. An empty path is valid.
/// @pre segment_scale > 0
[[nodiscard]] PathCheck checkPath(const CollisionChecker& checker, std::span<const Pose> path,
                                  double segment_scale = 1.0);

/// True when every state is valid and every motion passes checkMotion at `segment_scale`;
/// stops at the first failure (states first, cheapest check first, then the motions).
[[nodiscard]] bool isPathValid(const CollisionChecker& checker, std::span<const Pose> path,
                               double segment_scale = 1.0);

}  // namespace voxprm
