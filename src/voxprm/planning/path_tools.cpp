#include "voxprm/planning/path_tools.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <utility>

#include "voxprm/core/parallel.h"
#include "voxprm/core/timer.h"

namespace voxprm {

namespace {
constexpr std::size_t kStateChunk = 16;
// invalidSegments checks its first states on the calling thread, then the rest there too when
// they should take less than kSerialSeconds at that pace: a state costs from a voxel lookup to
// an FCL call (a microsecond to a few hundred), and starting and joining a thread costs about
// 0.05 ms on an idle machine but milliseconds on a busy one (docs/benchmarks.md, "Query
// latency"), so a short or well-certified path is checked faster alone.
constexpr std::size_t kProbeStates = 64;
constexpr double kSerialSeconds = 1e-3;
}  // namespace

double pathLength(const Se3Space& space, const std::vector<Pose>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += space.distance(path[i - 1], path[i]);
  return length;
}

double positionTurning(const std::vector<Pose>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i].p - path[i - 1].p).norm();
  const double shortest = 1e-9 * length;
  double turning = 0.0;
  std::optional<Vec3> previous;  // direction of the last segment kept
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 d = path[i].p - path[i - 1].p;
    if (!(d.norm() > shortest)) continue;
    // atan2 of |u x v| and u . v: accurate for small and for near-reversal angles alike.
    if (previous) turning += std::atan2(previous->cross(d).norm(), previous->dot(d));
    previous = d;
  }
  return turning;
}

std::vector<Pose> shortcutPath(const CollisionChecker& checker, std::vector<Pose> path, Rng& rng,
                               unsigned attempts) {
  using Diff = std::vector<Pose>::difference_type;
  // A motion check is a pure function of its two poses, so a pair that failed once is not
  // checked again (same result as checking it, fewer checks). Poses keep their input index.
  std::vector<std::uint32_t> id(path.size());
  for (std::uint32_t k = 0; k < id.size(); ++k) id[k] = k;
  std::set<std::pair<std::uint32_t, std::uint32_t>> failed;
  auto shortcut = [&](std::size_t i, std::size_t j) {
    if (failed.contains({id[i], id[j]})) return false;
    if (checker.checkEdge(path[i], path[j])) {
      path.erase(path.begin() + static_cast<Diff>(i + 1), path.begin() + static_cast<Diff>(j));
      id.erase(id.begin() + static_cast<Diff>(i + 1), id.begin() + static_cast<Diff>(j));
      return true;
    }
    failed.insert({id[i], id[j]});
    return false;
  };
  for (unsigned a = 0; a < attempts && path.size() > 2; ++a) {
    auto i = static_cast<std::size_t>(rng.below(path.size()));
    auto j = static_cast<std::size_t>(rng.below(path.size()));
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    (void)shortcut(i, j);
  }
  for (std::size_t i = 0; i + 2 < path.size();)
    if (!shortcut(i, i + 2)) ++i;
  return path;
}

std::vector<std::size_t> invalidSegments(const CollisionChecker& checker,
                                         const std::vector<Pose>& path, double segment_scale,
                                         unsigned threads) {
  if (path.size() < 2) return {};
  const std::size_t segments = path.size() - 1;
  // first[i]: the index of segment i's first state in the flat list of all states.
  std::vector<std::size_t> first(segments + 1, 0);
  // A motion the voxel certificate proves free whole has no states to check, as in
  // checkMotion.
  for (std::size_t i = 0; i < segments; ++i)
    first[i + 1] = first[i] + (checker.motionCertified(path[i], path[i + 1])
                                   ? 0
                                   : checker.segmentCount(path[i], path[i + 1], segment_scale));
  std::vector<char> bad(segments, 0);
  auto check = [&](std::size_t b, std::size_t e, unsigned) {
    auto seg = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), b) -
                                        first.begin() - 1);
    for (std::size_t k = b; k < e; ++k) {
      while (k >= first[seg + 1]) ++seg;
      const std::size_t n = first[seg + 1] - first[seg], i = k - first[seg] + 1;
      const Pose x = i == n ? path[seg + 1]
                            : checker.space().interpolate(path[seg], path[seg + 1],
                                                          static_cast<double>(i) / n);
      // Distinct threads may write the same segment's flag; both write 1 (char, no tearing,
      // but still a race to the memory model): use an atomic_ref.
      if (!checker.isValid(x)) std::atomic_ref<char>(bad[seg]).store(1, std::memory_order_relaxed);
    }
  };
  // Every state is checked whatever the threads (no early exit), so the split changes no answer
  // and no count: the first states alone, to see what the rest will cost.
  const std::size_t states = first.back(), probe = std::min(states, kProbeStates);
  const Stopwatch probing;
  check(0, probe, 0);
  const double per_state = probing.seconds() / static_cast<double>(std::max<std::size_t>(probe, 1));
  const bool alone = static_cast<double>(states - probe) * per_state < kSerialSeconds;
  // States near obstacles cost FCL calls and far ones a lookup, and they cluster along the
  // path: chunks handed out as threads free up keep both busy.
  parallelChunks(states - probe, alone ? 1 : threads, kStateChunk,
                 [&](std::size_t b, std::size_t e, unsigned t) { check(probe + b, probe + e, t); });
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < segments; ++i)
    if (bad[i]) out.push_back(i);
  return out;
}

}  // namespace voxprm
