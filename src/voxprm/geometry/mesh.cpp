#include "voxprm/geometry/mesh.h"

namespace voxprm {

Aabb TriangleMesh::bounds() const {
  Aabb box;
  for (const auto& f : triangles)
    for (auto i : f) box.extend(vertices[i]);
  return box;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& f : other.triangles)
    triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
}

TriangleMesh TriangleMesh::transformed(const Pose& X) const {
  TriangleMesh out = *this;
  for (auto& v : out.vertices) v = X.apply(v);
  return out;
}

TriangleMesh TriangleMesh::translated(const Vec3& t) const {
  TriangleMesh out = *this;
  for (auto& v : out.vertices) v += t;
  return out;
}

bool isDegenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).cross(c - a).squaredNorm() == 0.0;
}

TriangleMesh makeBox(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  // Two triangles per face, wound counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

}  // namespace voxprm
