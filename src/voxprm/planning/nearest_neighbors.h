#pragma once
// Exact nearest neighbours over the SE(3) metric of Se3Space, with incremental insertion.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "voxprm/core/se3.h"

namespace voxprm {

/// A neighbour: its insertion index and its distance to the query.
struct Neighbor {
  std::uint32_t index{0};
  double distance{0.0};

  /// Results are ordered by (distance, index), so ties resolve the same way everywhere.
  friend bool operator<(const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
  }
  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

/// A bucket kd-tree over the position, searched with the full SE(3) distance.
///
/// Method: d(a, b) = w_t |p_a - p_b| + w_r rot(q_a, q_b) >= w_t |p_a - p_b| >= w_t dist(p_a, box),
/// so w_t times the Euclidean distance from the query position to a node's bounding box of
/// positions is a lower bound on the distance to every pose below it. Branch and bound with
/// that bound (prune only when the bound exceeds the current k-th distance) is exact; it is
/// sub-linear while the rotation term (at most w_r pi/2) is small against the spread of
/// positions. Under the PRM's robot-aware rotation weight (146 on alpha-1.5, whose positions
/// spread over 470 m) it prunes less, and the acos of the rotation terms becomes a cost of its
/// own, so a leaf computes a pose's rotation term (an acos) only when its translation term does
/// not already exceed the k-th distance (exact: fl(t + r) >= t for r >= 0; the cost:
/// docs/benchmarks.md, "Neighbours by a robot-aware metric"). The bound is also exact in
/// floating point: the per-axis gap to the box never exceeds the per-axis difference to a point
/// inside it.
///
/// Insertion descends to a leaf (O(depth)), growing node boxes; a leaf over `leaf_size` poses
/// splits at the median of its widest axis. Queries return (distance, index)-ordered results
/// identical to a linear scan's (tests/planning/nearest_neighbors_test.cpp).
class Se3NearestNeighbors {
 public:
  /// @param space the metric (weights); copied
  /// @param leaf_size poses per leaf before it splits. @pre leaf_size >= 2
  explicit Se3NearestNeighbors(const Se3Space& space, std::size_t leaf_size = 16);

  /// Adds a pose; its index is size() before the call.
  void add(const Pose& x);
  void clear();
  [[nodiscard]] std::size_t size() const { return poses_.size(); }
  [[nodiscard]] const Pose& pose(std::size_t i) const { return poses_[i]; }

  /// The min(k, size()) nearest poses, ordered by (distance, index).
  [[nodiscard]] std::vector<Neighbor> nearest(const Pose& q, std::size_t k) const;
  /// Every pose with distance <= radius, ordered by (distance, index).
  [[nodiscard]] std::vector<Neighbor> withinRadius(const Pose& q, double radius) const;

 private:
  struct Node {
    Aabb box;  // tight box of the positions below
    std::int32_t left{-1}, right{-1};
    int dim{0};
    double split{0.0};
    std::vector<std::uint32_t> items;  // leaves only
  };
  [[nodiscard]] double lowerBound(const Vec3& p, const Node& n) const;
  void splitLeaf(std::int32_t node);
  void searchNearest(std::int32_t node, const Pose& q, std::size_t k,
                     std::vector<Neighbor>& heap) const;
  void searchRadius(std::int32_t node, const Pose& q, double radius,
                    std::vector<Neighbor>& out) const;

  Se3Space space_;
  std::size_t leaf_size_;
  std::vector<Pose> poses_;
  std::vector<Node> nodes_;
};

}  // namespace voxprm
