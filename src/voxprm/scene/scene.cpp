#include "voxprm/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "voxprm/core/error.h"
#include "voxprm/core/se3.h"
#include "voxprm/problem/problem.h"

namespace voxprm {
namespace {

bool finite(const Vec3& p) { return p.allFinite(); }

bool validPose(const Pose& x) {
  return finite(x.p) && x.q.coeffs().allFinite() && std::abs(x.q.norm() - 1.0) <= 1e-6;
}

void checkMesh(const TriangleMesh& m, const char* what) {
  for (const Vec3& v : m.vertices)
    VOXPRM_DEMAND(finite(v), std::string(what) + ": vertex not finite");
  for (const auto& t : m.triangles)
    for (const auto i : t)
      VOXPRM_DEMAND(i < m.vertices.size(), std::string(what) + ": triangle index out of range");
}

std::uint8_t channel(double v) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

}  // namespace

void checkScene(const Scene& s) {
  checkMesh(s.world, "scene world");
  checkMesh(s.robot, "scene robot");
  for (const Pose& x : s.path)
    VOXPRM_DEMAND(validPose(x), "scene path: pose not finite or not unit");
  if (s.start) VOXPRM_DEMAND(validPose(*s.start), "scene start: pose not finite or not unit");
  if (s.goal) VOXPRM_DEMAND(validPose(*s.goal), "scene goal: pose not finite or not unit");
  std::set<std::string> names;
  for (const PointSet& p : s.point_sets) {
    VOXPRM_DEMAND(names.insert(p.name).second, "scene: duplicate set name '" + p.name + "'");
    VOXPRM_DEMAND(p.colors.empty() || p.colors.size() == p.positions.size(),
                  "point set '" + p.name + "': colors must be empty or one per point");
    VOXPRM_DEMAND(p.scalars.empty() || p.scalars.size() == p.positions.size(),
                  "point set '" + p.name + "': scalars must be empty or one per point");
    for (const Vec3& v : p.positions)
      VOXPRM_DEMAND(finite(v), "point set '" + p.name + "': position not finite");
    VOXPRM_DEMAND(p.point_size_px > 0 && std::isfinite(p.point_size_px),
                  "point set '" + p.name + "': point size must be positive");
  }
  for (const LineSet& l : s.line_sets) {
    VOXPRM_DEMAND(names.insert(l.name).second, "scene: duplicate set name '" + l.name + "'");
    VOXPRM_DEMAND(l.colors.empty() || l.colors.size() == l.segments.size(),
                  "line set '" + l.name + "': colors must be empty or one per segment");
    for (const auto& seg : l.segments)
      VOXPRM_DEMAND(finite(seg[0]) && finite(seg[1]),
                    "line set '" + l.name + "': endpoint not finite");
  }
}

Scene sceneFromProblem(const Problem& problem, std::vector<Pose> path) {
  Scene s;
  s.title = problem.name;
  s.world = problem.world;
  s.robot = problem.robot;
  s.start = problem.start;
  s.goal = problem.goal;
  s.path = std::move(path);
  return s;
}

std::vector<double> pathParameters(const std::vector<Pose>& path) {
  const std::size_t n = path.size();
  if (n == 0) return {};
  std::vector<double> u(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    u[i] =
        u[i - 1] + (path[i].p - path[i - 1].p).norm() + rotationDistance(path[i - 1].q, path[i].q);
  const double total = u.back();
  for (std::size_t i = 1; i < n; ++i)
    u[i] = total > 0 ? u[i] / total : static_cast<double>(i) / static_cast<double>(n - 1);
  u.back() = n > 1 ? 1.0 : 0.0;
  return u;
}

Pose poseAlongPath(const std::vector<Pose>& path, const std::vector<double>& u, double at) {
  VOXPRM_DEMAND(!path.empty() && u.size() == path.size(), "poseAlongPath: empty path");
  if (path.size() == 1 || !(at > 0)) return path.front();
  if (at >= 1) return path.back();
  // First waypoint with u > at; the pose lies on the segment before it.
  const auto it = std::upper_bound(u.begin(), u.end(), at);
  const std::size_t j = std::clamp<std::size_t>(it - u.begin(), 1, path.size() - 1);
  const double span = u[j] - u[j - 1];
  const double t = span > 0 ? (at - u[j - 1]) / span : 0.0;
  Pose x;
  x.p = (1 - t) * path[j - 1].p + t * path[j].p;
  x.q = slerp(path[j - 1].q, path[j].q, t);
  return x;
}

std::vector<Pose> posesAlongPath(const std::vector<Pose>& path, std::size_t count) {
  if (path.empty() || count == 0) return {};
  const std::vector<double> u = pathParameters(path);
  std::vector<Pose> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
    out.push_back(poseAlongPath(
        path, u, count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1)));
  return out;
}

Rgb8 viridis(double t) {
  // matplotlib's viridis at 0, 1/8, ..., 1.
  static constexpr std::array<std::array<double, 3>, 9> kStops{{{68, 1, 84},
                                                                {71, 44, 122},
                                                                {59, 82, 139},
                                                                {44, 113, 142},
                                                                {33, 145, 140},
                                                                {39, 173, 129},
                                                                {92, 200, 99},
                                                                {170, 220, 50},
                                                                {253, 231, 37}}};
  if (!(t > 0)) t = 0;
  if (t > 1) t = 1;
  const double x = t * 8.0;
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), 7);
  const double f = x - static_cast<double>(i);
  const auto& a = kStops[i];
  const auto& b = kStops[i + 1];
  return {channel(a[0] + f * (b[0] - a[0])), channel(a[1] + f * (b[1] - a[1])),
          channel(a[2] + f * (b[2] - a[2]))};
}

Rgb8 categoricalColor(std::size_t i) {
  static constexpr std::array<Rgb8, 10> kTableau10{{{78, 121, 167},
                                                    {242, 142, 43},
                                                    {225, 87, 89},
                                                    {118, 183, 178},
                                                    {89, 161, 79},
                                                    {237, 201, 72},
                                                    {176, 122, 161},
                                                    {255, 157, 167},
                                                    {156, 117, 95},
                                                    {186, 176, 172}}};
  return kTableau10[i % kTableau10.size()];
}

std::vector<Rgb8> pointColors(const PointSet& set) {
  const std::size_t n = set.positions.size();
  if (set.colors.size() == n && n > 0) return set.colors;
  if (set.scalars.size() == n && n > 0) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const double v : set.scalars) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    std::vector<Rgb8> out(n);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = viridis(hi > lo ? (set.scalars[i] - lo) / (hi - lo) : 0.0);
    return out;
  }
  return std::vector<Rgb8>(n, set.color);
}

std::vector<Rgb8> segmentColors(const LineSet& set) {
  const std::size_t n = set.segments.size();
  if (set.colors.size() == n && n > 0) return set.colors;
  return std::vector<Rgb8>(n, set.color);
}

}  // namespace voxprm
