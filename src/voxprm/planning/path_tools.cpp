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

namespace {

/// A point of a path: on segment `seg` (path[seg] -> path[seg + 1]) at fraction t, or the
/// vertex path[seg] itself when t == 0.
struct PathPoint {
  std::size_t seg;
  double t;
  Pose pose;
};

/// The point at arc length s along the path with cumulative lengths `c` (c[0] = 0); within
/// `snap` of a vertex, that vertex.
PathPoint pointAt(const Se3Space& space, const std::vector<Pose>& path,
                  const std::vector<double>& c, double s, double snap) {
  std::size_t i = static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), s) - c.begin());
  i = std::clamp<std::size_t>(i, 1, path.size() - 1) - 1;  // c[i] <= s < c[i + 1]
  const double len = c[i + 1] - c[i];
  if (s - c[i] <= snap || len <= 0) return {i, 0.0, path[i]};
  if (c[i + 1] - s <= snap) return {i + 1, 0.0, path[i + 1]};
  const double t = (s - c[i]) / len;
  return {i, t, space.interpolate(path[i], path[i + 1], t)};
}

/// simplifyPath, and in `exact` per segment of the result whether it was checked as it is (an
/// input segment, or a new motion), or is a piece of an input or new segment cut at a new point
/// (0): one checked at other states than its own.
std::vector<Pose> simplifyTracked(const CollisionChecker& checker, std::vector<Pose> path, Rng& rng,
                                  const SimplifyOptions& options,
                                  std::vector<std::uint8_t>& exact) {
  using Diff = std::vector<Pose>::difference_type;
  using FlagDiff = std::vector<std::uint8_t>::difference_type;
  exact.assign(path.empty() ? 0 : path.size() - 1, 1);
  const Se3Space& space = checker.space();
  std::vector<double> c;
  const auto lengths = [&] {
    c.assign(path.size(), 0.0);
    for (std::size_t i = 1; i < path.size(); ++i)
      c[i] = c[i - 1] + space.distance(path[i - 1], path[i]);
    return c.back();
  };
  // A new motion: at the checker's resolution (checking b), then at the finer scale.
  const auto motion = [&](const Pose& a, const Pose& b) {
    return checker.checkMotion(a, b) &&
           (options.segment_scale >= 1.0 || checker.checkMotion(a, b, options.segment_scale));
  };
  // Two points a < b along the path (by arc length), at most range_ratio of it apart.
  const auto pick = [&](double total) -> std::optional<std::pair<PathPoint, PathPoint>> {
    const double span = rng.uniform(0.0, options.range_ratio * total);
    const double s1 = rng.uniform(0.0, total - span), s2 = s1 + span;
    const double snap = 0.005 * total;  // OMPL's snapToVertex
    PathPoint a = pointAt(space, path, c, s1, snap), b = pointAt(space, path, c, s2, snap);
    // Nothing to gain without a state strictly between them (the first after a is a.seg + 1;
    // the last before b is b.seg, or b.seg - 1 when b is that vertex).
    if (b.seg < a.seg + 1 + (b.t > 0 ? 0 : 1)) return std::nullopt;
    return std::pair{a, b};
  };
  const auto arcOf = [&](const PathPoint& p) {
    return c[p.seg] + p.t * (p.seg + 1 < c.size() ? c[p.seg + 1] - c[p.seg] : 0.0);
  };
  // Replaces the stretch from a to b with `middle` (the states after a, up to and without b).
  // The new motions (a through middle to b) are exact; the pieces of the segments cut at a
  // and b are not.
  const auto splice = [&](const PathPoint& a, const PathPoint& b, std::vector<Pose> middle) {
    std::vector<Pose> out(path.begin(), path.begin() + static_cast<Diff>(a.seg + 1));
    std::vector<std::uint8_t> flags(exact.begin(), exact.begin() + static_cast<FlagDiff>(a.seg));
    if (a.t > 0) {
      out.push_back(a.pose);
      flags.push_back(0);
    }
    out.insert(out.end(), middle.begin(), middle.end());
    flags.insert(flags.end(), middle.size() + 1, 1);
    if (b.t > 0) {
      out.push_back(b.pose);
      flags.push_back(0);
    }
    const std::size_t rest = b.seg + (b.t > 0 ? 1 : 0);
    out.insert(out.end(), path.begin() + static_cast<Diff>(rest), path.end());
    flags.insert(flags.end(), exact.begin() + static_cast<FlagDiff>(rest), exact.end());
    path = std::move(out);
    exact = std::move(flags);
  };
  for (unsigned round = 0; round < options.rounds && path.size() > 2; ++round) {
    const double before = lengths();
    if (!(before > 0)) break;
    const std::size_t tries =
        options.attempts > 0 ? options.attempts : std::max<std::size_t>(10, 2 * path.size());
    const std::size_t give_up =
        options.attempts > 0 ? tries : std::max<std::size_t>(5, path.size());
    // Runs `attempt(a, b, total)` on random pairs of points until the tries or the failures in
    // a row run out; it says whether it changed the path.
    const auto tryPairs = [&](auto&& attempt) {
      for (std::size_t k = 0, failed = 0; k < tries && failed < give_up && path.size() > 2; ++k) {
        const double total = lengths();
        const auto ab = pick(total);
        failed = ab && attempt(ab->first, ab->second, total) ? 0 : failed + 1;
      }
    };
    // (1) Straight shortcuts between points on the path.
    tryPairs([&](const PathPoint& a, const PathPoint& b, double total) {
      if (space.distance(a.pose, b.pose) >= (arcOf(b) - arcOf(a)) - 1e-9 * total) return false;
      if (a.t > 0 && !checker.isValid(a.pose)) return false;
      if (!motion(a.pose, b.pose)) return false;  // checks b too
      splice(a, b, {});
      return true;
    });
    // (2) Partial shortcuts: one component straight across the stretch.
    tryPairs([&](const PathPoint& a, const PathPoint& b, double total) {
      const bool position = rng.below(2) == 0;
      const double s1 = arcOf(a), s2 = arcOf(b);
      std::vector<Pose> middle;
      for (std::size_t v = a.seg + 1; v <= b.seg; ++v) {
        if (v == b.seg && b.t == 0) break;  // b itself
        Pose x = path[v];
        const double f = (c[v] - s1) / (s2 - s1);
        if (position)
          x.p = a.pose.p + (b.pose.p - a.pose.p) * f;
        else
          x.q = slerp(a.pose.q, b.pose.q, f);
        middle.push_back(x);
      }
      double new_len = 0.0;
      const Pose* prev = &a.pose;
      for (const Pose& x : middle) {
        new_len += space.distance(*prev, x);
        prev = &x;
      }
      new_len += space.distance(*prev, b.pose);
      if (new_len >= (s2 - s1) - 1e-9 * total) return false;
      if (a.t > 0 && !checker.isValid(a.pose)) return false;
      prev = &a.pose;
      for (const Pose& x : middle) {
        if (!motion(*prev, x)) return false;
        prev = &x;
      }
      if (!motion(*prev, b.pose)) return false;
      splice(a, b, std::move(middle));
      return true;
    });
    // (3) The greedy pass over the states.
    for (std::size_t i = 0; i + 2 < path.size();) {
      if (checker.checkEdge(path[i], path[i + 2]) &&
          (options.segment_scale >= 1.0 ||
           checker.checkMotion(path[i], path[i + 2], options.segment_scale))) {
        path.erase(path.begin() + static_cast<Diff>(i + 1));
        exact[i] = 1;  // the new motion
        exact.erase(exact.begin() + static_cast<FlagDiff>(i + 1));
      } else {
        ++i;
      }
    }
    if (lengths() > before * (1 - 1e-3)) break;
  }
  return path;
}

}  // namespace

