#include "voxprm/scene/gltf_export.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/scene/export_parts.h"

namespace voxprm {
namespace {

using nlohmann::json;

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kModePoints = 0;
constexpr int kModeLines = 1;
constexpr int kModeTriangles = 4;

json linearColor(Rgb8 c, double alpha) {
  return json::array({srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b), alpha});
}

/// Accumulates the binary buffer and the bufferViews/accessors that describe it.
class GltfBuilder {
 public:
  /// A VEC3 float accessor (with min and max) over the given points.
  int vec3(const std::vector<Vec3>& points, int target = kArrayBuffer, bool with_bounds = true) {
    const int view = beginView();
    std::array<float, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (const Vec3& p : points)
      for (int k = 0; k < 3; ++k) {
        const auto f = static_cast<float>(p[k]);
        detail::appendRaw(bin_, f);
        lo[k] = std::min(lo[k], f);
        hi[k] = std::max(hi[k], f);
      }
    endView(view, target);
    json a = {{"bufferView", view},
              {"componentType", kFloat},
              {"count", points.size()},
              {"type", "VEC3"}};
    if (with_bounds) {
      a["min"] = json::array({lo[0], lo[1], lo[2]});
      a["max"] = json::array({hi[0], hi[1], hi[2]});
    }
    accessors_.push_back(std::move(a));
    return static_cast<int>(accessors_.size()) - 1;
  }

  /// A VEC3 float accessor of linear colours.
  int colors(const std::vector<Rgb8>& colors) {
    std::vector<Vec3> c;
    c.reserve(colors.size());
    for (const Rgb8 x : colors)
      c.emplace_back(srgbToLinear(x.r), srgbToLinear(x.g), srgbToLinear(x.b));
    return vec3(c, kArrayBuffer, false);
  }

  /// A SCALAR uint32 index accessor over triangles.
  int indices(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
    const int view = beginView();
    std::uint32_t hi = 0, lo = std::numeric_limits<std::uint32_t>::max();
    for (const auto& t : triangles)
      for (const auto i : t) {
        detail::appendRaw(bin_, i);
        hi = std::max(hi, i);
        lo = std::min(lo, i);
      }
    endView(view, kElementArrayBuffer);
    accessors_.push_back({{"bufferView", view},
                          {"componentType", kUnsignedInt},
                          {"count", 3 * triangles.size()},
                          {"type", "SCALAR"},
                          {"min", json::array({lo})},
                          {"max", json::array({hi})}});
    return static_cast<int>(accessors_.size()) - 1;
  }

  [[nodiscard]] const std::string& bin() const { return bin_; }
  [[nodiscard]] const json& bufferViews() const { return views_; }
  [[nodiscard]] const json& accessors() const { return accessors_; }

 private:
  int beginView() {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    view_start_ = bin_.size();
    return static_cast<int>(views_.size());
  }
  void endView(int /*view*/, int target) {
    views_.push_back({{"buffer", 0},
                      {"byteOffset", view_start_},
                      {"byteLength", bin_.size() - view_start_},
                      {"target", target}});
  }

  std::string bin_;
  std::size_t view_start_{0};
  json views_ = json::array();
  json accessors_ = json::array();
};

json translationRotation(const Pose& x) {
  return {{"translation", json::array({x.p.x(), x.p.y(), x.p.z()})},
          {"rotation", json::array({x.q.x(), x.q.y(), x.q.z(), x.q.w()})}};
}

void appendChunk(std::string& out, std::uint32_t type, std::string data, char pad) {
  while (data.size() % 4 != 0) data.push_back(pad);
  detail::appendRaw(out, static_cast<std::uint32_t>(data.size()));
  detail::appendRaw(out, type);
  out += data;
}

}  // namespace

