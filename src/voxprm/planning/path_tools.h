#pragma once
// Path post-processing: length, shortcutting that keeps the path valid, and re-validation.
#include <cstddef>
#include <vector>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/core/rng.h"
#include "voxprm/planning/planner.h"

namespace voxprm {

/// Sum of the space's distances between consecutive states.
[[nodiscard]] double pathLength(const Se3Space& space, const std::vector<Pose>& path);

/// A path's smoothness as the total turning of its position polyline (the reference point's
/// track): the sum over consecutive segments of the angle between their directions, each in
/// [0, pi], in radians; 0 for a straight path. Lower is smoother. Segments along which the
/// position moves less than 1e-9 of the polyline's length (pure rotations, repeated states)
/// are skipped, so a turn across them counts once. The rotations' own turning is not counted.
/// Subdividing a segment leaves it unchanged, so paths with few states (shortcut) and many
/// (B-spline smoothed) compare.
[[nodiscard]] double positionTurning(const std::vector<Pose>& path);

/// Random shortcutting (Geraerts & Overmars 2007, "Creating high-quality paths for motion
/// planning"): `attempts` times pick two non-adjacent states at random and, when the straight
/// motion between them passes checker.checkEdge, drop the states in between; then one greedy
/// pass drops every state whose neighbours connect directly. checkEdge does not check the end
/// state again, which is right for a valid input (its states are valid): each accepted segment
/// then passed checkMotion's test and the kept states are valid, so the result is valid at the
/// checker's resolution whenever the input was. Endpoints are kept. Deterministic in `rng`.
[[nodiscard]] std::vector<Pose> shortcutPath(const CollisionChecker& checker,
                                             std::vector<Pose> path, Rng& rng, unsigned attempts);

/// How far simplifyPath goes.
struct SimplifyOptions {
  /// Rounds of the three steps; a round that shortens the path by less than 0.1 % ends it.
  unsigned rounds{0};
  /// Tries per round of each of the two random steps; 0: as OMPL's PathSimplifier, up to twice
  /// the path's states and at least 10, a step ending after as many failures in a row as the
  /// path has states (at least 5).
  unsigned attempts{0};
  /// The largest stretch of the path one try spans, as a fraction of its length (OMPL's
  /// shortcutPath rangeRatio).
  double range_ratio{0.33};
  /// Every new motion is also checked at this segment scale (checkMotion's; 0.1 = 10x finer)
  /// when below 1, after it passed at the checker's resolution.
  double segment_scale{1.0};
};

/// Simplification to a near local optimum after OMPL's PathSimplifier (shortcutPath with
/// points on segments, partialShortcutPath, reduceVertices; Geraerts & Overmars 2007), each
/// round: (1) pick two points on the path at random arc lengths at most range_ratio of its
/// length apart, and when the straight motion between them is valid and shorter, replace the
/// stretch between them with it; (2) the same, but move only one component (the position or the
/// rotation) straight across the stretch, keeping the other as it was at each state in between;
/// (3) drop every state whose neighbours connect directly (a greedy pass). A replacement is kept
/// only when it is shorter in the space's metric, so the length never grows. Validity: a new
/// state is checked (isValid, or as checkMotion's end), every new segment by checkMotion at the
/// checker's resolution and at `segment_scale`, and a piece of an old segment cut at a new point
/// keeps the checks it had, at most a (scaled) resolution apart; so the result is valid at the
/// finer of the two whenever the input was. Endpoints are kept. Deterministic in `rng`. Cost: per
/// try, one motion check of the new stretch, and one at `segment_scale` when it passes.
[[nodiscard]] std::vector<Pose> simplifyPath(const CollisionChecker& checker,
                                             std::vector<Pose> path, Rng& rng,
                                             const SimplifyOptions& options);

/// simplifyPath of a path valid at options.segment_scale (as invalidSegments checks), then the
/// pieces of segments cut at new points re-checked at that scale (the input's segments and the
/// new motions were checked at it as they are; a cut piece at other states than its own):
/// `path` becomes the simplified path when they pass, else stays as it was. So the result
/// passes invalidSegments at the scale whenever the input did.
/// @return whether `path` was replaced
bool simplifyChecked(const CollisionChecker& checker, std::vector<Pose>& path, Rng& rng,
                     const SimplifyOptions& options);

/// The planners' step after a shortcut path passed the fine re-check: config.simplify_rounds
/// rounds of simplifyChecked at config.revalidate_scale (nothing when 0). A simplification that
/// fails its re-check (`path` stays the shortcut one) counts in stats.rejected_paths; the time
/// goes to stats.simplify_s. @pre path valid at config.revalidate_scale
void simplifyFound(const CollisionChecker& checker, const PlannerConfig& config,
                   std::vector<Pose>& path, Rng& rng, PlanStats& stats);

/// Indices i of the segments path[i] -> path[i+1] that fail checkMotion(.., segment_scale),
/// in increasing order; empty when the whole path is valid. The first state is not checked
/// here (checkMotion assumes it valid; every later state is checked as some segment's end).
/// Every state of every segment (i/n, i = 1..n, n = segmentCount, the last being path[i+1]
/// itself) is checked, split evenly over `threads` threads by state rather than by segment: a
/// shortcut path is a few long segments, and the fine re-check of one is most of the work. No
/// early exit within a segment, so the answer and the check counts do not depend on the
/// threads (a rejected path costs its whole fine check, which is rare). The first 64 states are
/// checked on the calling thread, and the rest there too when at that pace they take under a
/// millisecond (a thread would cost about as much to start on a busy machine).
[[nodiscard]] std::vector<std::size_t> invalidSegments(const CollisionChecker& checker,
                                                       const std::vector<Pose>& path,
                                                       double segment_scale, unsigned threads);

}  // namespace voxprm