std::vector<Pose> simplifyPath(const CollisionChecker& checker, std::vector<Pose> path, Rng& rng,
                               const SimplifyOptions& options) {
  std::vector<std::uint8_t> exact;
  return simplifyTracked(checker, std::move(path), rng, options, exact);
}

bool simplifyChecked(const CollisionChecker& checker, std::vector<Pose>& path, Rng& rng,
                     const SimplifyOptions& options) {
  std::vector<std::uint8_t> exact;
  std::vector<Pose> simple = simplifyTracked(checker, path, rng, options, exact);
  // The input's segments and the new motions passed at the scale already (the same states as
  // invalidSegments checks); the cut pieces are checked at their own states here.
  for (std::size_t i = 0; i + 1 < simple.size(); ++i)
    if (exact[i] == 0 && !checker.checkMotion(simple[i], simple[i + 1], options.segment_scale))
      return false;
  path = std::move(simple);
  return true;
}

void simplifyFound(const CollisionChecker& checker, const PlannerConfig& config,
                   std::vector<Pose>& path, Rng& rng, PlanStats& stats) {
  if (config.simplify_rounds == 0) return;
  const Stopwatch simplifying;
  if (!simplifyChecked(
          checker, path, rng,
          {.rounds = config.simplify_rounds, .segment_scale = config.revalidate_scale}))
    ++stats.rejected_paths;
  stats.simplify_s += simplifying.seconds();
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
