#pragma once
// A problem without a solution for the CLI tests: a cube robot outside a closed cube whose goal
// inside is valid (the world is surfaces only) but unreachable.
#include <filesystem>
#include <sstream>
#include <string>

#include "cli_runner.h"
#include "voxprm/core/file_io.h"

namespace voxprm::testing {

/// Writes robot.obj, world.obj and enclosed.cfg into the scratch folder. @return the cfg
inline std::filesystem::path enclosedGoalCfg() {
  const std::filesystem::path dir = scratchDir();
  auto cubeObj = [](double lo, double hi) {
    std::ostringstream s;
    for (int i = 0; i < 8; ++i)
      s << "v " << (i & 1 ? hi : lo) << ' ' << (i & 2 ? hi : lo) << ' ' << (i & 4 ? hi : lo)
        << "\n";
    // Faces of the cube with corners indexed by bits (x, y, z), 1-based.
    s << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    return s.str();
  };
  writeFileAtomic(dir / "robot.obj", cubeObj(-0.5, 0.5));
  writeFileAtomic(dir / "world.obj", cubeObj(4.0, 6.0));
  std::ostringstream cfg;
  cfg << "[problem]\nname = enclosed\nrobot = robot.obj\nworld = world.obj\n";
  for (const char* end : {"start", "goal"}) {
    const double v = std::string(end) == "start" ? 1.0 : 5.0;
    cfg << end << ".x = " << v << "\n"
        << end << ".y = " << v << "\n"
        << end << ".z = " << v << "\n"
        << end << ".theta = 0\n"
        << end << ".axis.x = 0\n"
        << end << ".axis.y = 0\n"
        << end << ".axis.z = 1\n";
  }
  cfg << "volume.min.x = 0\nvolume.min.y = 0\nvolume.min.z = 0\n"
      << "volume.max.x = 10\nvolume.max.y = 10\nvolume.max.z = 10\n";
  writeFileAtomic(dir / "enclosed.cfg", cfg.str());
  return dir / "enclosed.cfg";
}

}  // namespace voxprm::testing
