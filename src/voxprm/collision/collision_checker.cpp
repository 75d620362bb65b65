// Collision checking as OMPL.app does it (omplapp FCLStateValidityChecker with OMPL 1.5's
// DiscreteMotionValidator), so that validity means the same thing here and in OMPL.
//
// Poses: FCL 0.7 tests the posed robot's BVHModel<OBBRSS> against the world's (both triangle
// soups, built once). fcl::collide is called on the geometries with a transform built on the
// stack, never through a CollisionObject: constructing one recomputes the geometry's local
// AABB (an O(vertices) write into the shared model, which would also race between threads).
// The OBBRSS mesh-mesh path (orientedMeshCollide) only reads the models, so concurrent calls
// are safe. Cost: one BVH-against-BVH traversal, O(n_robot * n_world) triangle pairs in the
// worst case, far fewer in practice: 4-45 us a check on the bundled problems (docs/benchmarks.md).
//
// Motions: DiscreteMotionValidator::checkMotion. The end state is checked first; then the n-1
// interior states i/n, n = max over components of ceil(d_i / lvs_i), are visited breadth-first
// over the bisection tree of [1, n-1] (mid = (first + last) / 2, then the left and the right
// halves), stopping at the first invalid one. The answer equals "all n states valid" (every
// index in [1, n-1] is visited exactly once); the order only decides how soon a collision is
// found, and it is kept because check counts are compared with OMPL's. With a certifier, a state
// the distance field certifies also proves free the states within its margin along the motion
// (ClearanceCertifier::decide with a rate), and those are skipped, not checked: the answer is
// still "all n states valid", with fewer checks (skippedStates counts them).
#include "voxprm/collision/collision_checker.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/geometry/robot_radii.h"

namespace voxprm {

namespace {

using Model = fcl::BVHModel<fcl::OBBRSSd>;

/// A triangle soup (three fresh vertices per triangle), as OMPL.app builds its models.
std::shared_ptr<Model> buildModel(const TriangleMesh& mesh, const char* what) {
  VOXPRM_DEMAND(!mesh.empty(), std::string("collision model without triangles: ") + what);
  std::vector<fcl::Vector3d> points;
  std::vector<fcl::Triangle> triangles;
  points.reserve(3 * mesh.size());
  triangles.reserve(mesh.size());
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto c = mesh.corners(t);
    const std::size_t base = points.size();
    for (const Vec3& v : c) points.emplace_back(v.x(), v.y(), v.z());
    triangles.emplace_back(base, base + 1, base + 2);
  }
  auto model = std::make_shared<Model>();
  VOXPRM_DEMAND(model->beginModel() == fcl::BVH_OK, "fcl beginModel failed");
  VOXPRM_DEMAND(model->addSubModel(points, triangles) == fcl::BVH_OK, "fcl addSubModel failed");
  VOXPRM_DEMAND(model->endModel() == fcl::BVH_OK, "fcl endModel failed");
  model->computeLocalAABB();
  return model;
}

/// A FIFO of bisection ranges that keeps its storage between calls on the same thread.
std::vector<std::pair<unsigned, unsigned>>& bisectionQueue() {
  thread_local std::vector<std::pair<unsigned, unsigned>> queue;
  return queue;
}

}  // namespace

const char* describe(Validity v) {
  switch (v) {
    case Validity::kValid:
      return "valid";
    case Validity::kOutOfBounds:
      return "out of bounds";
    case Validity::kInContact:
      return "in contact";
  }
  return "unknown validity";
}

struct CollisionChecker::Impl {
  std::shared_ptr<const Model> robot;
  std::shared_ptr<const Model> world;
  fcl::Transform3d world_tf{fcl::Transform3d::Identity()};
};

