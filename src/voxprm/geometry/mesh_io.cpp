#include "voxprm/geometry/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm {
namespace {

// OMPL.app's import flags (RigidBodyGeometry::addRobotMesh / addEnvironmentMesh), plus assimp's
// structure validation, which changes nothing for a valid file but rejects out-of-range face
// indices before the other steps read them (assimp 5.2 crashes on a truncated binary PLY without
// it).
constexpr unsigned kPostFlags = aiProcess_GenNormals | aiProcess_Triangulate |
                                aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                aiProcess_OptimizeGraph;

// Reads with structure validation only, repairs what assimp's own steps assert on, then runs
// OMPL.app's steps (ApplyPostProcessing runs them in the same order as ReadFile would). The
// repair: a loader may flag a mesh as holding polygons when no face has more than 3 indices
// (assimp 5.2's PLY reader on a malformed file, found by fuzz/mesh_voxelize); Triangulate then
// aborts the process on its ai_assert. Each mesh's primitive types are recomputed from its
// faces, which is what a correct loader sets, so valid files are unchanged; a face without
// indices (which the same step would count as a polygon) is an input error.
template <class Read>
const aiScene* importChecked(Assimp::Importer& importer, const std::string& name, Read&& read) {
  const aiScene* scene = read(aiProcess_ValidateDataStructure);
  if (scene == nullptr) return nullptr;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* mesh = scene->mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned n = mesh->mFaces[f].mNumIndices;
      if (n == 0) throw InputError("mesh file '" + name + "' has a face without vertices");
      types |= n == 1   ? aiPrimitiveType_POINT
               : n == 2 ? aiPrimitiveType_LINE
               : n == 3 ? aiPrimitiveType_TRIANGLE
                        : aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
  return importer.ApplyPostProcessing(kPostFlags);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

[[noreturn]] void truncated(const std::string& name, const std::string& what, std::uint64_t need,
                            std::size_t have) {
  throw InputError("mesh file '" + name + "' is truncated: " + what + " need at least " +
                   std::to_string(need) + " bytes, the file has " + std::to_string(have));
}

// A binary STL is an 80-byte header, a uint32 triangle count n and n 50-byte records: its size
// is exactly 84 + 50 n. (A file starting with "solid" is left to assimp's ASCII reader.)
void checkBinaryStl(std::string_view bytes, const std::string& name) {
  if (bytes.empty() || bytes.substr(0, 5) == "solid") return;  // assimp reports both
  if (bytes.size() < 84)
    throw InputError("cannot read mesh file '" + name +
                     "': not an ASCII STL (no 'solid') and shorter than a binary STL's 84-byte "
                     "header (" +
                     std::to_string(bytes.size()) + " bytes)");
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);  // little-endian, as x86 and the format
  const std::uint64_t need = 84 + 50 * static_cast<std::uint64_t>(n);
  if (bytes.size() < need)
    truncated(name, "the " + std::to_string(n) + " triangles its binary STL header declares", need,
              bytes.size());
}

// A binary PLY: walks the header's elements over the body (list properties by their counts) and
// reports a body shorter than the header says, which assimp does not check.
void checkBinaryPly(std::string_view bytes, const std::string& name) {
  const auto end = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply") return;
  // assimp 5.2 loops forever on a PLY header that never ends (found by fuzz/mesh_voxelize).
  if (end == std::string_view::npos)
    throw InputError("mesh file '" + name + "' is a PLY file whose header has no 'end_header'");
  std::istringstream header{std::string(bytes.substr(0, end))};
  const auto body = bytes.find('\n', end);
  if (body == std::string_view::npos) return;
  struct Property {
    int size;        // scalar size, or the list's item size
    int count_size;  // 0 for a scalar
  };
  struct Element {
    std::string name;
    std::uint64_t count;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  bool binary = false, big_endian = false;
  const auto typeSize = [](const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
        t == "float32")
      return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  std::string line;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> word;
      binary = word != "ascii";
      big_endian = word == "binary_big_endian";
    } else if (word == "element") {
      Element e;
      if (!(ls >> e.name >> e.count)) return;  // malformed: assimp reports it
      elements.push_back(std::move(e));
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      Property p{0, 0};
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type;
        p = {typeSize(item_type), typeSize(count_type)};
        if (p.count_size == 0) return;
      } else {
        p.size = typeSize(type);
      }
      if (p.size == 0) return;
      elements.back().properties.push_back(p);
    }
  }
  if (!binary) return;
  std::uint64_t pos = body + 1;
  const std::uint64_t size = bytes.size();
  for (const Element& e : elements) {
    const bool fixed = std::all_of(e.properties.begin(), e.properties.end(),
                                   [](const Property& p) { return p.count_size == 0; });
    const std::string what = "the " + std::to_string(e.count) + " '" + e.name +
                             "' elements its binary PLY header declares";
    if (fixed) {
      std::uint64_t row = 0;
      for (const Property& p : e.properties) row += static_cast<std::uint64_t>(p.size);
      if (row > 0 && e.count > (size - pos) / row) {
        const long double need =
            static_cast<long double>(pos) + static_cast<long double>(e.count) * row;
        truncated(name, what, need > 1e19L ? UINT64_MAX : static_cast<std::uint64_t>(need),
                  bytes.size());
      }
      pos += e.count * row;
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const Property& p : e.properties) {
        if (p.count_size == 0) {
          pos += static_cast<std::uint64_t>(p.size);
        } else {
          if (pos + static_cast<std::uint64_t>(p.count_size) > size)
            truncated(name, what, pos + p.count_size, bytes.size());
          std::uint64_t n = 0;
          for (int b = 0; b < p.count_size; ++b) {
            const auto byte =
                static_cast<unsigned char>(bytes[pos + (big_endian ? b : p.count_size - 1 - b)]);
            n = (n << 8) | byte;
          }
          pos += static_cast<std::uint64_t>(p.count_size) + n * static_cast<std::uint64_t>(p.size);
        }
        if (pos > size) truncated(name, what, pos, bytes.size());
      }
    }
  }
}

