#include "voxprm/planning/path_tools.h"

#include <cstdint>
#include <set>
#include <utility>

#include "voxprm/core/parallel.h"

namespace voxprm {

double pathLength(const Se3Space& space, const std::vector<Pose>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += space.distance(path[i - 1], path[i]);
  return length;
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
    if (checker.checkMotion(path[i], path[j])) {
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
  std::vector<char> bad(segments, 0);
  parallelBlocks(segments, threads, [&](std::size_t b, std::size_t e, unsigned) {
    for (std::size_t i = b; i < e; ++i)
      bad[i] = checker.checkMotion(path[i], path[i + 1], segment_scale) ? 0 : 1;
  });
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < segments; ++i)
    if (bad[i]) out.push_back(i);
  return out;
}

}  // namespace voxprm
