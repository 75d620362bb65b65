#include "voxprm/planning/roadmap.h"

#include <algorithm>
#include <limits>
#include <queue>

#include "voxprm/core/error.h"

namespace voxprm {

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
  const double w = space_.distance(poses_[u], poses_[v]);
  adjacency_[u].push_back({v, w, state});
  adjacency_[v].push_back({u, w, state});
  ++edge_count_;
  const auto ru = find(u), rv = find(v);
  if (ru == rv) return;
  if (rank_[ru] < rank_[rv]) {
    parent_[ru] = rv;
  } else {
    parent_[rv] = ru;
    if (rank_[ru] == rank_[rv]) ++rank_[ru];
  }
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
}

std::uint32_t Roadmap::find(std::uint32_t v) {
  while (parent_[v] != v) {
    parent_[v] = parent_[parent_[v]];  // path halving
    v = parent_[v];
  }
  return v;
}

bool Roadmap::maybeConnected(std::uint32_t u, std::uint32_t v) { return find(u) == find(v); }

void Roadmap::rebuildComponents() {
  for (std::uint32_t v = 0; v < parent_.size(); ++v) {
    parent_[v] = v;
    rank_[v] = 0;
  }
  for (std::uint32_t u = 0; u < adjacency_.size(); ++u)
    for (const auto& a : adjacency_[u]) {
      if (a.to < u) continue;
      const auto ru = find(u), rv = find(a.to);
      if (ru == rv) continue;
      if (rank_[ru] < rank_[rv]) {
        parent_[ru] = rv;
      } else {
        parent_[rv] = ru;
        if (rank_[ru] == rank_[rv]) ++rank_[ru];
      }
    }
}

void Roadmap::truncate(std::size_t n, const ComponentState* saved) {
  VOXPRM_DEMAND(n <= poses_.size(), "roadmap truncate beyond its size");
  VOXPRM_DEMAND(saved == nullptr || (saved->parent.size() == n && saved->rank.size() == n),
                "roadmap component state of another size");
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
  if (saved != nullptr) {
    parent_ = saved->parent;
    rank_ = saved->rank;
  } else {
    parent_.resize(n);
    rank_.resize(n);
    rebuildComponents();
  }
}

std::vector<std::uint32_t> Roadmap::componentLabels() const {
  constexpr std::uint32_t kNone = UINT32_MAX;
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

std::optional<std::vector<std::uint32_t>> Roadmap::shortestPath(std::uint32_t from,
                                                                std::uint32_t to) const {
  const std::size_t n = poses_.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<double> g(n, kInf);
  std::vector<std::uint32_t> came(n, kNone);
  std::vector<bool> closed(n, false);
  using Entry = std::pair<double, std::uint32_t>;  // (f, vertex): lexicographic tie-break
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const Pose& goal = poses_[to];
  g[from] = 0.0;
  open.push({space_.distance(poses_[from], goal), from});
  while (!open.empty()) {
    const auto [f, u] = open.top();
    open.pop();
    if (closed[u]) continue;
    closed[u] = true;
    if (u == to) {
      std::vector<std::uint32_t> path;
      for (std::uint32_t v = to; v != kNone; v = came[v]) path.push_back(v);
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (const auto& a : adjacency_[u]) {
      if (closed[a.to]) continue;
      const double ng = g[u] + a.weight;
      if (ng < g[a.to]) {
        g[a.to] = ng;
        came[a.to] = u;
        open.push({ng + space_.distance(poses_[a.to], goal), a.to});
      }
    }
  }
  return std::nullopt;
}

}  // namespace voxprm