// Formats whose truncation assimp does not report cleanly.
void checkComplete(std::string_view bytes, const std::string& format, const std::string& name) {
  if (format == "stl") checkBinaryStl(bytes, name);
  if (format == "ply") checkBinaryPly(bytes, name);
}

struct Walker {
  const aiScene* scene;
  const std::string& name;
  LoadedMesh out;
  aiVector3D center_sum{0, 0, 0};  // float, as OMPL.app's sceneCenter

  void walk(const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      const auto base = static_cast<std::uint32_t>(out.mesh.vertices.size());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = transform * mesh->mVertices[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          throw InputError("mesh file '" + name + "' has a non-finite vertex (mesh " +
                           std::to_string(node->mMeshes[m]) + ", vertex " + std::to_string(v) +
                           ")");
        center_sum += p;
        out.mesh.vertices.emplace_back(p.x, p.y, p.z);
      }
      out.mean_vertex_count += mesh->mNumVertices;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        ++out.file_triangles;
        const std::array<std::uint32_t, 3> tri{base + face.mIndices[0], base + face.mIndices[1],
                                               base + face.mIndices[2]};
        const auto& V = out.mesh.vertices;
        if (isDegenerate(V[tri[0]], V[tri[1]], V[tri[2]])) {
          ++out.degenerate_dropped;
          continue;
        }
        out.mesh.triangles.push_back(tri);
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], transform);
  }
};

LoadedMesh fromScene(const aiScene* scene, const std::string& name, const char* error) {
  if (scene == nullptr)
    throw InputError("cannot read mesh file '" + name +
                     "': " + (error && *error ? error : "unknown format"));
  if (scene->mRootNode == nullptr || scene->mNumMeshes == 0)
    throw InputError("mesh file '" + name + "' has no meshes");
  Walker w{scene, name, {}};
  w.walk(scene->mRootNode, aiMatrix4x4());
  if (w.out.file_triangles == 0) throw InputError("mesh file '" + name + "' has no triangles");
  if (w.out.mesh.triangles.empty())
    throw InputError("mesh file '" + name + "' has only degenerate triangles (" +
                     std::to_string(w.out.degenerate_dropped) + ")");
  if (w.out.mean_vertex_count > 0) {
    const aiVector3D c = w.center_sum / static_cast<float>(w.out.mean_vertex_count);
    w.out.vertex_mean = Vec3(c.x, c.y, c.z);
  }
  return std::move(w.out);
}

}  // namespace

LoadedMesh loadMesh(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status))
    throw InputError("cannot read mesh file '" + name + "': no such file");
  if (std::filesystem::is_directory(status))
    throw InputError("cannot read mesh file '" + name + "': it is a directory");
  if (!std::filesystem::is_regular_file(status))  // a FIFO or a device would block assimp
    throw InputError("cannot read mesh file '" + name + "': not a regular file");
  const std::string format = lower(file.extension().string());
  if (format == ".stl" || format == ".ply")
    checkComplete(readFile(file, "mesh file"), format.substr(1), name);
  Assimp::Importer importer;
  const aiScene* scene =
      importChecked(importer, name, [&](unsigned flags) { return importer.ReadFile(name, flags); });
  return fromScene(scene, name, importer.GetErrorString());
}

LoadedMesh loadMeshFromMemory(std::span<const std::byte> bytes, const std::string& format_hint,
                              const std::string& name) {
  checkComplete(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                lower(format_hint), name);
  Assimp::Importer importer;
  const aiScene* scene = importChecked(importer, name, [&](unsigned flags) {
    return importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, format_hint.c_str());
  });
  return fromScene(scene, name, importer.GetErrorString());
}

}  // namespace voxprm
