// The roadmap graph and its shortest paths.
//
// Search: bidirectional A* with the average potential (Ikeda et al. 1994; Goldberg & Harrelson,
// "Computing the shortest path: A* search meets graph theory", SODA 2005, section 5): with
// consistent lower bounds h_to(v) <= d(v, to) and h_from(v) <= d(from, v), the potential
// p(v) = (h_to(v) - h_from(v)) / 2 makes the reduced weight w(u, v) - p(u) + p(v) of every
// edge non-negative in both directions, so a forward Dijkstra keyed g_f + p and a backward one
// keyed g_b - p are one bidirectional Dijkstra on the reduced graph: each round expands the
// side with the smaller key, records the best meeting mu = g_f(v) + g_b(v), and stops when the
// two smallest keys add up to mu or more (then no path is shorter than mu). Exact, like A*,
// and each side explores a region about half as deep. Heap ties go to the smaller vertex
// index, the forward side moves on equal keys: deterministic.
//
// Lower bounds (all consistent: |h(u) - h(v)| <= w(u, v) on every edge, and h(target) = 0;
// a maximum or a minimum of consistent bounds is consistent):
// - the SE(3) distance to the target (the edge weights are that metric);
// - once computeLandmarks() ran (ALT): alt(v, w) = max over landmarks l of |D_l(v) - D_l(w)|,
//   D_l the graph distances to l as computed, bounds the distance between two covered vertices
//   (those that existed then) of one component along covered vertices (the triangle
//   inequality; removing edges only lengthens distances, so stale values stay lower bounds;
//   vertices of two components have no such path). Vertices added since (a query's start and
//   goal, grown batches) are uncovered, and a path may leave the covered ones through a
//   portal (a covered vertex with an edge to an uncovered one). So each search first solves a
//   small bound graph toward its target: nodes the uncovered vertices, the portals and a
//   covered target; edges the uncovered vertices' own (their weights) and alt between covered
//   nodes of one component. Its distance b(x) to the target bounds the roadmap's from below
//   (a path splits at its uncovered vertices into edges and covered stretches, each bounded),
//   and the bound of a vertex is b(v) when uncovered, else the minimum over covered nodes p
//   of its component of alt(v, p) + b(p) (the target itself when covered: alt(v, target)),
//   each at least the SE(3) distance; infinite when nothing applies (v cannot reach the
//   target), and the search then skips v. An edge added between two covered vertices could
//   shorten distances, so it drops the landmarks. With more than kLandmarkMaxUncovered
//   uncovered vertices, or a bound graph of over kMaxBoundNodes nodes, the search uses the
//   SE(3) distance alone.
//
// Cost: an expanded vertex costs its edges, and a vertex first seen costs two bounds (each the
// SE(3) distance plus the landmark terms: count x (1 + portals in its component)). Labels live
// in an open-addressing map sized to the vertices seen, so a search costs what it explores,
// not O(V) (the storage is kept between searches).
#include "voxprm/planning/roadmap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "voxprm/core/error.h"

namespace voxprm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = UINT32_MAX;
/// Covered nodes of a bound graph beyond which the search ignores the landmarks (it costs
/// their number squared, and every bound pays those of its component).
constexpr std::size_t kMaxBoundNodes = 256;

using HeapEntry = std::pair<double, std::uint32_t>;  // (key, vertex): lexicographic ties

void heapPush(std::vector<HeapEntry>& heap, double key, std::uint32_t v) {
  heap.emplace_back(key, v);
  std::push_heap(heap.begin(), heap.end(), std::greater<>());
}
void heapPop(std::vector<HeapEntry>& heap) {
  std::pop_heap(heap.begin(), heap.end(), std::greater<>());
  heap.pop_back();
}
}  // namespace

