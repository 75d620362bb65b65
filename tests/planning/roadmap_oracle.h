#pragma once
// Test oracle: graph distances over a roadmap's own edges by Dijkstra without a heap, O(V^2),
// for the small roadmaps of the planning tests.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "voxprm/planning/roadmap.h"

namespace voxprm::test {

/// Graph distance from `from` to every vertex (+inf where unreachable).
inline std::vector<double> oracleDistances(const Roadmap& map, std::uint32_t from) {
  const std::size_t n = map.vertexCount();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  d[from] = 0;
  for (;;) {
    std::uint32_t u = UINT32_MAX;
    for (std::uint32_t v = 0; v < n; ++v)
      if (!done[v] && std::isfinite(d[v]) && (u == UINT32_MAX || d[v] < d[u])) u = v;
    if (u == UINT32_MAX) return d;
    done[u] = 1;
    map.forEachNeighbor(
        u, [&](std::uint32_t v, double w, EdgeState) { d[v] = std::min(d[v], d[u] + w); });
  }
}

}  // namespace voxprm::test
