#pragma once
// The roadmap graph shared by the PRM variants: poses, undirected weighted edges that may be
// unchecked (LazyPRM) or checked, union-find components, and shortest paths (bidirectional A*,
// with landmark lower bounds once computed). See roadmap.cpp for the search and its bounds.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <utility>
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
  /// The edge weight of u-v as stored: the space's distance between the poses.
  [[nodiscard]] double weight(std::uint32_t u, std::uint32_t v) const {
    return space_.distance(poses_[u], poses_[v]);
  }

  /// Union-find connectivity. Exact while no edge was removed since the last rebuild;
  /// afterwards it may say "connected" for vertices that no longer are (never the reverse).
  [[nodiscard]] bool maybeConnected(std::uint32_t u, std::uint32_t v);
  /// Recomputes the components from the current edges (O(V + E)).
  void rebuildComponents();
  /// Makes the components exact again after edges were removed: when the ends of every edge
  /// removed since the last rebuild are still connected (a bidirectional search from the two,
  /// which in a roadmap with cycles meets after a few steps), nothing changed; otherwise
  /// rebuildComponents(). @pre the components were exact before those removals
  void refreshComponents();

  /// Starts a temporary extension (a query's start and goal): the vertices added from now on
  /// and the union-find's changes are recorded, so that rollback() undoes them in time
  /// proportional to what was added (not O(V), as a copy of the union-find would cost).
  /// @pre no checkpoint active (else InternalError)
  void checkpoint();
  /// Removes the vertices added since checkpoint() and every edge that touches them, and
  /// restores the union-find as it was at checkpoint() (rebuilt, O(V + E), when
  /// rebuildComponents() ran since). Either way it is never less exact than at checkpoint().
  /// @pre a checkpoint is active (else InternalError)
  void rollback();
  [[nodiscard]] bool checkpointActive() const { return checkpoint_active_; }
  /// Removes the vertices n.. and every edge that touches them, and rebuilds the components
  /// (O(V + E)). @pre n <= vertexCount() and no checkpoint active (else InternalError)
  void truncate(std::size_t n);
  /// Exact component labels from the current edges: each vertex gets the smallest vertex index
  /// of its component (O(V + E)).
  [[nodiscard]] std::vector<std::uint32_t> componentLabels() const;
  /// The number of connected components of the current edges (O(V + E)).
  [[nodiscard]] std::size_t componentCount() const;

  /// A shortest path from `from` to `to` (edge weights: the space's distance): bidirectional
  /// A* with an average potential, whose lower bounds are the SE(3) distance and, once
  /// computeLandmarks() ran, landmark bounds (see roadmap.cpp). Exact: the path's length is
  /// the graph's shortest (up to rounding); deterministic (heap ties broken by vertex index).
  /// Not const: it reuses scratch space held by the roadmap, so one search at a time.
  /// @return the vertex sequence, or nullopt when unreachable.
  [[nodiscard]] std::optional<std::vector<std::uint32_t>> shortestPath(std::uint32_t from,
                                                                       std::uint32_t to);
  /// Vertices the last shortestPath() expanded (both directions).
  [[nodiscard]] std::size_t lastSearchExpansions() const { return search_.expanded; }

  /// Computes landmark distances for shortestPath's bounds (ALT: Goldberg & Harrelson 2005):
  /// `count` landmarks in each component, chosen farthest-first, and every vertex's graph
  /// distance to each (count + 1 passes of Dijkstra over the whole graph; count doubles a
  /// vertex). They stay valid as edges are removed and as vertices are added (the search
  /// bounds paths through the new ones by the SE(3) distance); adding an edge between two
  /// vertices both older than the landmarks drops them. count == 0 drops them.
  void computeLandmarks(unsigned count);
  /// Adopts stored landmark distances (`count` per vertex, by vertex, covering every vertex)
  /// after checking what the search's bounds need of them: finite, >= 0, and moving by at most
  /// the edge's weight (to rounding) along every edge. @return false (adopting nothing) when
  /// they fail that or have another size.
  [[nodiscard]] bool setLandmarks(unsigned count, std::vector<double> dist);
  /// The landmark distances, landmarkCount() per covered vertex, by vertex.
  [[nodiscard]] const std::vector<double>& landmarkDistances() const { return landmarks_.dist; }
  [[nodiscard]] unsigned landmarkCount() const { return landmarks_.count; }
  /// Vertices added since the landmarks beyond which shortestPath ignores them (a search
  /// bounds paths through them by a small graph of their own: roadmap.cpp).
  static constexpr std::size_t kLandmarkMaxUncovered = 128;
  /// Vertices that have landmark distances (those that existed when they were computed).
  [[nodiscard]] std::size_t landmarkCoverage() const { return landmarks_.covered; }
  /// Graph distance from vertex v to its component's landmark l, as computed (may be stale:
  /// larger distances since edges were removed). @pre l < landmarkCount(), v covered
  [[nodiscard]] double landmarkDistance(std::uint32_t v, unsigned l) const {
    return landmarks_.dist[static_cast<std::size_t>(v) * landmarks_.count + l];
  }

  /// Scratch space of distancesWithin (one per thread).
  struct LocalSearch {
    std::unordered_map<std::uint32_t, double> settled;  // exact distances found
    std::unordered_map<std::uint32_t, double> tentative;
    std::vector<std::pair<double, std::uint32_t>> heap;
  };
  /// Dijkstra from `sources` (vertex, distance to start with) that settles only vertices within
  /// `radius` and at most `max_settled` of them; `scratch.settled` then holds their exact
  /// graph distances (a vertex not in it is farther than radius, or was not reached in time).
  /// Const and thread-safe for distinct scratch (the roadmap must not change meanwhile).
  void distancesWithin(const std::vector<std::pair<std::uint32_t, double>>& sources, double radius,
                       std::size_t max_settled, LocalSearch& scratch) const;

  /// Calls f(u, v, state) once per edge (u < v), in vertex order.
  template <class F>
  void forEachEdge(F&& f) const {
    for (std::uint32_t u = 0; u < adjacency_.size(); ++u)
      for (const Arc& a : adjacency_[u])
        if (u < a.to) f(u, a.to, a.state);
  }
  /// Calls f(v, weight, state) for each edge of u (in the order they were added).
  template <class F>
  void forEachNeighbor(std::uint32_t u, F&& f) const {
    for (const Arc& a : adjacency_[u]) f(a.to, a.weight, a.state);
  }

 private:
  struct Arc {
    double weight;
    std::uint32_t to;
    EdgeState state;
  };
  struct Landmarks {
    unsigned count{0};
    std::size_t covered{0};                // vertices 0..covered-1 have rows
    std::vector<double> dist;              // covered x count, by vertex
    std::vector<std::uint32_t> component;  // each covered vertex's component when computed
  };
  /// A search's lower bounds to one target (see roadmap.cpp): the covered vertices with an
  /// edge to an uncovered one (portals; the target too when covered), each with a lower
  /// bound on its distance to the target, and one for each uncovered vertex.
  struct Portal {
    std::uint32_t vertex;
    std::uint32_t component;  // its component when the landmarks were computed
    double rest;              // lower bound on its distance to the target
  };
  struct Target {
    std::uint32_t vertex{0};
    std::vector<Portal> portals;
    std::vector<double> uncovered;  // lower bounds of vertices covered.., by index - covered
  };
  struct Label {
    double g[2];
    double potential;  // (h_to - h_from) / 2
    std::uint32_t came[2];
    std::uint32_t vertex;
    bool closed[2];
    bool pruned;  // a bound says it reaches neither end
  };
  /// Per-search state, kept to reuse its storage: labels of the vertices seen (an open-
  /// addressing map vertex -> label), the two heaps and the targets.
  struct Slot {
    std::uint32_t vertex;
    std::uint32_t label;
    std::uint32_t generation;  // the slot is empty unless it is the search's
  };
  struct Search {
    std::vector<Label> labels;
    std::vector<Slot> slots;  // a power of two, at least twice the labels
    int slot_shift{64};       // 64 - log2(slots)
    std::uint32_t generation{0};
    std::vector<std::pair<double, std::uint32_t>> heap[2];
    Target to, from;
    bool landmarks{false};
    std::size_t expanded{0};
  };

  [[nodiscard]] std::uint32_t find(std::uint32_t v);
  void unite(std::uint32_t u, std::uint32_t v);
  void setParent(std::uint32_t v, std::uint32_t p);
  void bumpRank(std::uint32_t v);
  Arc* arc(std::uint32_t u, std::uint32_t v);
  void removeFrom(std::size_t n);
  void dropLandmarksFrom(std::size_t n);
  /// The target's bounds; false when its bound graph is too large for them.
  bool prepareTarget(Target& t, std::uint32_t vertex);
  [[nodiscard]] double bound(std::uint32_t v, const Target& t) const;
  std::uint32_t labelOf(std::uint32_t v);
  /// Multi-source Dijkstra over the whole graph: distances from the nearest source.
  [[nodiscard]] std::vector<double> distancesFrom(const std::vector<std::uint32_t>& sources) const;

  Se3Space space_;
  std::vector<Pose> poses_;
  std::vector<std::vector<Arc>> adjacency_;
  std::vector<std::uint32_t> parent_;  // union-find
  std::vector<std::uint32_t> rank_;
  std::size_t edge_count_{0};
  // checkpoint(): the vertex count then, and the union-find entries changed since (index,
  // parent, rank before), unless a rebuild made them moot.
  struct UnionFindChange {
    std::uint32_t v, parent, rank;
  };
  [[nodiscard]] bool stillConnected(std::uint32_t u, std::uint32_t v) const;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> removed_;  // since the last rebuild
  bool checkpoint_active_{false};
  bool journal_valid_{false};
  std::size_t checkpoint_n_{0};
  std::vector<UnionFindChange> journal_;
  Landmarks landmarks_;
  Search search_;
};

}  // namespace voxprm