std::uint32_t Roadmap::addVertex(const Pose& x) {
  VOXPRM_DEMAND(poses_.size() < UINT32_MAX, "roadmap vertex count overflow");
  const auto v = static_cast<std::uint32_t>(poses_.size());
  poses_.push_back(x);
  adjacency_.emplace_back();
  parent_.push_back(v);
  rank_.push_back(0);
  return v;
}

Roadmap::Arc* Roadmap::arc(std::uint32_t u, std::uint32_t v) {
  for (auto& a : adjacency_[u])
    if (a.to == v) return &a;
  return nullptr;
}

void Roadmap::addEdge(std::uint32_t u, std::uint32_t v, EdgeState state) {
  VOXPRM_DEMAND(u != v && u < poses_.size() && v < poses_.size(), "bad roadmap edge");
  if (arc(u, v) != nullptr) return;
  addNewEdge(u, v, state);
}

void Roadmap::addNewEdge(std::uint32_t u, std::uint32_t v, EdgeState state) {
  VOXPRM_DEMAND(u != v && u < poses_.size() && v < poses_.size(), "bad roadmap edge");
  // A new edge between two covered vertices may shorten their distances: the landmark
  // distances would no longer be lower bounds.
  if (u < landmarks_.covered && v < landmarks_.covered) computeLandmarks(0);
  const double w = space_.distance(poses_[u], poses_[v]);
  adjacency_[u].push_back({w, v, state});
  adjacency_[v].push_back({w, u, state});
  ++edge_count_;
  unite(u, v);
}

void Roadmap::removeEdge(std::uint32_t u, std::uint32_t v) {
  auto drop = [](std::vector<Arc>& list, std::uint32_t to) {
    auto it = std::find_if(list.begin(), list.end(), [to](const Arc& a) { return a.to == to; });
    if (it == list.end()) return false;
    list.erase(it);
    return true;
  };
  if (drop(adjacency_[u], v)) {
    drop(adjacency_[v], u);
    --edge_count_;
    removed_.emplace_back(u, v);
  }
}

void Roadmap::setEdgeState(std::uint32_t u, std::uint32_t v, EdgeState state) {
  Arc* a = arc(u, v);
  Arc* b = arc(v, u);
  VOXPRM_DEMAND(a != nullptr && b != nullptr, "no such roadmap edge");
  a->state = b->state = state;
}

EdgeState Roadmap::edgeState(std::uint32_t u, std::uint32_t v) const {
  for (const auto& a : adjacency_[u])
    if (a.to == v) return a.state;
  VOXPRM_DEMAND(false, "no such roadmap edge");
  return EdgeState::kUnchecked;
}

void Roadmap::clear() {
  poses_.clear();
  adjacency_.clear();
  parent_.clear();
  rank_.clear();
  edge_count_ = 0;
  checkpoint_active_ = false;
  journal_.clear();
  removed_.clear();
  landmarks_ = Landmarks{};
}

void Roadmap::setParent(std::uint32_t v, std::uint32_t p) {
  if (checkpoint_active_ && journal_valid_ && v < checkpoint_n_)
    journal_.push_back({v, parent_[v], rank_[v]});
  parent_[v] = p;
}

void Roadmap::bumpRank(std::uint32_t v) {
  if (checkpoint_active_ && journal_valid_ && v < checkpoint_n_)
    journal_.push_back({v, parent_[v], rank_[v]});
  ++rank_[v];
}

std::uint32_t Roadmap::find(std::uint32_t v) {
  while (parent_[v] != v) {
    setParent(v, parent_[parent_[v]]);  // path halving
    v = parent_[v];
  }
  return v;
}

void Roadmap::unite(std::uint32_t u, std::uint32_t v) {
  const auto ru = find(u), rv = find(v);
  if (ru == rv) return;
  if (rank_[ru] < rank_[rv]) {
    setParent(ru, rv);
  } else {
    setParent(rv, ru);
    if (rank_[ru] == rank_[rv]) bumpRank(ru);
  }
}

bool Roadmap::maybeConnected(std::uint32_t u, std::uint32_t v) { return find(u) == find(v); }

