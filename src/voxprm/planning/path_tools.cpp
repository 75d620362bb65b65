#include "voxprm/planning/path_tools.h"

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
  for (unsigned a = 0; a < attempts && path.size() > 2; ++a) {
    auto i = static_cast<std::size_t>(rng.below(path.size()));
    auto j = static_cast<std::size_t>(rng.below(path.size()));
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    if (checker.checkMotion(path[i], path[j]))
      path.erase(path.begin() + static_cast<Diff>(i + 1), path.begin() + static_cast<Diff>(j));
  }
  for (std::size_t i = 0; i + 2 < path.size();) {
    if (checker.checkMotion(path[i], path[i + 2]))
      path.erase(path.begin() + static_cast<Diff>(i + 1));
    else
      ++i;
  }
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
