#include "voxprm/scene/html_viewer.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/scene/export_parts.h"
#include "voxprm/scene/html_text.h"
#include "voxprm/scene/viewer_bundle.h"

namespace voxprm {
namespace {

using nlohmann::json;

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16 |
                            static_cast<std::uint8_t>(bytes[i + 1]) << 8 |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(kAlphabet[(v >> (6 * k)) & 63]);
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

void appendVec3(std::string& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) detail::appendRaw(out, static_cast<float>(p[k]));
}

json rgb(Rgb8 c) { return json::array({c.r, c.g, c.b}); }

json pose(const Pose& x) {
  return {{"p", json::array({x.p.x(), x.p.y(), x.p.z()})},
          {"q", json::array({x.q.x(), x.q.y(), x.q.z(), x.q.w()})}};
}

json mesh(const TriangleMesh& m) {
  std::string positions, indices;
  for (const Vec3& v : m.vertices) appendVec3(positions, v);
  for (const auto& t : m.triangles)
    for (const auto i : t) detail::appendRaw(indices, i);
  return {{"vertices", m.vertices.size()},
          {"triangles", m.triangles.size()},
          {"positions", base64(positions)},
          {"indices", base64(indices)}};
}

json sceneJson(const Scene& scene, const ViewerOptions& options) {
  json j = {{"version", 1},
            {"title", scene.title},
            {"durationS", options.duration_s},
            {"colors",
             {{"world", rgb(kWorldColor)},
              {"robot", rgb(kRobotColor)},
              {"start", rgb(kStartColor)},
              {"goal", rgb(kGoalColor)}}}};
  j["world"] = scene.world.empty() ? json(nullptr) : mesh(scene.world);
  j["robot"] = scene.robot.empty() ? json(nullptr) : mesh(scene.robot);
  j["start"] = scene.start ? pose(*scene.start) : json(nullptr);
  j["goal"] = scene.goal ? pose(*scene.goal) : json(nullptr);
  if (scene.path.empty()) {
    j["path"] = nullptr;
  } else {
    std::string positions, quaternions, u;
    for (const Pose& x : scene.path) {
      appendVec3(positions, x.p);
      for (const double c : {x.q.x(), x.q.y(), x.q.z(), x.q.w()})
        detail::appendRaw(quaternions, static_cast<float>(c));
    }
    for (const double v : pathParameters(scene.path)) detail::appendRaw(u, static_cast<float>(v));
    j["path"] = {{"count", scene.path.size()},
                 {"positions", base64(positions)},
                 {"quaternions", base64(quaternions)},
                 {"u", base64(u)}};
  }
  json ghosts = json::array();
  for (const Pose& x : posesAlongPath(scene.path, options.ghost_poses)) ghosts.push_back(pose(x));
  j["ghosts"] = std::move(ghosts);

  json points = json::array();
  for (const PointSet& p : scene.point_sets) {
    std::string positions, colors;
    for (const Vec3& v : p.positions) appendVec3(positions, v);
    for (const Rgb8 c : pointColors(p)) detail::appendRaw(colors, c);
    json s = {
        {"name", p.name},           {"count", p.positions.size()}, {"positions", base64(positions)},
        {"colors", base64(colors)}, {"sizePx", p.point_size_px},   {"visible", p.visible}};
    if (p.colors.empty() && !p.scalars.empty()) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const double v : p.scalars)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      if (lo <= hi) s["scalar"] = {{"name", p.scalar_name}, {"min", lo}, {"max", hi}};
    }
    points.push_back(std::move(s));
  }
  j["pointSets"] = std::move(points);

  json lines = json::array();
  for (const LineSet& l : scene.line_sets) {
    std::string positions, colors;
    for (const auto& seg : l.segments) {
      appendVec3(positions, seg[0]);
      appendVec3(positions, seg[1]);
    }
    for (const Rgb8 c : segmentColors(l)) detail::appendRaw(colors, c);
    lines.push_back({{"name", l.name},
                     {"count", l.segments.size()},
                     {"positions", base64(positions)},
                     {"colors", base64(colors)},
                     {"visible", l.visible}});
  }
  j["lineSets"] = std::move(lines);
  return j;
}

}  // namespace

bool htmlViewerAvailable() { return !detail::viewerBundle().empty(); }

std::string htmlViewerPage(const Scene& scene, const ViewerOptions& options) {
  if (!htmlViewerAvailable())
    throw InputError("voxprm was built without the web viewer (npm not found at build time)");
  if (!(options.duration_s > 0 && options.duration_s <= 1e6))
    throw InputError("viewer duration: must be in (0, 1e6] seconds, got " +
                     std::to_string(options.duration_s));
  checkScene(scene);
  const std::string title = scene.title.empty() ? "voxprm scene" : scene.title;
  return detail::htmlPage(title + " - voxprm", "voxprm-scene", sceneJson(scene, options).dump(),
                          detail::viewerBundle());
}

void writeHtmlViewer(const std::filesystem::path& file, const Scene& scene,
                     const ViewerOptions& options) {
  writeFileAtomic(file, htmlViewerPage(scene, options));
}

}  // namespace voxprm