bool Roadmap::stillConnected(std::uint32_t u, std::uint32_t v) const {
  // Breadth-first from both ends, one vertex at a time from the side with the smaller frontier,
  // until they meet, one side runs out (disconnected) or the budget does (treated as
  // disconnected: the caller rebuilds, which is exact either way).
  constexpr std::size_t kBudget = std::size_t{1} << 16;
  std::unordered_set<std::uint32_t> seen[2] = {{u}, {v}};
  std::vector<std::uint32_t> queue[2] = {{u}, {v}};
  std::size_t head[2] = {0, 0};
  while (head[0] < queue[0].size() && head[1] < queue[1].size()) {
    if (seen[0].size() + seen[1].size() > kBudget) return false;
    const int side = queue[0].size() - head[0] <= queue[1].size() - head[1] ? 0 : 1;
    const std::uint32_t x = queue[side][head[side]++];
    for (const Arc& a : adjacency_[x]) {
      if (seen[1 - side].contains(a.to)) return true;
      if (seen[side].insert(a.to).second) queue[side].push_back(a.to);
    }
  }
  return false;
}

void Roadmap::refreshComponents() {
  for (const auto& [u, v] : removed_) {
    if (!stillConnected(u, v)) {
      rebuildComponents();
      return;
    }
  }
  removed_.clear();
}

void Roadmap::rebuildComponents() {
  removed_.clear();
  journal_valid_ = false;  // a rollback rebuilds instead
  for (std::uint32_t v = 0; v < parent_.size(); ++v) {
    parent_[v] = v;
    rank_[v] = 0;
  }
  for (std::uint32_t u = 0; u < adjacency_.size(); ++u)
    for (const auto& a : adjacency_[u])
      if (a.to > u) unite(u, a.to);
}

void Roadmap::removeFrom(std::size_t n) {
  for (std::size_t w = n; w < poses_.size(); ++w)
    for (const Arc& a : adjacency_[w]) {
      if (a.to < w && a.to >= n) continue;  // both removed: counted once, from the larger end
      --edge_count_;
      if (a.to >= n) continue;
      // A temporary vertex's arcs were added last, so search from the back.
      auto& list = adjacency_[a.to];
      for (auto it = list.end(); it != list.begin();) {
        --it;
        if (it->to == w) {
          list.erase(it);
          break;
        }
      }
    }
  poses_.resize(n);
  adjacency_.resize(n);
  std::erase_if(removed_, [n](const auto& e) { return e.first >= n || e.second >= n; });
  dropLandmarksFrom(n);
}

void Roadmap::dropLandmarksFrom(std::size_t n) {
  // Removing vertices removes edges: the remaining distances stay lower bounds.
  if (landmarks_.covered <= n) return;
  landmarks_.covered = n;
  landmarks_.dist.resize(n * landmarks_.count);
  landmarks_.component.resize(n);
}

void Roadmap::checkpoint() {
  VOXPRM_DEMAND(!checkpoint_active_, "roadmap checkpoint already active");
  checkpoint_active_ = true;
  journal_valid_ = true;
  checkpoint_n_ = poses_.size();
  journal_.clear();
}

void Roadmap::rollback() {
  VOXPRM_DEMAND(checkpoint_active_, "roadmap rollback without a checkpoint");
  const std::size_t n = checkpoint_n_;
  removeFrom(n);
  checkpoint_active_ = false;
  parent_.resize(n);
  rank_.resize(n);
  if (journal_valid_) {
    for (auto it = journal_.rbegin(); it != journal_.rend(); ++it) {
      parent_[it->v] = it->parent;
      rank_[it->v] = it->rank;
    }
  } else {
    rebuildComponents();
  }
  journal_.clear();
}

