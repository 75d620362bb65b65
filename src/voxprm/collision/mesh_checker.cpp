// Collision checking as OMPL.app does it (omplapp FCLStateValidityChecker with OMPL 1.5's
// DiscreteMotionValidator), so that validity means the same thing here and in OMPL.
//
// Poses: FCL 0.7 tests the posed robot's BVHModel<OBBRSS> against the world's (both triangle
// soups, built once). fcl::collide is called on the geometries with a transform built on the
// stack, never through a CollisionObject: constructing one recomputes the geometry's local
// AABB (an O(vertices) write into the shared model, which would also race between threads).
// The OBBRSS mesh-mesh path (orientedMeshCollide) only reads the models, so concurrent calls
// are safe. Cost: one BVH-against-BVH traversal, O(n_robot * n_world) triangle pairs in the
// worst case, far fewer in practice (docs/benchmarks.md, "Collision checking").
#include "voxprm/collision/mesh_checker.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <string>
#include <vector>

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

fcl::Transform3d transformOf(const Pose& x) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = x.q.toRotationMatrix();
  tf.translation() = x.p;
  return tf;
}

}  // namespace

struct MeshChecker::Impl {
  std::shared_ptr<const Model> robot;
  std::shared_ptr<const Model> world;
  fcl::Transform3d world_tf{fcl::Transform3d::Identity()};
};

MeshChecker::MeshChecker(const TriangleMesh& robot, const TriangleMesh& world,
                         const Se3Space& space)
    : impl_(std::make_unique<Impl>()), space_(space), robot_rms_radius_(surfaceRmsRadius(robot)) {
  impl_->robot = buildModel(robot, "robot");
  impl_->world = buildModel(world, "world");
}

MeshChecker::~MeshChecker() = default;

double MeshChecker::clearance(const Pose& x) const {
  counts_.add(Count::kFclCalls);
  const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(impl_->robot.get(), transformOf(x), impl_->world.get(), impl_->world_tf, request,
                result);
  return result.min_distance;
}

bool MeshChecker::inContact(const Pose& x) const {
  counts_.add(Count::kFclCalls);
  const fcl::CollisionRequestd request;  // defaults, as OMPL.app: one contact, no cost
  // Reused per thread: a contact is pushed into its vector, whose storage clear() keeps.
  thread_local fcl::CollisionResultd result;
  result.clear();
  fcl::collide(impl_->robot.get(), transformOf(x), impl_->world.get(), impl_->world_tf, request,
               result);
  return result.isCollision();
}

std::optional<Validity> MeshChecker::verdictAt(const Pose& x, const Rate*, double& reach) const {
  reach = 0;
  if (!space_.satisfiesBounds(x)) return Validity::kOutOfBounds;
  return std::nullopt;
}

}  // namespace voxprm
