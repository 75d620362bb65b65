#pragma once
// The roadmap graph shared by the PRM variants: poses, undirected weighted edges that may be
// unchecked (LazyPRM) or checked, union-find components, and A*.
#include <cstdint>
#include <optional>
#include <vector>

#include "voxprm/core/se3.h"

namespace voxprm {

enum class EdgeState : std::uint8_t { kUnchecked, kValid };

class Roadmap {
 public:
  explicit Roadmap(const Se3Space& space) : space_(space) {}

  /// @return the new vertex's index
  std::uint32_t addVertex(const Pose& x);
  /// Adds edge u-v with weight distance(u, v), and unites the components.
  void addEdge(std::uint32_t u, std::uint32_t v, EdgeState state);
  /// addEdge without the look for an existing u-v edge, which costs the degree of u: for edge
  /// lists already known to be distinct (a stored roadmap), so that a vertex of a million edges
  /// loads in linear time. @pre no edge u-v yet
  void addNewEdge(std::uint32_t u, std::uint32_t v, EdgeState state);
  /// Removes edge u-v (if present). Components become conservative until rebuildComponents().
  void removeEdge(std::uint32_t u, std::uint32_t v);
  void setEdgeState(std::uint32_t u, std::uint32_t v, EdgeState state);
  [[nodiscard]] EdgeState edgeState(std::uint32_t u, std::uint32_t v) const;
  void clear();

  [[nodiscard]] std::size_t vertexCount() const { return poses_.size(); }
  [[nodiscard]] std::size_t edgeCount() const { return edge_count_; }
  [[nodiscard]] const Pose& pose(std::uint32_t v) const { return poses_[v]; }

  /// Union-find connectivity. Exact while no edge was removed since the last rebuild;
  /// afterwards it may say "connected" for vertices that no longer are (never the reverse).
  [[nodiscard]] bool maybeConnected(std::uint32_t u, std::uint32_t v);
  /// Recomputes the components from the current edges (O(V + E)).
  void rebuildComponents();

  /// The union-find state, to undo temporary vertices with truncate().
  struct ComponentState {
    std::vector<std::uint32_t> parent;
    std::vector<std::uint32_t> rank;
  };
  /// A copy of the union-find state (O(V)).
  [[nodiscard]] ComponentState componentState() const { return {parent_, rank_}; }
  /// Removes the vertices n.. and every edge that touches them. The components are restored
  /// from `saved` (taken when the roadmap had n vertices: O(n + edges removed)), or rebuilt
  /// without it (O(V + E)). Either way they are never less exact than before the vertices were
  /// added. @pre n <= vertexCount(), saved (when given) has n entries (else InternalError)
  void truncate(std::size_t n, const ComponentState* saved = nullptr);
  /// Exact component labels from the current edges: each vertex gets the smallest vertex index
  /// of its component (O(V + E)).
  [[nodiscard]] std::vector<std::uint32_t> componentLabels() const;
  /// The number of connected components of the current edges (O(V + E)).
  [[nodiscard]] std::size_t componentCount() const;

  /// A* from `from` to `to` with the SE(3) distance as heuristic (admissible and consistent:
  /// it is a metric and the edge weights are that metric). Ties broken by vertex index, so the
  /// result is deterministic. @return the vertex sequence, or nullopt when unreachable.
  [[nodiscard]] std::optional<std::vector<std::uint32_t>> shortestPath(std::uint32_t from,
                                                                       std::uint32_t to) const;

  /// Calls f(u, v, state) once per edge (u < v), in vertex order.
  template <class F>
  void forEachEdge(F&& f) const {
    for (std::uint32_t u = 0; u < adjacency_.size(); ++u)
      for (const Arc& a : adjacency_[u])
        if (u < a.to) f(u, a.to, a.state);
  }

 private:
  struct Arc {
    std::uint32_t to;
    double weight;
    EdgeState state;
  };
  [[nodiscard]] std::uint32_t find(std::uint32_t v);
  Arc* arc(std::uint32_t u, std::uint32_t v);

  Se3Space space_;
  std::vector<Pose> poses_;
  std::vector<std::vector<Arc>> adjacency_;
  std::vector<std::uint32_t> parent_;  // union-find
  std::vector<std::uint32_t> rank_;
  std::size_t edge_count_{0};
};

}  // namespace voxprm