void Roadmap::truncate(std::size_t n) {
  VOXPRM_DEMAND(n <= poses_.size(), "roadmap truncate beyond its size");
  VOXPRM_DEMAND(!checkpoint_active_, "roadmap truncate during a checkpoint");
  removeFrom(n);
  parent_.resize(n);
  rank_.resize(n);
  rebuildComponents();
}

std::vector<std::uint32_t> Roadmap::componentLabels() const {
  std::vector<std::uint32_t> label(poses_.size(), kNone);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t s = 0; s < poses_.size(); ++s) {
    if (label[s] != kNone) continue;
    label[s] = s;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      for (const Arc& a : adjacency_[u])
        if (label[a.to] == kNone) {
          label[a.to] = s;
          stack.push_back(a.to);
        }
    }
  }
  return label;
}

std::size_t Roadmap::componentCount() const {
  const auto label = componentLabels();
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < label.size(); ++v) count += label[v] == v ? 1 : 0;
  return count;
}

void Roadmap::distancesWithin(const std::vector<std::pair<std::uint32_t, double>>& sources,
                              double radius, std::size_t max_settled, LocalSearch& scratch) const {
  scratch.settled.clear();
  scratch.tentative.clear();
  scratch.heap.clear();
  for (const auto& [v, d] : sources) {
    auto [it, fresh] = scratch.tentative.try_emplace(v, d);
    if (!fresh && d >= it->second) continue;
    it->second = d;
    heapPush(scratch.heap, d, v);
  }
  while (!scratch.heap.empty() && scratch.settled.size() < max_settled) {
    const auto [du, u] = scratch.heap.front();
    heapPop(scratch.heap);
    if (du > radius) break;
    if (!scratch.settled.try_emplace(u, du).second) continue;
    for (const Arc& a : adjacency_[u]) {
      const double nd = du + a.weight;
      if (nd > radius || scratch.settled.contains(a.to)) continue;
      auto [it, fresh] = scratch.tentative.try_emplace(a.to, nd);
      if (!fresh && nd >= it->second) continue;
      it->second = nd;
      heapPush(scratch.heap, nd, a.to);
    }
  }
}

// ---- landmarks ------------------------------------------------------------------------------

std::vector<double> Roadmap::distancesFrom(const std::vector<std::uint32_t>& sources) const {
  std::vector<double> d(poses_.size(), kInf);
  std::vector<HeapEntry> heap;
  for (const std::uint32_t s : sources) {
    d[s] = 0.0;
    heap.emplace_back(0.0, s);
  }
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  while (!heap.empty()) {
    const auto [du, u] = heap.front();
    heapPop(heap);
    if (du > d[u]) continue;
    for (const Arc& a : adjacency_[u]) {
      const double nd = du + a.weight;
      if (nd < d[a.to]) {
        d[a.to] = nd;
        heapPush(heap, nd, a.to);
      }
    }
  }
  return d;
}

void Roadmap::computeLandmarks(unsigned count) {
  landmarks_ = Landmarks{};
  if (count == 0 || poses_.empty()) return;
  const std::size_t n = poses_.size();
  std::vector<std::uint32_t> component = componentLabels();
  // Farthest-first: the first landmark of a component is its vertex farthest from its
  // smallest one, each next the vertex farthest from those chosen (ties: smaller index).
  std::vector<std::uint32_t> sources;
  for (std::uint32_t v = 0; v < n; ++v)
    if (component[v] == v) sources.push_back(v);
  std::vector<double> nearest = distancesFrom(sources);  // to the chosen ones
  std::vector<double> dist(n * count);
  std::vector<double> best(n, -1.0);  // per component label
  std::vector<std::uint32_t> pick(n, kNone);
  for (unsigned l = 0; l < count; ++l) {
    std::fill(best.begin(), best.end(), -1.0);
    for (std::uint32_t v = 0; v < n; ++v) {
      const std::uint32_t c = component[v];
      if (nearest[v] > best[c]) {
        best[c] = nearest[v];
        pick[c] = v;
      }
    }
    sources.clear();
    for (std::uint32_t v = 0; v < n; ++v)
      if (component[v] == v) sources.push_back(pick[v]);
    const std::vector<double> d = distancesFrom(sources);
    for (std::size_t v = 0; v < n; ++v) {
      dist[v * count + l] = d[v];
      nearest[v] = l == 0 ? d[v] : std::min(nearest[v], d[v]);
    }
  }
  landmarks_.count = count;
  landmarks_.covered = n;
  landmarks_.dist = std::move(dist);
  landmarks_.component = std::move(component);
}

