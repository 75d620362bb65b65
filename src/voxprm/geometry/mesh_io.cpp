#include "voxprm/geometry/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <system_error>

#include "voxprm/core/error.h"

namespace voxprm {
namespace {

// OMPL.app's import flags (RigidBodyGeometry::addRobotMesh / addEnvironmentMesh).
constexpr unsigned kImportFlags = aiProcess_GenNormals | aiProcess_Triangulate |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                  aiProcess_OptimizeGraph;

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
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(name, kImportFlags);
  return fromScene(scene, name, importer.GetErrorString());
}

LoadedMesh loadMeshFromMemory(std::span<const std::byte> bytes, const std::string& format_hint,
                              const std::string& name) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, format_hint.c_str());
  return fromScene(scene, name, importer.GetErrorString());
}

}  // namespace voxprm
