#include "voxprm/geometry/robot_radii.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

namespace voxprm {

double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi-region walk of Ericson's ClosestPtPointTriangle.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double windingNumber(const TriangleMesh& mesh, const Vec3& p) {
  // Solid angle of each triangle seen from p (Van Oosterom & Strackee 1983), summed / 4 pi.
  double total = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto [a0, b0, c0] = mesh.corners(t);
    const Vec3 a = a0 - p, b = b0 - p, c = c0 - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return std::abs(total / (4.0 * std::numbers::pi));
}

namespace {
using Corners = std::array<Vec3, 3>;

/// A total order on points (lexicographic on x, y, z), to key corners and edges by position.
bool lexLess(const Vec3& a, const Vec3& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

/// The triangles by their corner positions, each triangle once whatever its orientation, and
/// whether every triangle came with its reverse (a double-sided export: SketchUp COLLADA writes
/// each face twice, front and back, so its winding number is 0 everywhere).
std::vector<Corners> oneSided(const TriangleMesh& mesh, bool* double_sided) {
  std::map<std::array<double, 9>, int> count;  // sorted corners -> signed orientation count
  std::vector<Corners> unique;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    Corners c = mesh.corners(t);
    const Vec3 normal = (c[1] - c[0]).cross(c[2] - c[0]);
    if (normal.squaredNorm() == 0) continue;  // no orientation to pair
    Corners sorted = c;
    std::sort(sorted.begin(), sorted.end(), lexLess);
    const Vec3 sorted_normal = (sorted[1] - sorted[0]).cross(sorted[2] - sorted[0]);
    std::array<double, 9> key;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) key[3 * i + k] = sorted[i][k];
    auto [it, fresh] = count.try_emplace(key, 0);
    it->second += normal.dot(sorted_normal) > 0 ? 1 : -1;
    if (fresh) unique.push_back(c);
  }
  *double_sided = !count.empty() && std::all_of(count.begin(), count.end(),
                                                [](const auto& kv) { return kv.second == 0; });
  return unique;
}

/// Whether every edge of the triangles is shared by exactly two of them (a closed surface, where
/// ray parity means inside).
bool closedSurface(const std::vector<Corners>& tris) {
  std::map<std::array<double, 6>, int> edges;
  for (const Corners& c : tris)
    for (int i = 0; i < 3; ++i) {
      Vec3 a = c[i], b = c[(i + 1) % 3];
      if (lexLess(b, a)) std::swap(a, b);
      ++edges[{a.x(), a.y(), a.z(), b.x(), b.y(), b.z()}];
    }
  return std::all_of(edges.begin(), edges.end(), [](const auto& kv) { return kv.second == 2; });
}

/// Ray-parity inside test (Moller-Trumbore hits along three fixed, generic directions, the
/// majority of odd counts): independent of orientation, for a closed surface given once.
bool insideByParity(const std::vector<Corners>& tris, const Vec3& p) {
  const std::array<Vec3, 3> dirs = {Vec3(0.5773, 0.5871, 0.5676).normalized(),
                                    Vec3(-0.3127, 0.8432, -0.4373).normalized(),
                                    Vec3(0.7071, -0.1419, -0.6928).normalized()};
  int odd = 0;
  for (const Vec3& d : dirs) {
    int hits = 0;
    for (const Corners& c : tris) {
      const Vec3 e1 = c[1] - c[0], e2 = c[2] - c[0], pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) continue;  // ray in the plane
      const Vec3 t = p - c[0];
      const double u = t.dot(pv) / det;
      const Vec3 qv = t.cross(e1);
      const double v = d.dot(qv) / det, dist = e2.dot(qv) / det;
      hits += u >= 0 && v >= 0 && u + v <= 1 && dist > 0;
    }
    odd += hits % 2;
  }
  return odd >= 2;
}
}  // namespace

RobotRadii robotRadii(const TriangleMesh& robot) {
  RobotRadii r;
  const Vec3 o = Vec3::Zero();
  for (const auto& f : robot.triangles)
    for (auto i : f) r.circumscribed = std::max(r.circumscribed, robot.vertices[i].norm());
  r.reference_inside = windingNumber(robot, o) >= 0.5;
  if (!r.reference_inside) {
    bool double_sided = false;
    const std::vector<Corners> once = oneSided(robot, &double_sided);
    if (double_sided && closedSurface(once)) r.reference_inside = insideByParity(once, o);
  }
  if (r.reference_inside) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < robot.size(); ++t) {
      const auto [a, b, c] = robot.corners(t);
      nearest = std::min(nearest, pointTriangleDistance(o, a, b, c));
    }
    r.inscribed = nearest;
  }
  return r;
}

double surfaceRmsRadius(const TriangleMesh& robot) {
  double area = 0, moment = 0;
  for (std::size_t t = 0; t < robot.size(); ++t) {
    const auto [a, b, c] = robot.corners(t);
    const double w = 0.5 * (b - a).cross(c - a).norm();
    area += w;
    moment +=
        w * (a.squaredNorm() + b.squaredNorm() + c.squaredNorm() + a.dot(b) + b.dot(c) + c.dot(a)) /
        6.0;
  }
  return area > 0 ? std::sqrt(moment / area) : 0.0;
}

PrincipalAxes principalAxes(const TriangleMesh& robot) {
  // Area-weighted first and second moments of the surface: a triangle (a, b, c) of area A has
  // integral of x = A (a + b + c) / 3 and of x x^T = A / 12 (sum v v^T + s s^T), s = a + b + c.
  double area = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t t = 0; t < robot.size(); ++t) {
    const auto [a, b, c] = robot.corners(t);
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 s = a + b + c;
    area += A;
    first += A * s / 3.0;
    second +=
        A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  PrincipalAxes out;
  if (!(area > 0)) return out;
  const Vec3 centroid = first / area;
  out.centroid = centroid;
  const Eigen::Matrix3d cov = second / area - centroid * centroid.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Matrix3d v = eig.eigenvectors();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : robot.vertices) {
    const Vec3 x = v.transpose() * p;
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const Vec3 ext = hi - lo;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return ext[i] < ext[j]; });
  for (int k = 0; k < 3; ++k) {
    out.axes.col(k) = v.col(order[k]);
    out.extents[k] = ext[order[k]];
  }
  if (out.axes.determinant() < 0) out.axes.col(0) = -out.axes.col(0);
  return out;
}

}  // namespace voxprm
