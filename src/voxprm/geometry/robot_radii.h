#pragma once
// Robot-aware clearance radii about the reference point (the origin of the robot's frame).
// With d the clearance of the reference point (distance to the nearest obstacle):
//   d > R  : no orientation of the robot can touch an obstacle (R = circumscribed radius);
//   d < r  : every orientation overlaps the obstacle region (r = inscribed radius), provided the
//            nearest obstacle point is inside a solid (surface contact needs the surface, so the
//            voxel sampler applies this only where the obstacle is solid).
#include "voxprm/geometry/mesh.h"

namespace voxprm {

struct RobotRadii {
  /// Largest distance from the reference point to the robot's surface (to any vertex).
  double circumscribed{0.0};
  /// Largest ball about the reference point inside the robot: distance to the nearest surface
  /// point when the reference point is inside the (closed) mesh, else 0.
  double inscribed{0.0};
  /// Whether the reference point is inside the mesh: generalized winding number >= 0.5, or, for
  /// a double-sided mesh (every triangle also given reversed, whose winding number is 0
  /// everywhere: SketchUp's COLLADA, e.g. all six OMPL.app robots here) whose one copy of each
  /// triangle is a closed surface, ray parity over that copy.
  bool reference_inside{false};
};

/// O(triangles). @pre the mesh is in the robot frame (reference point at the origin).
[[nodiscard]] RobotRadii robotRadii(const TriangleMesh& robot);

/// Root-mean-square distance of the robot's surface points from the reference point, each
/// triangle weighted by its area (so that vertex density does not matter): the mean of |x|^2
/// over a triangle (a, b, c) is (|a|^2 + |b|^2 + |c|^2 + a.b + b.c + c.a) / 6. A rotation by a
/// small angle t about a uniformly random axis moves a point x by t |u x x|, whose mean square
/// over the axes is (2/3) t^2 |x|^2, so the surface's points move sqrt(2/3) t times this radius
/// in root mean square. O(triangles); 0 for a mesh without area.
[[nodiscard]] double surfaceRmsRadius(const TriangleMesh& robot);

/// The robot's principal axes in its own frame: the eigenvectors of the surface's second moment
/// about its area centroid (each triangle weighted by its area, so that vertex density does not
/// matter), ordered by the robot's extent along them, thinnest first. A passage-aligned
/// orientation puts the thinnest axis across a slot or the longest along a tube.
struct PrincipalAxes {
  /// Columns: unit axes, thinnest (0) to longest (2); a rotation (determinant +1).
  Eigen::Matrix3d axes{Eigen::Matrix3d::Identity()};
  /// Extent (max - min of the vertices' projections) along each axis, ascending.
  Vec3 extents{Vec3::Zero()};
  /// The surface's area centroid, robot frame (the axes pass through it).
  Vec3 centroid{Vec3::Zero()};
};

/// O(triangles). A mesh without area gets the identity and zero extents.
[[nodiscard]] PrincipalAxes principalAxes(const TriangleMesh& robot);

/// Exact distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
[[nodiscard]] double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b,
                                           const Vec3& c);

/// Generalized winding number of the mesh about p (Jacobson et al. 2013): 1 inside a closed,
/// outward-oriented mesh, 0 outside, fractional for open meshes. Orientation-independent in
/// magnitude (we return |w|).
[[nodiscard]] double windingNumber(const TriangleMesh& mesh, const Vec3& p);

}  // namespace voxprm
