#include "voxprm/scene/ply_export.h"

#include <cstdint>
#include <limits>
#include <sstream>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/scene/export_parts.h"

namespace voxprm {
namespace {

struct Range {
  std::string part;
  std::size_t vertex_begin, vertex_end, face_begin, face_end, edge_begin, edge_end;
};

class PlyBody {
 public:
  void vertex(const Vec3& p, Rgb8 c) {
    detail::appendRaw(vertices_, static_cast<float>(p.x()));
    detail::appendRaw(vertices_, static_cast<float>(p.y()));
    detail::appendRaw(vertices_, static_cast<float>(p.z()));
    detail::appendRaw(vertices_, c);
    ++vertex_count_;
  }
  void face(std::uint32_t base, const std::array<std::uint32_t, 3>& t) {
    detail::appendRaw(faces_, std::uint8_t{3});
    for (const auto i : t) detail::appendRaw(faces_, static_cast<std::int32_t>(base + i));
    ++face_count_;
  }
  void edge(std::uint32_t a, std::uint32_t b, Rgb8 c) {
    detail::appendRaw(edges_, static_cast<std::int32_t>(a));
    detail::appendRaw(edges_, static_cast<std::int32_t>(b));
    detail::appendRaw(edges_, c);
    ++edge_count_;
  }
  void mesh(const std::string& part, const TriangleMesh& m, const Pose& X, Rgb8 c) {
    const Range r0 = begin(part);
    const auto base = static_cast<std::uint32_t>(vertex_count_);
    for (const Vec3& v : m.vertices) vertex(X.apply(v), c);
    for (const auto& t : m.triangles) face(base, t);
    end(r0);
  }

  Range begin(const std::string& part) const {
    return {part, vertex_count_, 0, face_count_, 0, edge_count_, 0};
  }
  void end(Range r) {
    r.vertex_end = vertex_count_;
    r.face_end = face_count_;
    r.edge_end = edge_count_;
    ranges_.push_back(std::move(r));
  }
  [[nodiscard]] std::size_t vertexCount() const { return vertex_count_; }

  [[nodiscard]] std::string finish(const std::string& title) const {
    std::ostringstream h;
    h << "ply\nformat binary_little_endian 1.0\ncomment voxprm scene";
    if (!title.empty()) h << ": " << oneLine(title);
    h << "\ncomment parts: name vertices [begin,end) faces [begin,end) edges [begin,end)\n";
    for (const Range& r : ranges_)
      h << "comment part " << oneLine(r.part) << " vertices " << r.vertex_begin << ' '
        << r.vertex_end << " faces " << r.face_begin << ' ' << r.face_end << " edges "
        << r.edge_begin << ' ' << r.edge_end << '\n';
    h << "element vertex " << vertex_count_
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (face_count_ > 0)
      h << "element face " << face_count_ << "\nproperty list uchar int vertex_indices\n";
    if (edge_count_ > 0)
      h << "element edge " << edge_count_
        << "\nproperty int vertex1\nproperty int vertex2\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    h << "end_header\n";
    std::string out = h.str();
    out.reserve(out.size() + vertices_.size() + faces_.size() + edges_.size());
    out += vertices_;
    out += faces_;
    out += edges_;
    return out;
  }

 private:
  static std::string oneLine(std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return s;
  }

  std::string vertices_, faces_, edges_;
  std::size_t vertex_count_{0}, face_count_{0}, edge_count_{0};
  std::vector<Range> ranges_;
};

}  // namespace

std::string plyBytes(const Scene& scene, const ExportOptions& options) {
  checkScene(scene);
  const std::vector<detail::RobotInstance> robots = detail::robotInstances(scene, options);
  std::size_t total = scene.world.vertices.size() + robots.size() * scene.robot.vertices.size();
  for (const PointSet& p : scene.point_sets) total += p.positions.size();
  for (const LineSet& l : scene.line_sets) total += 2 * l.segments.size();
  if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError("PLY export: " + std::to_string(total) +
                     " vertices do not fit PLY's 32-bit int indices");

  PlyBody body;
  if (!scene.world.vertices.empty()) body.mesh("world", scene.world, Pose{}, kWorldColor);
  if (!scene.robot.vertices.empty())
    for (const auto& r : robots) body.mesh("robot_" + r.name, scene.robot, r.pose, r.color);
  for (const PointSet& p : scene.point_sets) {
    const Range r0 = body.begin("points " + p.name);
    const std::vector<Rgb8> colors = pointColors(p);
    for (std::size_t i = 0; i < p.positions.size(); ++i) body.vertex(p.positions[i], colors[i]);
    body.end(r0);
  }
  for (const LineSet& l : scene.line_sets) {
    const Range r0 = body.begin("lines " + l.name);
    const std::vector<Rgb8> colors = segmentColors(l);
    for (std::size_t i = 0; i < l.segments.size(); ++i) {
      const auto a = static_cast<std::uint32_t>(body.vertexCount());
      body.vertex(l.segments[i][0], colors[i]);
      body.vertex(l.segments[i][1], colors[i]);
      body.edge(a, a + 1, colors[i]);
    }
    body.end(r0);
  }
  return body.finish(scene.title);
}

void writePly(const std::filesystem::path& file, const Scene& scene, const ExportOptions& options) {
  writeFileAtomic(file, plyBytes(scene, options));
}

}  // namespace voxprm
