#pragma once
// Indexed triangle meshes (an owning value type).
#include <array>
#include <cstdint>
#include <vector>

#include "voxprm/core/types.h"

namespace voxprm {

/// An indexed triangle mesh in world space (or in the robot's frame for a robot mesh).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  [[nodiscard]] std::size_t size() const { return triangles.size(); }
  [[nodiscard]] bool empty() const { return triangles.empty(); }
  [[nodiscard]] Aabb bounds() const;
  /// The three corners of triangle t.
  [[nodiscard]] std::array<Vec3, 3> corners(std::size_t t) const {
    const auto& f = triangles[t];
    return {vertices[f[0]], vertices[f[1]], vertices[f[2]]};
  }
  /// Appends another mesh (indices offset).
  void append(const TriangleMesh& other);
  /// A copy with every vertex mapped through X (p -> X.apply(p)).
  [[nodiscard]] TriangleMesh transformed(const Pose& X) const;
  /// A copy with every vertex translated by t.
  [[nodiscard]] TriangleMesh translated(const Vec3& t) const;
};

/// True when the triangle has zero area (collinear or coincident corners) in double precision.
[[nodiscard]] bool isDegenerate(const Vec3& a, const Vec3& b, const Vec3& c);

/// An axis-aligned box as a closed 12-triangle mesh (outward faces).
[[nodiscard]] TriangleMesh makeBox(const Vec3& min, const Vec3& max);

}  // namespace voxprm