double srgbToLinear(std::uint8_t c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

std::string glbBytes(const Scene& scene, const ExportOptions& options) {
  checkScene(scene);
  GltfBuilder b;
  json materials = json::array();
  json meshes = json::array();
  json nodes = json::array();
  json roots = json::array();
  auto material = [&](const std::string& name, Rgb8 c, bool unlit) {
    json m = {
        {"name", name},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", unlit ? json::array({1.0, 1.0, 1.0, 1.0}) : linearColor(c, 1.0)},
          {"metallicFactor", 0.0},
          {"roughnessFactor", 0.9}}},
        {"doubleSided", true}};
    if (unlit) m["extensions"] = {{"KHR_materials_unlit", json::object()}};
    materials.push_back(std::move(m));
    return static_cast<int>(materials.size()) - 1;
  };
  auto mesh = [&](const std::string& name, json primitive) {
    meshes.push_back({{"name", name}, {"primitives", json::array({std::move(primitive)})}});
    return static_cast<int>(meshes.size()) - 1;
  };
  auto node = [&](json n) {
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size()) - 1;
  };
  bool used_unlit = false;

  if (!scene.world.empty()) {
    const int pos = b.vec3(scene.world.vertices);
    const int idx = b.indices(scene.world.triangles);
    const int m = mesh("world", {{"attributes", {{"POSITION", pos}}},
                                 {"indices", idx},
                                 {"material", material("world", kWorldColor, false)},
                                 {"mode", kModeTriangles}});
    roots.push_back(node({{"name", "world"}, {"mesh", m}}));
  }

  const std::vector<detail::RobotInstance> robots = detail::robotInstances(scene, options);
  if (!scene.robot.empty() && !robots.empty()) {
    const int pos = b.vec3(scene.robot.vertices);
    const int idx = b.indices(scene.robot.triangles);
    std::map<std::string, int> mesh_of_color;  // one mesh per colour, sharing the accessors
    auto robotMesh = [&](const std::string& name, Rgb8 c) {
      const auto it = mesh_of_color.find(name);
      if (it != mesh_of_color.end()) return it->second;
      const int m = mesh(name, {{"attributes", {{"POSITION", pos}}},
                                {"indices", idx},
                                {"material", material(name, c, false)},
                                {"mode", kModeTriangles}});
      mesh_of_color.emplace(name, m);
      return m;
    };
    json path_children = json::array();
    for (const auto& r : robots) {
      const bool on_path = r.name != "start" && r.name != "goal";
      json n = translationRotation(r.pose);
      n["name"] = "robot_" + r.name;
      n["mesh"] = robotMesh(on_path ? "robot" : "robot_" + r.name, r.color);
      const int id = node(std::move(n));
      (on_path ? path_children : roots).push_back(id);
    }
    if (!path_children.empty())
      roots.push_back(node({{"name", "path"}, {"children", std::move(path_children)}}));
  }

  for (const PointSet& p : scene.point_sets) {
    if (p.positions.empty()) continue;
    used_unlit = true;
    const int pos = b.vec3(p.positions);
    const int col = b.colors(pointColors(p));
    const int m = mesh("points " + p.name, {{"attributes", {{"POSITION", pos}, {"COLOR_0", col}}},
                                            {"material", material(p.name, p.color, true)},
                                            {"mode", kModePoints}});
    roots.push_back(node({{"name", p.name}, {"mesh", m}}));
  }
  for (const LineSet& l : scene.line_sets) {
    if (l.segments.empty()) continue;
    used_unlit = true;
    std::vector<Vec3> ends;
    std::vector<Rgb8> end_colors;
    const std::vector<Rgb8> colors = segmentColors(l);
    ends.reserve(2 * l.segments.size());
    end_colors.reserve(2 * l.segments.size());
    for (std::size_t i = 0; i < l.segments.size(); ++i) {
      ends.push_back(l.segments[i][0]);
      ends.push_back(l.segments[i][1]);
      end_colors.push_back(colors[i]);
      end_colors.push_back(colors[i]);
    }
    const int pos = b.vec3(ends);
    const int col = b.colors(end_colors);
    const int m = mesh("lines " + l.name, {{"attributes", {{"POSITION", pos}, {"COLOR_0", col}}},
                                           {"material", material(l.name, l.color, true)},
                                           {"mode", kModeLines}});
    roots.push_back(node({{"name", l.name}, {"mesh", m}}));
  }

  // glTF arrays may not be empty: an empty scene has no "nodes" at all.
  json root_scene = {{"name", scene.title}};
  if (!roots.empty()) root_scene["nodes"] = roots;
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "voxprm"}}},
              {"scene", 0},
              {"scenes", json::array({std::move(root_scene)})}};
  if (!nodes.empty()) doc["nodes"] = nodes;
  if (!meshes.empty()) {
    doc["meshes"] = meshes;
    doc["materials"] = materials;
    doc["accessors"] = b.accessors();
    doc["bufferViews"] = b.bufferViews();
  }
  std::string bin = b.bin();
  while (bin.size() % 4 != 0) bin.push_back('\0');
  if (!bin.empty()) doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
  if (used_unlit) doc["extensionsUsed"] = json::array({"KHR_materials_unlit"});

  std::string out;
  const std::string text = doc.dump();
  const std::size_t json_len = (text.size() + 3) / 4 * 4;
  const std::size_t total = 12 + 8 + json_len + (bin.empty() ? 0 : 8 + bin.size());
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InputError("glTF export: " + std::to_string(total) +
                     " bytes exceed the 4 GiB limit of a .glb file");
  out.reserve(total);
  detail::appendRaw(out, std::uint32_t{0x46546C67});  // "glTF"
  detail::appendRaw(out, std::uint32_t{2});
  detail::appendRaw(out, static_cast<std::uint32_t>(total));
  appendChunk(out, 0x4E4F534A, text, ' ');  // "JSON", padded with spaces
  if (!bin.empty()) appendChunk(out, 0x004E4942, std::move(bin), '\0');  // "BIN\0"
  VOXPRM_DEMAND(out.size() == total, "glb length mismatch");
  return out;
}

void writeGlb(const std::filesystem::path& file, const Scene& scene, const ExportOptions& options) {
  writeFileAtomic(file, glbBytes(scene, options));
}

}  // namespace voxprm
