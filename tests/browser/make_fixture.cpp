// Writes the browser test's synthetic page and what the page must show:
//   voxprm_scene_fixture OUT.html OUT.json [OUT_DIR]
// With OUT_DIR it also writes synthetic.glb, synthetic.ply and empty.glb there (for the glTF
// validator).
// The scene: a floor and a wall (world), a box robot driving along x past the wall, a point set
// coloured by a scalar, a point set with one colour, and a line set coloured by category.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "voxprm/core/file_io.h"
#include "voxprm/scene/gltf_export.h"
#include "voxprm/scene/html_viewer.h"
#include "voxprm/scene/ply_export.h"
#include "voxprm/scene/scene.h"

int main(int argc, char** argv) {
  using namespace voxprm;
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: voxprm_scene_fixture OUT.html OUT.json [OUT_DIR]\n");
    return 2;
  }
  try {
    Scene s;
    s.title = "synthetic fixture";
    s.world = makeBox({-10, -0.2, -4}, {10, 0, 4});
    s.world.append(makeBox({-1, 0, -4}, {1, 3, -2}));
    s.robot = makeBox({-0.6, -0.4, -0.4}, {0.6, 0.4, 0.4});
    for (int i = 0; i <= 10; ++i)
      s.path.push_back(
          {Vec3(-8.0 + 1.6 * i, 0.6, 0.0), Quat(Eigen::AngleAxisd(0.15 * i, Vec3::UnitY()))});
    s.start = s.path.front();
    s.goal = s.path.back();
    PointSet medial{.name = "medial", .scalar_name = "clearance (world units)"};
    for (int i = 0; i < 50; ++i) {
      medial.positions.emplace_back(-9.0 + 0.36 * i, 1.5, 2.5);
      medial.scalars.push_back(0.02 * i);
    }
    PointSet samples{.name = "samples", .visible = false};
    for (int i = 0; i < 30; ++i) samples.positions.emplace_back(-9.0 + 0.6 * i, 2.0, -3.0);
    LineSet roadmap{.name = "roadmap"};
    for (int i = 0; i < 20; ++i) {
      roadmap.segments.push_back({Vec3(-9.0 + 0.9 * i, 0.1, 3.0), Vec3(-8.5 + 0.9 * i, 0.1, 3.5)});
      roadmap.colors.push_back(categoricalColor(static_cast<std::size_t>(i / 5)));
    }
    s.point_sets = {medial, samples};
    s.line_sets = {roadmap};
    writeHtmlViewer(argv[1], s, {.duration_s = 5.0, .ghost_poses = 3});

    nlohmann::json expect = {{"objectCount", 9},
                             {"objects",
                              {{{"name", "world"}, {"kind", "mesh"}, {"count", s.world.size()}},
                               {{"name", "robot"}, {"kind", "mesh"}, {"count", s.robot.size()}},
                               {{"name", "start"}, {"kind", "pose"}, {"count", 1}},
                               {{"name", "goal"}, {"kind", "pose"}, {"count", 1}},
                               {{"name", "ghosts"}, {"kind", "poses"}, {"count", 3}},
                               {{"name", "path"}, {"kind", "line"}, {"count", s.path.size()}},
                               {{"name", "medial"}, {"kind", "points"}, {"count", 50}},
                               {{"name", "samples"}, {"kind", "points"}, {"count", 30}},
                               {{"name", "roadmap"}, {"kind", "lines"}, {"count", 20}}}},
                             {"hidden", {"samples"}}};
    writeFileAtomic(argv[2], expect.dump(2) + "\n");
    if (argc == 4) {
      const std::filesystem::path dir = argv[3];
      writeGlb(dir / "synthetic.glb", s, {.robot_poses = 4});
      writePly(dir / "synthetic.ply", s, {.robot_poses = 4});
      writeGlb(dir / "empty.glb", Scene{});
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxprm_scene_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
