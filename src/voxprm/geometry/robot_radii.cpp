#include "voxprm/geometry/robot_radii.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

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

RobotRadii robotRadii(const TriangleMesh& robot) {
  RobotRadii r;
  const Vec3 o = Vec3::Zero();
  for (const auto& f : robot.triangles)
    for (auto i : f) r.circumscribed = std::max(r.circumscribed, robot.vertices[i].norm());
  r.reference_inside = windingNumber(robot, o) >= 0.5;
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