bool Roadmap::setLandmarks(unsigned count, std::vector<double> dist) {
  const std::size_t n = poses_.size();
  if (count == 0 || dist.size() != n * count) return false;
  for (const double d : dist)
    if (!(d >= 0.0 && d < kInf)) return false;
  // Consistency: |D(u) - D(v)| <= w(u, v) on every edge, to the rounding a Dijkstra leaves
  // (a sum of up to V weights, each rounded: relative 2^-52 per addition).
  constexpr double kRounding = 1e-12;
  for (std::uint32_t u = 0; u < n; ++u)
    for (const Arc& a : adjacency_[u]) {
      if (a.to < u) continue;
      const double* du = &dist[static_cast<std::size_t>(u) * count];
      const double* dv = &dist[static_cast<std::size_t>(a.to) * count];
      for (unsigned l = 0; l < count; ++l)
        if (std::abs(du[l] - dv[l]) > a.weight + kRounding * std::max(du[l], dv[l])) return false;
    }
  landmarks_.count = count;
  landmarks_.covered = n;
  landmarks_.dist = std::move(dist);
  landmarks_.component = componentLabels();
  return true;
}

// ---- search ---------------------------------------------------------------------------------

bool Roadmap::prepareTarget(Target& t, std::uint32_t vertex) {
  t.vertex = vertex;
  t.portals.clear();
  t.uncovered.clear();
  if (!search_.landmarks) return true;
  // The bound graph: the uncovered vertices, the portals and a covered target; its edges are
  // the uncovered vertices' own (exact weights) and, between covered nodes of one component,
  // their landmark bound. Its distances to the target bound the roadmap's from below.
  const std::size_t covered = landmarks_.covered, n = poses_.size();
  const std::size_t uncovered = n - covered;
  struct Edge {
    std::uint32_t a, b;  // nodes
    double w;
  };
  std::vector<std::uint32_t> covered_nodes;  // the vertices of nodes uncovered..
  std::vector<Edge> edges;
  auto nodeOf = [&](std::uint32_t v) -> std::uint32_t {
    if (v >= covered) return static_cast<std::uint32_t>(v - covered);
    const auto it = std::find(covered_nodes.begin(), covered_nodes.end(), v);
    if (it != covered_nodes.end())
      return static_cast<std::uint32_t>(uncovered + (it - covered_nodes.begin()));
    covered_nodes.push_back(v);
    return static_cast<std::uint32_t>(uncovered + covered_nodes.size() - 1);
  };
  const std::uint32_t target = nodeOf(vertex);
  for (std::size_t u = covered; u < n; ++u)
    for (const Arc& a : adjacency_[u])
      if (a.to < u)
        edges.push_back({nodeOf(static_cast<std::uint32_t>(u)), nodeOf(a.to), a.weight});
  if (covered_nodes.size() > kMaxBoundNodes) return false;
  const std::size_t nodes = uncovered + covered_nodes.size();
  auto alt = [&](std::uint32_t v, std::uint32_t w) {
    const unsigned count = landmarks_.count;
    const double* dv = &landmarks_.dist[static_cast<std::size_t>(v) * count];
    const double* dw = &landmarks_.dist[static_cast<std::size_t>(w) * count];
    double h = 0.0;
    for (unsigned l = 0; l < count; ++l) h = std::max(h, std::abs(dv[l] - dw[l]));
    return h;
  };
  // Dense Dijkstra from the target (the graph is small: a query's start and goal and their
  // neighbours, or a few grown batches).
  std::vector<std::vector<std::pair<std::uint32_t, double>>> near(nodes);
  for (const Edge& e : edges) {
    near[e.a].emplace_back(e.b, e.w);
    near[e.b].emplace_back(e.a, e.w);
  }
  std::vector<double> d(nodes, kInf);
  std::vector<char> done(nodes, 0);
  d[target] = 0.0;
  for (;;) {
    std::uint32_t x = kNone;
    for (std::uint32_t i = 0; i < nodes; ++i)
      if (!done[i] && d[i] < kInf && (x == kNone || d[i] < d[x])) x = i;
    if (x == kNone) break;
    done[x] = 1;
    for (const auto& [y, w] : near[x]) d[y] = std::min(d[y], d[x] + w);
    if (x < uncovered) continue;
    const std::uint32_t vx = covered_nodes[x - uncovered];
    for (std::size_t j = 0; j < covered_nodes.size(); ++j) {
      const std::uint32_t vy = covered_nodes[j];
      if (done[uncovered + j] || landmarks_.component[vy] != landmarks_.component[vx]) continue;
      d[uncovered + j] = std::min(d[uncovered + j], d[x] + alt(vx, vy));
    }
  }
  t.uncovered.assign(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(uncovered));
  for (std::size_t j = 0; j < covered_nodes.size(); ++j)
    if (d[uncovered + j] < kInf)
      t.portals.push_back(
          {covered_nodes[j], landmarks_.component[covered_nodes[j]], d[uncovered + j]});
  return true;
}