CollisionChecker::CollisionChecker(const TriangleMesh& robot, const TriangleMesh& world,
                                   const Se3Space& space)
    : impl_(std::make_unique<Impl>()), space_(space), robot_rms_radius_(surfaceRmsRadius(robot)) {
  impl_->robot = buildModel(robot, "robot");
  impl_->world = buildModel(world, "world");
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::resetCounters() {
  state_checks_.store(0);
  fcl_calls_.store(0);
  motion_checks_.store(0);
  certified_states_.store(0);
  certified_motions_.store(0);
  triangle_checks_.store(0);
  skipped_states_.store(0);
}

double CollisionChecker::clearance(const Pose& x) const {
  fcl_calls_.fetch_add(1, std::memory_order_relaxed);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = x.q.toRotationMatrix();
  tf.translation() = x.p;
  const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(impl_->robot.get(), tf, impl_->world.get(), impl_->world_tf, request, result);
  return result.min_distance;
}

bool CollisionChecker::inContact(const Pose& x) const {
  fcl_calls_.fetch_add(1, std::memory_order_relaxed);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = x.q.toRotationMatrix();
  tf.translation() = x.p;
  const fcl::CollisionRequestd request;  // defaults, as OMPL.app: one contact, no cost
  // Reused per thread: a contact is pushed into its vector, whose storage clear() keeps.
  thread_local fcl::CollisionResultd result;
  result.clear();
  fcl::collide(impl_->robot.get(), tf, impl_->world.get(), impl_->world_tf, request, result);
  return result.isCollision();
}

Validity CollisionChecker::classify(const Pose& x) const {
  double reach = 0;
  return classifyAt(x, nullptr, reach);
}

Validity CollisionChecker::classifyAt(const Pose& x, const Rate* rate, double& reach) const {
  state_checks_.fetch_add(1, std::memory_order_relaxed);
  if (const auto v = settleAt(x, rate, reach)) return *v;
  return inContact(x) ? Validity::kInContact : Validity::kValid;
}

std::optional<Validity> CollisionChecker::settleAt(const Pose& x, const Rate* rate,
                                                   double& reach) const {
  reach = 0;
  if (!space_.satisfiesBounds(x)) return Validity::kOutOfBounds;
  if (!certifier_) return std::nullopt;
  switch (rate == nullptr ? certifier_->decide(x)
                          : certifier_->decide(x, rate->speed, rate->turn, reach)) {
    case PoseVerdict::kCertified:
      certified_states_.fetch_add(1, std::memory_order_relaxed);
      return Validity::kValid;
    case PoseVerdict::kTrianglesFree:
      triangle_checks_.fetch_add(1, std::memory_order_relaxed);
      return Validity::kValid;
    case PoseVerdict::kTrianglesContact:
      triangle_checks_.fetch_add(1, std::memory_order_relaxed);
      return Validity::kInContact;
    case PoseVerdict::kUnknown:
      break;
  }
  return std::nullopt;
}

std::optional<bool> CollisionChecker::settle(const Pose& x) const {
  state_checks_.fetch_add(1, std::memory_order_relaxed);
  double reach = 0;
  const auto v = settleAt(x, nullptr, reach);
  if (!v) return std::nullopt;
  return *v == Validity::kValid;
}

unsigned CollisionChecker::stepsWithin(double reach, unsigned n) {
  // States i with |i - j| / n < reach are covered by state j's proof (reach is already a hair
  // short of the true bound).
  if (!(reach > 0)) return 0;
  const double steps = reach * n;
  return steps >= n ? n : static_cast<unsigned>(std::ceil(steps)) - 1;
}

bool CollisionChecker::isValid(const Pose& x) const { return classify(x) == Validity::kValid; }

unsigned CollisionChecker::segmentCount(const Pose& a, const Pose& b, double segment_scale) const {
  VOXPRM_DEMAND(segment_scale > 0 && std::isfinite(segment_scale),
                "motion segment scale must be positive and finite");
  if (segment_scale == 1.0) return space_.validSegmentCount(a, b);
  const double nt = std::ceil((a.p - b.p).norm() / (space_.translationSegment() * segment_scale));
  const double nr =
      std::ceil(rotationDistance(a.q, b.q) / (space_.rotationSegment() * segment_scale));
  const double n = std::max({nt, nr, 1.0});
  VOXPRM_DEMAND(n < 1e9, "motion needs more than 1e9 segments (non-finite pose?)");
  return static_cast<unsigned>(n);
}

bool CollisionChecker::checkMotion(const Pose& a, const Pose& b, double segment_scale) const {
  return motion(a, b, segment_scale, false);
}

bool CollisionChecker::checkEdge(const Pose& a, const Pose& b) const {
  return motion(a, b, 1.0, true);
}

bool CollisionChecker::motion(const Pose& a, const Pose& b, double segment_scale,
                              bool b_valid) const {
  motion_checks_.fetch_add(1, std::memory_order_relaxed);
  // a is valid (the validator's precondition) and the bounds are a box, so a certified segment
  // with b in bounds is valid whole.
  if (motionCertified(a, b)) {
    certified_motions_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  // The motion's rate per unit fraction: slerp turns through the rotation angle
  // 2 acos|q_a . q_b| uniformly (rotationDistance is 0 exactly when slerp falls back to the end
  // rotation for every fraction). Skipped states lie on the segment between two in-bounds
  // positions, so inside the bounds' box.
  const Rate rate{(b.p - a.p).norm(), 2.0 * rotationDistance(a.q, b.q)};
  double reach = 0;
  if (!b_valid) {
    if (classifyAt(b, &rate, reach) != Validity::kValid) return false;
  } else if (!space_.satisfiesBounds(b)) {
    return false;  // not the valid pose the caller promised; the bounds test costs nothing
  } else if (certifier_) {
    reach = std::max(0.0, certifier_->certifiedReach(b, rate.speed, rate.turn));
  }
  const unsigned n = segmentCount(a, b, segment_scale);
  if (n < 2) return true;
  // Interior states 1..n-1 not covered by b's proof (from n down) or by a's (from 0 up; a's
  // pose as the interpolation gives it, so that it is the one its neighbours turn from).
  const unsigned by_b = stepsWithin(reach, n);
  unsigned first = 1;
  const unsigned last = by_b >= n - 1 ? 0 : n - 1 - by_b;
  if (certifier_ && first <= last)
    first += stepsWithin(
        certifier_->certifiedReach(space_.interpolate(a, b, 0.0), rate.speed, rate.turn), n);
  if (first > last) {
    skipped_states_.fetch_add(n - 1, std::memory_order_relaxed);
    return true;
  }
  std::uint64_t checked = 0;
  auto& queue = bisectionQueue();
  queue.clear();
  queue.emplace_back(first, last);
  // Every range pushed is non-empty and ranges never overlap, so at most n - 1 are pushed.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    const unsigned mid = (lo + hi) / 2;
    ++checked;
    if (classifyAt(space_.interpolate(a, b, static_cast<double>(mid) / n), &rate, reach) !=
        Validity::kValid)
      return false;
    const unsigned k = stepsWithin(reach, n);
    if (mid > lo + k) queue.emplace_back(lo, mid - k - 1);
    if (hi > mid + k) queue.emplace_back(mid + k + 1, hi);
  }
  skipped_states_.fetch_add(n - 1 - checked, std::memory_order_relaxed);
  return true;
}

MotionFault CollisionChecker::firstInvalid(const Pose& a, const Pose& b,
                                           double segment_scale) const {
  motion_checks_.fetch_add(1, std::memory_order_relaxed);
  const unsigned n = segmentCount(a, b, segment_scale);
  MotionFault fault;
  fault.segments = n;
  for (unsigned i = 1; i <= n; ++i) {
    const Pose x = i == n ? b : space_.interpolate(a, b, static_cast<double>(i) / n);
    const Validity v = classify(x);
    if (v != Validity::kValid) {
      fault.valid = false;
      fault.index = i;
      fault.t = static_cast<double>(i) / n;
      fault.pose = x;
      fault.reason = v;
      return fault;
    }
  }
  return fault;
}

double CollisionChecker::firstInvalidFraction(const Pose& a, const Pose& b,
                                              double segment_scale) const {
  const MotionFault f = firstInvalid(a, b, segment_scale);
  return f.valid ? 1.0 : static_cast<double>(f.index - 1) / f.segments;
}

}  // namespace voxprm
