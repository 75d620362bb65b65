#pragma once
// A small scene with every kind of content, shared by the scene layer's tests.
#include <cmath>

#include "voxprm/scene/scene.h"

namespace voxprm::test {

inline Scene syntheticScene() {
  Scene s;
  s.title = "synthetic";
  s.world = makeBox({-10, -0.2, -4}, {10, 0, 4});
  s.world.append(makeBox({-1, 0, -4}, {1, 3, -2}));
  s.robot = makeBox({-0.6, -0.4, -0.4}, {0.6, 0.4, 0.4});
  for (int i = 0; i <= 6; ++i)
    s.path.push_back({Vec3(-8.0 + 2.5 * i, 0.6 + 0.1 * i, 0.3 * i),
                      Quat(Eigen::AngleAxisd(0.4 * i, Vec3(1, 2, 3).normalized()))});
  s.start = s.path.front();
  s.goal = s.path.back();
  PointSet medial;
  medial.name = "medial";
  medial.scalar_name = "clearance (world units)";
  for (int i = 0; i < 17; ++i) {
    medial.positions.emplace_back(-9.0 + i, 1.5 + 0.01 * i, 2.5);
    medial.scalars.push_back(0.05 * i);
  }
  PointSet samples;
  samples.name = "samples";
  for (int i = 0; i < 5; ++i) {
    samples.positions.emplace_back(i, 2.0, -3.0 - i);
    samples.colors.push_back({static_cast<std::uint8_t>(40 * i), 7, 200});
  }
  LineSet roadmap;
  roadmap.name = "roadmap";
  for (int i = 0; i < 6; ++i) {
    roadmap.segments.push_back({Vec3(i, 0.1, 3.0), Vec3(i + 0.5, 0.2, 3.5 + i)});
    roadmap.colors.push_back(categoricalColor(static_cast<std::size_t>(i / 2)));
  }
  s.point_sets = {medial, samples};
  s.line_sets = {roadmap};
  return s;
}

}  // namespace voxprm::test
