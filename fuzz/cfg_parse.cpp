// Fuzz target: cfg text -> parseCfg -> problemFromCfg (meshes loaded through assimp).
//
// The input is the cfg file's text. Meshes resolve against a private temporary folder holding a
// small valid robot and world (OBJ), an empty file, a file of only degenerate faces, bytes that
// no importer reads, and a sub-folder, so the fuzzer reaches both the mesh errors and a complete
// problem. A mesh value with a '/' is replaced by a name that does not exist, so that the
// fuzzer cannot point assimp at arbitrary files of the machine (/dev/zero would never end).
// InputError is an accepted outcome; any other exception, a sanitizer report, or a broken
// invariant of a returned problem aborts. Invariants: unit start and goal quaternions, finite
// bounds containing the volume, start and goal, finite non-empty meshes, valid indices.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "voxprm/core/error.h"
#include "voxprm/problem/problem.h"

namespace {

namespace fs = std::filesystem;

fs::path g_dir;

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

void removeDir() {
  std::error_code ec;
  fs::remove_all(g_dir, ec);
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "cfg_parse: %s\n", what.c_str());
  std::abort();
}

void checkMesh(const voxprm::TriangleMesh& m, const char* which) {
  if (m.empty()) fail(std::string(which) + " mesh is empty");
  for (const auto& v : m.vertices)
    if (!v.allFinite()) fail(std::string(which) + " mesh has a non-finite vertex");
  for (const auto& t : m.triangles)
    for (std::uint32_t i : t)
      if (i >= m.vertices.size()) fail(std::string(which) + " mesh has an index out of range");
}

void checkPose(const voxprm::Pose& x, const voxprm::Aabb& bounds, const char* which) {
  if (!x.p.allFinite() || !bounds.contains(x.p)) fail(std::string(which) + " outside the bounds");
  if (!(std::abs(x.q.norm() - 1.0) < 1e-9))
    fail(std::string(which) + " quaternion has norm " + std::to_string(x.q.norm()));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string tmpl = (fs::temp_directory_path() / "voxprm-fuzz-cfg-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) fail("cannot make a temporary folder");
  g_dir = tmpl;
  std::atexit(removeDir);
  writeText(g_dir / "robot.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  writeText(g_dir / "world.obj",
            "v -5 -5 -1\nv 5 -5 -1\nv 5 5 -1\nv -5 5 -1\nv 0 0 3\nf 1 2 3\nf 1 3 4\nf 1 2 5\n");
  writeText(g_dir / "empty.obj", "");
  writeText(g_dir / "flat.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n");
  writeText(g_dir / "noise.stl", std::string("\x01\x02\xff\xfe not a mesh", 16));
  fs::create_directory(g_dir / "folder");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto entries = voxprm::parseCfg(text, "fuzz.cfg");
    for (auto& e : entries)
      if (e.section == "problem" && (e.key == "robot" || e.key == "world") &&
          e.value.find('/') != std::string::npos)
        e.value = "not-here.obj";
    const voxprm::Problem pb = voxprm::problemFromCfg(entries, "fuzz.cfg", g_dir);
    if (!pb.bounds.min.allFinite() || !pb.bounds.max.allFinite() || pb.bounds.empty())
      fail("bounds are empty or not finite");
    if (!pb.bounds.contains(pb.volume_cfg.min) || !pb.bounds.contains(pb.volume_cfg.max))
      fail("bounds do not contain the volume");
    checkPose(pb.start, pb.bounds, "start");
    checkPose(pb.goal, pb.bounds, "goal");
    checkMesh(pb.robot, "robot");
    checkMesh(pb.world, "world");
    if (pb.name.empty()) fail("empty problem name");
  } catch (const voxprm::InputError&) {
    // Bad input is reported, which is what must happen.
  }
  return 0;
}
