#include "voxprm/geometry/sphere_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "voxprm/core/error.h"

namespace voxprm {

namespace {
// Halving stops here: a leaf then holds larger triangles than asked, which is only looser.
constexpr std::size_t kMaxTriangles = 1 << 14;

using Tri = std::array<Vec3, 3>;

int longestEdge(const Tri& t) {
  int best = 0;
  double len = -1;
  for (int i = 0; i < 3; ++i) {
    const double l = (t[(i + 1) % 3] - t[i]).squaredNorm();
    if (l > len) {
      len = l;
      best = i;
    }
  }
  return best;
}

double longestEdgeLength(const Tri& t) {
  const int i = longestEdge(t);
  return (t[(i + 1) % 3] - t[i]).norm();
}

// Halves triangles on their longest edge until none is longer than `edge` or the cap is
// reached, longest first, so that a capped mesh is halved evenly.
std::vector<Tri> halve(const std::vector<Tri>& input, double edge) {
  std::vector<std::pair<double, Tri>> heap;
  heap.reserve(std::min(kMaxTriangles, std::max(input.size(), std::size_t{1}) * 4));
  for (const Tri& t : input) heap.emplace_back(longestEdgeLength(t), t);
  auto less = [](const auto& x, const auto& y) { return x.first < y.first; };
  std::make_heap(heap.begin(), heap.end(), less);
  while (!heap.empty() && heap.front().first > edge && heap.size() < kMaxTriangles) {
    std::pop_heap(heap.begin(), heap.end(), less);
    const Tri t = heap.back().second;
    heap.pop_back();
    const int e = longestEdge(t);
    const Vec3& a = t[e];
    const Vec3& b = t[(e + 1) % 3];
    const Vec3& c = t[(e + 2) % 3];
    const Vec3 m = 0.5 * (a + b);
    for (const Tri& half : {Tri{a, m, c}, Tri{m, b, c}}) {
      heap.emplace_back(longestEdgeLength(half), half);
      std::push_heap(heap.begin(), heap.end(), less);
    }
  }
  std::vector<Tri> out;
  out.reserve(heap.size());
  for (const auto& [len, t] : heap) out.push_back(t);
  return out;
}

struct Builder {
  std::vector<Tri> tris;
  std::vector<Vec3> centroids;
  double leaf_radius;
  SphereTree tree;

  std::int32_t build(std::vector<std::uint32_t>::iterator first,
                     std::vector<std::uint32_t>::iterator last, int depth) {
    tree.depth = std::max(tree.depth, depth);
    Aabb box;
    for (auto it = first; it != last; ++it)
      for (const Vec3& v : tris[*it]) box.extend(v);
    SphereTree::Node node;
    node.centre = box.center();
    for (auto it = first; it != last; ++it)
      for (const Vec3& v : tris[*it]) node.radius = std::max(node.radius, (v - node.centre).norm());
    const auto index = static_cast<std::int32_t>(tree.nodes.size());
    tree.nodes.push_back(node);
    if (node.radius <= leaf_radius || last - first < 2) return index;
    Aabb cbox;
    for (auto it = first; it != last; ++it) cbox.extend(centroids[*it]);
    int axis = 0;
    cbox.extent().maxCoeff(&axis);
    const auto mid = first + (last - first) / 2;
    std::nth_element(first, mid, last, [&](std::uint32_t x, std::uint32_t y) {
      return centroids[x][axis] < centroids[y][axis] ||
             (centroids[x][axis] == centroids[y][axis] && x < y);
    });
    const std::int32_t left = build(first, mid, depth + 1);
    const std::int32_t right = build(mid, last, depth + 1);
    tree.nodes[index].left = left;
    tree.nodes[index].right = right;
    return index;
  }
};
}  // namespace

std::size_t SphereTree::leafCount() const {
  return static_cast<std::size_t>(
      std::count_if(nodes.begin(), nodes.end(), [](const Node& n) { return n.leaf(); }));
}

SphereTree buildSphereTree(const TriangleMesh& mesh, double leaf_radius) {
  VOXPRM_DEMAND(leaf_radius > 0 && std::isfinite(leaf_radius),
                "sphere tree leaf radius must be positive and finite");
  Builder b;
  b.leaf_radius = leaf_radius;
  std::vector<Tri> tris;
  tris.reserve(mesh.size());
  for (std::size_t t = 0; t < mesh.size(); ++t) tris.push_back(mesh.corners(t));
  // A triangle with longest edge l fits in a sphere of radius l about its box centre only
  // loosely; halving to edges of one leaf radius leaves room for a few per leaf.
  b.tris = halve(tris, leaf_radius);
  if (b.tris.empty()) return {};
  for (const Tri& t : b.tris) b.centroids.push_back((t[0] + t[1] + t[2]) / 3.0);
  std::vector<std::uint32_t> order(b.tris.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  b.build(order.begin(), order.end(), 1);
  return std::move(b.tree);
}

}  // namespace voxprm
