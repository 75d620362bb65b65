#pragma once
// Test oracle: exact (in general position) triangle-triangle intersection by orientation
// predicates, and a brute-force posed-robot-against-world contact test built on it.
#include <array>
#include <vector>

#include "voxprm/core/types.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm::test {

inline double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}

// Segment pq meets triangle abc: p and q are not strictly on one side of the plane, and the
// line pq passes inside the triangle (the three edge orientations agree in sign).
inline bool segmentHitsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                const Vec3& c) {
  const double dp = orient(a, b, c, p), dq = orient(a, b, c, q);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || (dp == 0 && dq == 0)) return false;
  const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

// Two non-coplanar triangles meet iff an edge of one crosses the other: their intersection is a
// segment on the planes' common line whose end points lie on the triangles' boundaries.
inline bool trianglesIntersect(const std::array<Vec3, 3>& t, const std::array<Vec3, 3>& u) {
  for (int i = 0; i < 3; ++i) {
    if (segmentHitsTriangle(t[i], t[(i + 1) % 3], u[0], u[1], u[2])) return true;
    if (segmentHitsTriangle(u[i], u[(i + 1) % 3], t[0], t[1], t[2])) return true;
  }
  return false;
}

inline bool bruteForceContact(const TriangleMesh& robot, const TriangleMesh& world, const Pose& x) {
  for (std::size_t i = 0; i < robot.size(); ++i) {
    auto t = robot.corners(i);
    for (auto& v : t) v = x.apply(v);
    for (std::size_t j = 0; j < world.size(); ++j)
      if (trianglesIntersect(t, world.corners(j))) return true;
  }
  return false;
}

/// A world's triangles with their bounding boxes: brute force over every pair whose boxes
/// overlap (an exact filter, so the answer equals the plain double loop's).
class CulledWorld {
 public:
  explicit CulledWorld(const TriangleMesh& world) {
    for (std::size_t j = 0; j < world.size(); ++j) {
      tris_.push_back(world.corners(j));
      boxes_.push_back(box(tris_.back()));
    }
  }

  [[nodiscard]] bool contact(const TriangleMesh& robot, const Pose& x) const {
    for (std::size_t i = 0; i < robot.size(); ++i) {
      auto t = robot.corners(i);
      for (auto& v : t) v = x.apply(v);
      const Aabb bt = box(t);
      for (std::size_t j = 0; j < tris_.size(); ++j) {
        const Aabb& bw = boxes_[j];
        if ((bt.max.array() < bw.min.array()).any() || (bw.max.array() < bt.min.array()).any())
          continue;
        if (trianglesIntersect(t, tris_[j])) return true;
      }
    }
    return false;
  }

 private:
  static Aabb box(const std::array<Vec3, 3>& t) {
    Aabb b;
    for (const Vec3& v : t) b.extend(v);
    return b;
  }
  std::vector<std::array<Vec3, 3>> tris_;
  std::vector<Aabb> boxes_;
};

}  // namespace voxprm::test
