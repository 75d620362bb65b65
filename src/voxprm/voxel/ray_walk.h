#pragma once
// Every voxel a line segment passes through, in order: Amanatides and Woo, "A Fast Voxel
// Traversal Algorithm for Ray Tracing", Eurographics 1987.
//
// Method. In index space (voxel (i, j, k) is the cell [i, i+1) x [j, j+1) x [k, k+1)), the
// segment a + t (b - a), t in [0, 1], leaves its current cell through the face whose plane it
// meets first. For each axis the parameter of the next plane crossing, t_max, and the parameter
// step between two crossings, t_delta = 1 / |d_a|, are kept; each step moves to the neighbour
// across the axis with the smallest t_max and adds its t_delta. The walk stops at b's cell.
// Correct because the cells the segment meets are exactly those between consecutive plane
// crossings, and crossings are visited in increasing t. A segment through an edge or a corner
// exactly (t_max tied) steps one axis at a time, so it also visits a cell it only touches; the
// order of the tied axes is x, y, z. Cost: 1 + |i_b - i_a| + |j_b - j_a| + |k_b - k_a| cells.
#include <cmath>
#include <cstdint>
#include <limits>

#include "voxprm/core/types.h"

namespace voxprm {

/// Calls visit(const Vec3i& cell) for each cell from a's to b's (both included), a and b in
/// index-space coordinates; stops early when visit returns false. The cells are unbounded:
/// callers clip the segment to their grid. @pre a and b finite
/// @return the number of cells visited
template <class Visit>
std::uint64_t walkSegment(const Vec3& a, const Vec3& b, Visit&& visit) {
  Vec3i cell(static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y())),
             static_cast<int>(std::floor(a.z())));
  const Vec3i last(static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y())),
                   static_cast<int>(std::floor(b.z())));
  const Vec3 d = b - a;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3i step;
  Vec3 t_max, t_delta;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) {
      step[i] = 1;
      t_delta[i] = 1.0 / d[i];
      t_max[i] = (cell[i] + 1 - a[i]) / d[i];
    } else if (d[i] < 0) {
      step[i] = -1;
      t_delta[i] = -1.0 / d[i];
      t_max[i] = (cell[i] - a[i]) / d[i];
    } else {
      step[i] = 0;
      t_delta[i] = kInf;
      t_max[i] = kInf;
    }
  }
  // The number of steps is fixed by the cells' distance along each axis; counting them instead
  // of comparing t against 1 makes the walk end at b's cell whatever the rounding of t_max.
  int left =
      std::abs(last.x() - cell.x()) + std::abs(last.y() - cell.y()) + std::abs(last.z() - cell.z());
  std::uint64_t visited = 1;
  if (!visit(static_cast<const Vec3i&>(cell))) return visited;
  Vec3i remaining((last - cell).cwiseAbs());
  while (left-- > 0) {
    // The axis with the next crossing, among those that still have cells to go.
    int axis = -1;
    for (int i = 0; i < 3; ++i)
      if (remaining[i] > 0 && (axis < 0 || t_max[i] < t_max[axis])) axis = i;
    cell[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    --remaining[axis];
    ++visited;
    if (!visit(static_cast<const Vec3i&>(cell))) break;
  }
  return visited;
}

}  // namespace voxprm
