#pragma once
// A bounding-sphere hierarchy of a triangle mesh, for conservative clearance tests: every
// triangle lies inside every sphere on the path from its leaf to the root, so a pose whose
// spheres (some cut of the tree) are all clear of the world cannot touch it.
//
// Built top-down as a sphere-tree BVH (Hubbard, "Approximating polyhedra with spheres for
// time-critical collision detection", ACM TOG 1996, is the classic; this is the simple
// median-split variant): triangles longer than the leaf size are first halved along their
// longest edge, then each node's triangles are split at the median of their centroids along the
// longest axis of their box. A node's sphere is centred on its vertices' box with the largest
// vertex distance as radius (it holds the vertices, hence their triangles). A node becomes a
// leaf when its radius is at most the leaf radius or it holds one triangle.
// Cost: O(n log n) for n triangles after halving (the heap, and O(n) per tree level); n is capped
// (kMaxTriangles), so the leaf radius is a wish that large meshes meet only as far as the cap
// allows.
#include <cstdint>
#include <vector>

#include "voxprm/geometry/mesh.h"

namespace voxprm {

struct SphereTree {
  struct Node {
    Vec3 centre;  ///< in the mesh's frame
    double radius{0};
    std::int32_t left{-1}, right{-1};  ///< children (both -1 at a leaf)
    [[nodiscard]] bool leaf() const { return left < 0; }
  };
  std::vector<Node> nodes;  ///< nodes[0] is the root when not empty
  int depth{0};             ///< longest root-to-leaf path, in nodes

  [[nodiscard]] bool empty() const { return nodes.empty(); }
  [[nodiscard]] std::size_t leafCount() const;
};

/// The sphere tree of `mesh` with leaves of radius at most about `leaf_radius` (> 0).
/// Degenerate triangles are kept (their corners still bound the surface). Empty mesh: empty tree.
[[nodiscard]] SphereTree buildSphereTree(const TriangleMesh& mesh, double leaf_radius);

}  // namespace voxprm
