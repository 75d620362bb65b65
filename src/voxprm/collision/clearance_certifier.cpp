#include "voxprm/collision/clearance_certifier.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {
constexpr int kMaxDepth = 8;
}  // namespace

ClearanceCertifier::ClearanceCertifier(std::shared_ptr<const VoxelMap> map, double robot_radius_m,
                                       const Aabb& world_bounds, SphereTree spheres)
    : map_(std::move(map)),
      robot_radius_(robot_radius_m),
      half_diagonal_(0.5 * std::sqrt(3.0) * map_->voxelSize()),
      grid_box_(map_->grid().bounds()),
      spheres_(std::move(spheres)) {
  VOXPRM_DEMAND(map_ != nullptr, "certifier needs a voxel map");
  VOXPRM_DEMAND(map_->metric() == Metric::euclidean,
                "certification needs the Euclidean distance field");
  VOXPRM_DEMAND(robot_radius_m >= 0, "robot radius must be non-negative");
  // spheresClear's stack holds at most one pending sibling per level.
  VOXPRM_DEMAND(spheres_.depth < 62, "sphere tree deeper than the certifier's stack");
  world_inside_grid_ = !world_bounds.empty() &&
                       (world_bounds.min.array() >= grid_box_.min.array()).all() &&
                       (world_bounds.max.array() <= grid_box_.max.array()).all();
}

double ClearanceCertifier::clearanceLowerBound(const Vec3& p) const {
  const auto id = map_->grid().linearAt(p);
  if (!id) return -1.0;  // outside the grid: nothing known
  if (map_->occupied(*id)) return -1.0;
  const double f = map_->distance()[*id];
  const Vec3 c = map_->grid().centre(*id);
  double bound = f - half_diagonal_ - (p - c).norm();
  if (!world_inside_grid_) {
    const double to_face = std::min((p - grid_box_.min).minCoeff(), (grid_box_.max - p).minCoeff());
    bound = std::min(bound, to_face);
  }
  return bound;
}

bool ClearanceCertifier::spheresClear(const Pose& x) const {
  if (spheres_.empty()) return false;
  const Eigen::Matrix3d rot = x.q.toRotationMatrix();
  int budget = kSphereBudget;
  auto margin = [&](const SphereTree::Node& n) {
    --budget;
    return clearanceLowerBound(rot * n.centre + x.p) - n.radius;
  };
  if (margin(spheres_.nodes[0]) > 0) return true;
  // Depth-first over the spheres that are not clear (a clear sphere's subtree is done); the
  // stack holds at most one pending sibling per level.
  std::array<std::int32_t, 64> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const SphereTree::Node& node = spheres_.nodes[stack[--top]];
    if (node.leaf() || budget < 2) return false;
    const double ml = margin(spheres_.nodes[node.left]);
    const double mr = margin(spheres_.nodes[node.right]);
    // The child nearer to failing is visited first (pushed last), so a pose in contact is
    // given up soon.
    if (ml <= 0 && mr <= 0) {
      stack[top++] = ml < mr ? node.right : node.left;
      stack[top++] = ml < mr ? node.left : node.right;
    } else if (ml <= 0) {
      stack[top++] = node.left;
    } else if (mr <= 0) {
      stack[top++] = node.right;
    }
  }
  return true;
}

bool ClearanceCertifier::certifiesMotion(const Vec3& a, const Vec3& b) const {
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