double Roadmap::bound(std::uint32_t v, const Target& t) const {
  const double e = space_.distance(poses_[v], poses_[t.vertex]);
  if (!search_.landmarks) return e;
  if (v >= landmarks_.covered) return std::max(e, t.uncovered[v - landmarks_.covered]);
  const unsigned count = landmarks_.count;
  const double* dv = &landmarks_.dist[static_cast<std::size_t>(v) * count];
  const std::uint32_t c = landmarks_.component[v];
  double h = kInf;
  for (const Portal& p : t.portals) {
    if (p.component != c) continue;
    const double* dp = &landmarks_.dist[static_cast<std::size_t>(p.vertex) * count];
    double a = 0.0;
    for (unsigned l = 0; l < count; ++l) a = std::max(a, std::abs(dv[l] - dp[l]));
    h = std::min(h, a + p.rest);
  }
  return std::max(e, h);
}

namespace {
std::size_t slotOf(std::uint32_t v, int shift) {
  return static_cast<std::size_t>((std::uint64_t{v} * 0x9E3779B97F4A7C15ull) >> shift);
}
}  // namespace

std::uint32_t Roadmap::labelOf(std::uint32_t v) {
  Search& s = search_;
  const std::size_t mask = s.slots.size() - 1;
  std::size_t i = slotOf(v, s.slot_shift);
  while (s.slots[i].generation == s.generation) {
    if (s.slots[i].vertex == v) return s.slots[i].label;
    i = (i + 1) & mask;
  }
  const auto index = static_cast<std::uint32_t>(s.labels.size());
  const double h_to = bound(v, s.to), h_from = bound(v, s.from);
  const bool pruned = std::isinf(h_to) || std::isinf(h_from);
  s.labels.push_back({{kInf, kInf},
                      pruned ? 0.0 : 0.5 * (h_to - h_from),
                      {kNone, kNone},
                      v,
                      {false, false},
                      pruned});
  s.slots[i] = {v, index, s.generation};
  if (2 * s.labels.size() > s.slots.size()) {  // grow and rehash: load at most 1/2
    s.slots.assign(2 * s.slots.size(), Slot{0, 0, 0});
    --s.slot_shift;
    s.generation = 1;
    const std::size_t wider = s.slots.size() - 1;
    for (std::uint32_t k = 0; k < s.labels.size(); ++k) {
      std::size_t j = slotOf(s.labels[k].vertex, s.slot_shift);
      while (s.slots[j].generation == s.generation) j = (j + 1) & wider;
      s.slots[j] = {s.labels[k].vertex, k, s.generation};
    }
  }
  return index;
}

