#include "voxprm/collision/clearance_certifier.h"

#include <fcl/math/geometry.h>
#include <fcl/narrowphase/detail/traversal/collision/intersect.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "voxprm/core/error.h"
#include "voxprm/voxel/voxel_map.h"

namespace voxprm {
namespace {
constexpr int kMaxDepth = 8;
// Cells of the triangle bins at most (4 B each).
constexpr double kMaxCells = 1 << 22;

// True when the ball (c, r) and the box have no point in common.
bool ballMissesBox(const Vec3& c, double r, const Aabb& box) {
  return (box.min - c).cwiseMax(c - box.max).cwiseMax(0.0).squaredNorm() > r * r;
}

// True when the corners all lie farther than `slack` on the same side of the plane
// normal . p = offset (never for a zero normal).
bool oneSide(const Vec3& normal, double offset, const std::array<Vec3, 3>& c, double slack) {
  const double d0 = normal.dot(c[0]) - offset, d1 = normal.dot(c[1]) - offset,
               d2 = normal.dot(c[2]) - offset;
  return (d0 > slack && d1 > slack && d2 > slack) || (d0 < -slack && d1 < -slack && d2 < -slack);
}

// The unit normal of a triangle; zero (no plane cull) when it is degenerate or a sliver. The
// cross product's rounding is about 1e-16 |e1| |e2|, so below an angle of 1e-4 rad between the
// edges the normal's direction could be off by more than 1e-12, and the plane through c[0]
// could miss the other corners by more than the slack on a long triangle.
Vec3 unitNormal(const std::array<Vec3, 3>& c) {
  const Vec3 e1 = c[1] - c[0], e2 = c[2] - c[0];
  const Vec3 n = e1.cross(e2);
  const double len = n.norm();
  return len > 1e-4 * e1.norm() * e2.norm() ? Vec3(n / len) : Vec3::Zero();
}

Aabb cornerBox(const std::array<Vec3, 3>& c) {
  Aabb box;
  for (const Vec3& v : c) box.extend(v);
  return box;
}
}  // namespace

std::shared_ptr<const ContactTriangles> makeContactTriangles(const TriangleMesh& robot,
                                                             const TriangleMesh& world,
                                                             unsigned threads,
                                                             std::uint64_t memory_limit_bytes) {
  if (robot.empty() || world.empty() ||
      robot.size() > static_cast<std::size_t>(ClearanceCertifier::kMaxRobotTriangles))
    return nullptr;
  // Cells of the robot's bounding radius: the posed robot's box then spans 1-3 cells an axis.
  const Aabb robot_box = robot.bounds();
  double radius = 0;
  for (const std::array<std::uint32_t, 3>& f : robot.triangles)
    for (const std::uint32_t v : f)
      radius = std::max(radius, (robot.vertices[v] - robot_box.center()).norm());
  const Aabb world_box = world.bounds();
  const double longest = world_box.extent().maxCoeff();
  // At most about kMaxCells cells, and cells of positive size (a one-point robot or world).
  const double cell =
      std::max({radius, longest / std::cbrt(kMaxCells), 1e-9 * std::max(longest, 1.0)});
  auto out = std::make_shared<ContactTriangles>(GridGeometry::fromVoxelSize(world_box, cell));
  out->robot_bound = {robot_box.center(), radius};
  out->robot.reserve(robot.size());
  out->robot_spheres.reserve(robot.size());
  out->robot_normals.reserve(robot.size());
  for (std::size_t t = 0; t < robot.size(); ++t) {
    const auto c = robot.corners(t);
    ContactTriangles::Sphere s{cornerBox(c).center(), 0.0};
    for (const Vec3& v : c) s.radius = std::max(s.radius, (v - s.centre).norm());
    out->robot.push_back(c);
    out->robot_spheres.push_back(s);
    out->robot_normals.push_back(unitNormal(c));
  }
  out->world.reserve(world.size());
  out->world_boxes.reserve(world.size());
  out->world_planes.reserve(world.size());
  for (std::size_t t = 0; t < world.size(); ++t) {
    const auto c = world.corners(t);
    out->world.push_back(c);
    out->world_boxes.push_back(cornerBox(c));
    // The plane's unit normal and offset; a degenerate triangle gets a zero normal (no cut).
    const Vec3 u = unitNormal(c);
    out->world_planes.push_back({u, u.dot(c[0])});
  }
  out->bins = binTriangles(world, out->grid, ClearanceCertifier::kTriangleSlack, threads,
                           memory_limit_bytes);
  return out;
}

ClearanceCertifier::ClearanceCertifier(std::shared_ptr<const VoxelField> map, double robot_radius_m,
                                       const Aabb& world_bounds, SphereTree spheres,
                                       std::shared_ptr<const ContactTriangles> triangles,
                                       const Aabb& pose_bounds)
    : map_(std::move(map)),
      dense_(dynamic_cast<const VoxelMap*>(map_.get())),
      grid_(map_->grid()),
      robot_radius_(robot_radius_m),
      half_diagonal_(0.5 * std::sqrt(3.0) * map_->voxelSize()),
      grid_box_(map_->grid().bounds()),
      spheres_(std::move(spheres)),
      triangles_(std::move(triangles)) {
  VOXPRM_DEMAND(map_ != nullptr, "certifier needs a voxel map");
  VOXPRM_DEMAND(map_->metric() == Metric::euclidean,
                "certification needs the Euclidean distance field");
  VOXPRM_DEMAND(robot_radius_m >= 0, "robot radius must be non-negative");
  // spheresClear's stack holds at most one pending sibling per level.
  VOXPRM_DEMAND(spheres_.depth < 62, "sphere tree deeper than the certifier's stack");
  world_inside_grid_ = !world_bounds.empty() && grid_box_.contains(world_bounds);
  if (!world_inside_grid_ && !world_bounds.empty() && !pose_bounds.empty()) {
    clipped_ = world_inside_grid_ =
        grid_box_.contains(reachableWorld(world_bounds, pose_bounds, robot_radius_m));
    pose_bounds_ = pose_bounds;
  }
}

Aabb ClearanceCertifier::reachableWorld(const Aabb& world_bounds, const Aabb& pose_bounds,
                                        double robot_radius_m) {
  Aabb out;
  if (world_bounds.empty() || pose_bounds.empty()) return out;
  // Grown by a hair beyond R: the space's bounds test and the rotation's unit norm both allow
  // about 1e-9 of rounding.
  const double reach = robot_radius_m * (1 + 1e-6) + 1e-9 * pose_bounds.extent().maxCoeff();
  out.min = world_bounds.min.cwiseMax(pose_bounds.min - Vec3::Constant(reach));
  out.max = world_bounds.max.cwiseMin(pose_bounds.max + Vec3::Constant(reach));
  return out.empty() ? Aabb{} : out;
}

double ClearanceCertifier::boundInGrid(const Vec3& p, const Vec3i& ijk, std::size_t id) const {
  // The dense map's reads called directly (VoxelMap is final): this is the certificate's inner
  // loop. Any other VoxelField is read through the interface, with the same values.
  const bool occupied = dense_ != nullptr ? dense_->occupied(id) : map_->occupied(id);
  if (occupied) return -1.0;
  const double f = dense_ != nullptr ? dense_->voxelDistance(id) : map_->voxelDistance(id);
  const Vec3 c = grid_.centre(ijk);
  double bound = f - half_diagonal_ - (p - c).norm();
  if (!world_inside_grid_) {
    const double to_face = std::min((p - grid_box_.min).minCoeff(), (grid_box_.max - p).minCoeff());
    bound = std::min(bound, to_face);
  }
  return bound;
}

double ClearanceCertifier::clearanceLowerBound(const Vec3& p) const {
  Vec3i ijk = Vec3i::Zero();
  std::size_t id = 0;
  if (grid_.locate(p, ijk, id)) return boundInGrid(p, ijk, id);
  // Outside the grid: nothing known unless the grid holds the world; then from the nearest
  // point q of the grid's box (see the file comment).
  if (!world_inside_grid_ || !p.allFinite()) return -1.0;
  const Vec3 q = p.cwiseMax(grid_box_.min).cwiseMin(grid_box_.max);
  const double out = (p - q).norm();
  // q is on the box; should rounding put it past the last voxel, that voxel is q's.
  ijk = grid_.voxelContaining(q).cwiseMax(0).cwiseMin(grid_.dims() - Vec3i::Ones());
  id = grid_.linear(ijk);
  return std::max(out, boundInGrid(q, ijk, id) - out);
}

bool ClearanceCertifier::spheresClear(const Pose& x, double speed, double turn,
                                      double* reach) const {
  if (spheres_.empty() || !posable(x.p)) return false;
  const Eigen::Matrix3d rot = x.q.toRotationMatrix();
  int budget = kSphereBudget;
  auto margin = [&](const SphereTree::Node& n) {
    --budget;
    return clearanceLowerBound(rot * n.centre + x.p) - n.radius;
  };
  // A clear sphere ends its branch of the cut; with `reach`, it bounds how far the pose may move.
  double s = std::numeric_limits<double>::infinity();
  auto clear = [&](const SphereTree::Node& n, double m) {
    if (reach != nullptr) s = std::min(s, reachOf(m, speed + turn * n.centre.norm()));
  };
  auto done = [&] {
    if (reach != nullptr) *reach = s;
    return true;
  };
  const double m0 = margin(spheres_.nodes[0]);
  if (m0 > 0) {
    clear(spheres_.nodes[0], m0);
    return done();
  }
  // Depth-first over the spheres that are not clear (a clear sphere's subtree is done); the
  // stack holds at most one pending sibling per level.
  std::array<std::int32_t, 64> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const SphereTree::Node& node = spheres_.nodes[stack[--top]];
    if (node.leaf() || budget < 2) return false;
    const SphereTree::Node& left = spheres_.nodes[node.left];
    const SphereTree::Node& right = spheres_.nodes[node.right];
    const double ml = margin(left);
    const double mr = margin(right);
    // The child nearer to failing is visited first (pushed last), so a pose in contact is
    // given up soon.
    if (ml <= 0 && mr <= 0) {
      stack[top++] = ml < mr ? node.right : node.left;
      stack[top++] = ml < mr ? node.left : node.right;
    } else if (ml <= 0) {
      clear(right, mr);
      stack[top++] = node.left;
    } else if (mr <= 0) {
      clear(left, ml);
      stack[top++] = node.right;
    } else {
      clear(left, ml);
      clear(right, mr);
    }
  }
  return done();
}

