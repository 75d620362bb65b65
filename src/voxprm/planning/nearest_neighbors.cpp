#include "voxprm/planning/nearest_neighbors.h"

#include <algorithm>
#include <cmath>

#include "voxprm/core/error.h"

namespace voxprm {

Se3NearestNeighbors::Se3NearestNeighbors(const Se3Space& space, std::size_t leaf_size)
    : space_(space), leaf_size_(leaf_size) {
  VOXPRM_DEMAND(leaf_size >= 2, "nearest-neighbour leaf size must be at least 2");
}

void Se3NearestNeighbors::clear() {
  poses_.clear();
  nodes_.clear();
}

void Se3NearestNeighbors::add(const Pose& x) {
  VOXPRM_DEMAND(poses_.size() < UINT32_MAX, "too many poses for the nearest-neighbour index");
  const auto index = static_cast<std::uint32_t>(poses_.size());
  poses_.push_back(x);
  if (nodes_.empty()) nodes_.emplace_back();
  std::int32_t n = 0;
  for (;;) {
    nodes_[n].box.extend(x.p);
    if (nodes_[n].left < 0) break;
    n = x.p[nodes_[n].dim] < nodes_[n].split ? nodes_[n].left : nodes_[n].right;
  }
  nodes_[n].items.push_back(index);
  if (nodes_[n].items.size() > leaf_size_) splitLeaf(n);
}

void Se3NearestNeighbors::splitLeaf(std::int32_t node) {
  Node& leaf = nodes_[node];
  int dim = 0;
  leaf.box.extent().maxCoeff(&dim);
  std::vector<double> values;
  values.reserve(leaf.items.size());
  for (auto i : leaf.items) values.push_back(poses_[i].p[dim]);
  auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  double split = *mid;
  // Left takes p < split; if that is empty (many equal values), split at the box's middle.
  if (split <= leaf.box.min[dim]) split = 0.5 * (leaf.box.min[dim] + leaf.box.max[dim]);
  if (!(split > leaf.box.min[dim])) return;  // all positions equal on the widest axis: stay
  Node left, right;
  for (auto i : leaf.items) {
    Node& side = poses_[i].p[dim] < split ? left : right;
    side.items.push_back(i);
    side.box.extend(poses_[i].p);
  }
  if (left.items.empty() || right.items.empty()) return;
  const auto l = static_cast<std::int32_t>(nodes_.size());
  nodes_.push_back(std::move(left));
  nodes_.push_back(std::move(right));
  Node& parent = nodes_[node];  // re-fetch: push_back may have moved the vector
  parent.items.clear();
  parent.items.shrink_to_fit();
  parent.left = l;
  parent.right = l + 1;
  parent.dim = dim;
  parent.split = split;
}

double Se3NearestNeighbors::lowerBound(const Vec3& p, const Node& n) const {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    double gap = 0.0;
    if (p[i] < n.box.min[i])
      gap = n.box.min[i] - p[i];
    else if (p[i] > n.box.max[i])
      gap = p[i] - n.box.max[i];
    s += gap * gap;
  }
  return space_.weights().translation * std::sqrt(s);
}

void Se3NearestNeighbors::searchNearest(std::int32_t node, const Pose& q, std::size_t k,
                                        std::vector<Neighbor>& heap) const {
  const Node& n = nodes_[node];
  if (n.left < 0) {
    for (auto i : n.items) {
      // The translation term alone already exceeds the k-th distance: the rotation term (an
      // acos, the cost of a search under a large rotation weight) cannot bring it back, since
      // fl(t + r) >= t for r >= 0. t + r is Se3Space::distance's sum.
      const double t = space_.translationTerm(q, poses_[i]);
      if (heap.size() == k && t > heap.front().distance) continue;
      const Neighbor c{i, t + space_.rotationTerm(q, poses_[i])};
      if (heap.size() < k) {
        heap.push_back(c);
        std::push_heap(heap.begin(), heap.end());
      } else if (c < heap.front()) {
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = c;
        std::push_heap(heap.begin(), heap.end());
      }
    }
    return;
  }
  const double bl = lowerBound(q.p, nodes_[n.left]);
  const double br = lowerBound(q.p, nodes_[n.right]);
  const std::int32_t first = bl <= br ? n.left : n.right;
  const std::int32_t second = bl <= br ? n.right : n.left;
  const double b2 = bl <= br ? br : bl;
  if (heap.size() < k || std::min(bl, br) <= heap.front().distance)
    searchNearest(first, q, k, heap);
  if (heap.size() < k || b2 <= heap.front().distance) searchNearest(second, q, k, heap);
}

std::vector<Neighbor> Se3NearestNeighbors::nearest(const Pose& q, std::size_t k) const {
  std::vector<Neighbor> heap;
  if (k == 0 || nodes_.empty()) return heap;
  heap.reserve(std::min(k, poses_.size()));
  searchNearest(0, q, k, heap);
  std::sort_heap(heap.begin(), heap.end());
  return heap;
}

void Se3NearestNeighbors::searchRadius(std::int32_t node, const Pose& q, double radius,
                                       std::vector<Neighbor>& out) const {
  const Node& n = nodes_[node];
  if (lowerBound(q.p, n) > radius) return;
  if (n.left < 0) {
    for (auto i : n.items) {
      const double d = space_.distance(q, poses_[i]);
      if (d <= radius) out.push_back({i, d});
    }
    return;
  }
  searchRadius(n.left, q, radius, out);
  searchRadius(n.right, q, radius, out);
}

std::vector<Neighbor> Se3NearestNeighbors::withinRadius(const Pose& q, double radius) const {
  std::vector<Neighbor> out;
  if (nodes_.empty()) return out;
  searchRadius(0, q, radius, out);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace voxprm