std::optional<std::vector<std::uint32_t>> Roadmap::shortestPath(std::uint32_t from,
                                                                std::uint32_t to) {
  VOXPRM_DEMAND(from < poses_.size() && to < poses_.size(), "shortest path of no vertex");
  Search& s = search_;
  s.expanded = 0;
  if (from == to) return std::vector<std::uint32_t>{from};
  s.landmarks = landmarks_.count > 0 && poses_.size() - landmarks_.covered <= kLandmarkMaxUncovered;
  if (!prepareTarget(s.to, to) || !prepareTarget(s.from, from)) {
    s.landmarks = false;
    prepareTarget(s.to, to);
    prepareTarget(s.from, from);
  }
  s.labels.clear();
  constexpr int kFirstSlotBits = 10;
  if (s.slots.empty()) {
    s.slots.assign(std::size_t{1} << kFirstSlotBits, Slot{0, 0, 0});
    s.slot_shift = 64 - kFirstSlotBits;
  }
  // A new generation empties every slot; at the wrap, they are emptied for real.
  if (++s.generation == 0) {
    std::fill(s.slots.begin(), s.slots.end(), Slot{0, 0, 0});
    s.generation = 1;
  }
  s.heap[0].clear();
  s.heap[1].clear();

  const std::uint32_t ls = labelOf(from), lt = labelOf(to);
  if (s.labels[ls].pruned || s.labels[lt].pruned) return std::nullopt;
  s.labels[ls].g[0] = 0.0;
  heapPush(s.heap[0], s.labels[ls].potential, from);
  s.labels[lt].g[1] = 0.0;
  heapPush(s.heap[1], -s.labels[lt].potential, to);
  double mu = kInf;
  std::uint32_t meet = kNone;  // a label
  for (;;) {
    // Drop entries of vertices already expanded on their side.
    for (int side = 0; side < 2; ++side) {
      auto& heap = s.heap[side];
      while (!heap.empty() && s.labels[labelOf(heap.front().second)].closed[side]) heapPop(heap);
    }
    if (s.heap[0].empty() || s.heap[1].empty()) break;
    if (s.heap[0].front().first + s.heap[1].front().first >= mu) break;
    const int side = s.heap[0].front().first <= s.heap[1].front().first ? 0 : 1;
    const std::uint32_t u = s.heap[side].front().second;
    heapPop(s.heap[side]);
    const std::uint32_t lu = labelOf(u);
    s.labels[lu].closed[side] = true;
    ++s.expanded;
    const double gu = s.labels[lu].g[side];
    for (const Arc& a : adjacency_[u]) {
      const std::uint32_t lv = labelOf(a.to);
      Label& v = s.labels[lv];
      if (v.pruned || v.closed[side]) continue;
      const double ng = gu + a.weight;
      if (ng >= v.g[side]) continue;
      v.g[side] = ng;
      v.came[side] = u;
      heapPush(s.heap[side], side == 0 ? ng + v.potential : ng - v.potential, a.to);
      const double through = ng + v.g[1 - side];
      if (through < mu) {
        mu = through;
        meet = lv;
      }
    }
  }
  if (meet == kNone) return std::nullopt;
  std::vector<std::uint32_t> path;
  for (std::uint32_t v = s.labels[meet].vertex; v != kNone; v = s.labels[labelOf(v)].came[0])
    path.push_back(v);
  std::reverse(path.begin(), path.end());
  for (std::uint32_t v = s.labels[meet].came[1]; v != kNone; v = s.labels[labelOf(v)].came[1])
    path.push_back(v);
  return path;
}

}  // namespace voxprm