PoseVerdict ClearanceCertifier::decide(const Pose& x) const {
  if (certifiesPose(x)) return PoseVerdict::kCertified;
  return triangles_ ? trianglesDecide(x) : PoseVerdict::kUnknown;
}

double ClearanceCertifier::reachOf(double margin, double rate) const {
  // The margin is shrunk by a hair of a voxel and the fraction by a part in 1e9, so that the
  // rounding of the interpolated poses cannot carry a pose past its proof.
  const double m = margin - kTriangleSlack * map_->voxelSize();
  if (!(m > 0)) return 0.0;
  if (rate == 0) return std::numeric_limits<double>::infinity();  // nothing moves
  if (!(rate > 0)) return 0.0;                                    // NaN: no proof
  return m / rate * (1 - 1e-9);
}

double ClearanceCertifier::certifiedReach(const Pose& x, double speed, double turn) const {
  if (!posable(x.p)) return -1.0;
  const double by_r = clearanceLowerBound(x.p) - robot_radius_;
  if (by_r > 0) return reachOf(by_r, speed);
  double s = 0;
  return spheresClear(x, speed, turn, &s) ? s : -1.0;
}

PoseVerdict ClearanceCertifier::decide(const Pose& x, double speed, double turn,
                                       double& reach) const {
  reach = 0;
  const double s = certifiedReach(x, speed, turn);
  if (s >= 0) {
    reach = s;
    return PoseVerdict::kCertified;
  }
  return triangles_ ? trianglesDecide(x) : PoseVerdict::kUnknown;
}

PoseVerdict ClearanceCertifier::trianglesDecide(const Pose& x) const {
  // A non-finite position (in bounds by OMPL's test, which NaN passes) is FCL's.
  if (!x.p.allFinite()) return PoseVerdict::kUnknown;
  const ContactTriangles& tri = *triangles_;
  // The transform as MeshChecker::inContact builds it, and the relative transform FCL's
  // mesh traversal (orientedMeshCollide) derives from it for its triangle tests.
  fcl::Transform3d tf1 = fcl::Transform3d::Identity();
  tf1.linear() = x.q.toRotationMatrix();
  tf1.translation() = x.p;
  const fcl::Transform3d& robot_tf = tf1;
  const fcl::Transform3d world_tf = fcl::Transform3d::Identity();
  fcl::Matrix3d R;
  fcl::Vector3d T;
  fcl::relativeTransform(robot_tf.linear(), robot_tf.translation(), world_tf.linear(),
                         world_tf.translation(), R, T);
  const Eigen::Matrix3d& rot = robot_tf.linear();
  const double slack = kTriangleSlack * map_->voxelSize();
  // The world triangles binned in the cells the posed robot's bounding sphere's box covers
  // (every world triangle lies inside the bins' grid, so clamping loses none) and near it.
  const Vec3 c = rot * tri.robot_bound.centre + x.p;
  const double r = tri.robot_bound.radius + slack;
  const GridGeometry& grid = tri.grid;
  const Vec3 lo = grid.toIndexSpace(c - Vec3::Constant(r)),
             hi = grid.toIndexSpace(c + Vec3::Constant(r));
  const Vec3i dims = grid.dims();
  Vec3i first, last;
  for (int a = 0; a < 3; ++a) {
    const double top = static_cast<double>(dims[a] - 1);
    first[a] = static_cast<int>(std::clamp(std::floor(lo[a]), 0.0, top));
    last[a] = static_cast<int>(std::clamp(std::floor(hi[a]), 0.0, top));
  }
  // What the cells list, before reading it: a pose near a densely meshed part is FCL's (its
  // BVH prunes those triangles far better than a scan would).
  std::uint32_t listed = 0;
  for (int k = first.z(); k <= last.z(); ++k)
    for (int j = first.y(); j <= last.y(); ++j) {
      const std::size_t row = grid.linear(Vec3i(0, j, k));
      listed += tri.bins.offsets[row + static_cast<std::size_t>(last.x()) + 1] -
                tri.bins.offsets[row + static_cast<std::size_t>(first.x())];
    }
  if (listed > static_cast<std::uint32_t>(kMaxScanned)) return PoseVerdict::kUnknown;
  // Each world triangle once: a per-thread stamp per triangle (a triangle is binned in every
  // cell it touches), cleared only when the call counter wraps.
  thread_local std::vector<std::uint32_t> stamp;
  thread_local std::uint32_t epoch = 0;
  if (stamp.size() < tri.world.size()) {
    stamp.assign(tri.world.size(), 0);
    epoch = 0;
  }
  if (++epoch == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    epoch = 1;
  }
  std::array<std::uint32_t, kMaxNearTriangles> near;
  int m = 0;
  Aabb near_box;  // of the near triangles
  for (int k = first.z(); k <= last.z(); ++k)
    for (int j = first.y(); j <= last.y(); ++j)
      for (int i = first.x(); i <= last.x(); ++i)
        for (const std::uint32_t t : tri.bins.at(grid.linear(Vec3i(i, j, k)))) {
          if (stamp[t] == epoch) continue;
          stamp[t] = epoch;
          const Aabb& box = tri.world_boxes[t];
          if (ballMissesBox(c, r, box)) continue;
          if (m == kMaxNearTriangles) return PoseVerdict::kUnknown;
          near[static_cast<std::size_t>(m++)] = t;
          near_box.extend(box.min);
          near_box.extend(box.max);
        }
  if (m == 0) return PoseVerdict::kTrianglesFree;
  int pairs = 0, tests = 0;
  for (std::size_t ri = 0; ri < tri.robot.size(); ++ri) {
    const ContactTriangles::Sphere& s = tri.robot_spheres[ri];
    const Vec3 pc = rot * s.centre + x.p;
    const double rr = s.radius + slack;
    if (ballMissesBox(pc, rr, near_box)) continue;
    pairs += m;
    if (pairs > kPairBudget) return PoseVerdict::kUnknown;
    const auto& P = tri.robot[ri];
    // The robot triangle posed in the world frame, and its plane there.
    const std::array<Vec3, 3> pw{rot * P[0] + x.p, rot * P[1] + x.p, rot * P[2] + x.p};
    const Vec3 pn = rot * tri.robot_normals[ri];
    const double po = pn.dot(pw[0]);
    for (int b = 0; b < m; ++b) {
      const std::uint32_t wj = near[static_cast<std::size_t>(b)];
      if (ballMissesBox(pc, rr, tri.world_boxes[wj])) continue;
      // A triangle wholly on one side of the other's plane cannot touch it: FCL's own test
      // separates such a pair along that normal (its first two axes), so these culls only
      // spare the call. Widened by the slack, far above the rounding of either computation.
      const ContactTriangles::Plane& plane = tri.world_planes[wj];
      if (oneSide(plane.normal, plane.offset, pw, slack)) continue;
      const auto& Q = tri.world[wj];
      if (oneSide(pn, po, Q, slack)) continue;
      if (++tests > kTriangleBudget) return PoseVerdict::kUnknown;
      if (fcl::detail::Intersect<double>::intersect_Triangle(P[0], P[1], P[2], Q[0], Q[1], Q[2], R,
                                                             T))
        return PoseVerdict::kTrianglesContact;
    }
  }
  return PoseVerdict::kTrianglesFree;
}

bool ClearanceCertifier::certifiesMotion(const Vec3& a, const Vec3& b) const {
  // The segment stays in the pose box when both ends are in it (a box is convex).
  if (!posable(a) || !posable(b)) return false;
  const double la = clearanceLowerBound(a);
  if (la <= robot_radius_) return false;
  const double lb = clearanceLowerBound(b);
  if (lb <= robot_radius_) return false;
  return certifySegment(a, la, b, lb, kMaxDepth);
}

bool ClearanceCertifier::certifySegment(const Vec3& a, double la, const Vec3& b, double lb,
                                        int depth) const {
  const double len = (b - a).norm();
  if (0.5 * (la + lb - len) > robot_radius_) return true;
  if (depth == 0) return false;
  const Vec3 m = 0.5 * (a + b);
  const double lm = clearanceLowerBound(m);
  if (lm <= robot_radius_) return false;
  return certifySegment(a, la, m, lm, depth - 1) && certifySegment(m, lm, b, lb, depth - 1);
}

}  // namespace voxprm
