#pragma once
// Small synthetic problems for the planner tests, built from boxes.
#include <memory>

#include "voxprm/collision/collision_checker.h"
#include "voxprm/collision/mesh_checker.h"
#include "voxprm/geometry/mesh.h"

namespace voxprm::testing {

struct SyntheticProblem {
  TriangleMesh robot;
  TriangleMesh world;
  std::unique_ptr<Se3Space> space;
  std::unique_ptr<MeshChecker> checker;
  Pose start;
  Pose goal;
};

inline Pose at(double x, double y, double z) { return Pose{Vec3(x, y, z), Quat::Identity()}; }

inline SyntheticProblem finish(TriangleMesh robot, TriangleMesh world, const Aabb& bounds,
                               Pose start, Pose goal, double fraction = 0.01) {
  SyntheticProblem p;
  p.robot = std::move(robot);
  p.world = std::move(world);
  p.space = std::make_unique<Se3Space>(bounds, Se3Weights{}, fraction);
  p.checker = std::make_unique<MeshChecker>(p.robot, p.world, *p.space);
  p.start = start;
  p.goal = goal;
  return p;
}

inline Aabb cube(double lo, double hi) { return Aabb{Vec3::Constant(lo), Vec3::Constant(hi)}; }

/// A wall across x = 5 (0.4 thick) of the 10^3 space, with a square hole of side `hole` around
/// (y, z) = (5, 5); a cube robot of side `robot`; start and goal on either side, low in y and z,
/// so the straight line hits the wall. hole = 0 closes the wall.
inline SyntheticProblem wallWithHole(double hole = 3.0, double robot = 1.0, double thickness = 0.4,
                                     double fraction = 0.01) {
  const double x0 = 5.0 - thickness / 2, x1 = 5.0 + thickness / 2;
  const double h0 = 5.0 - hole / 2, h1 = 5.0 + hole / 2;
  TriangleMesh world;
  if (hole > 0) {
    world.append(makeBox({x0, 0, 0}, {x1, h0, 10}));   // y below the hole
    world.append(makeBox({x0, h1, 0}, {x1, 10, 10}));  // y above
    world.append(makeBox({x0, h0, 0}, {x1, h1, h0}));  // z below, within the hole's y
    world.append(makeBox({x0, h0, h1}, {x1, h1, 10}));
  } else {
    world.append(makeBox({x0, -1, -1}, {x1, 11, 11}));
  }
  const double r = robot / 2;
  return finish(makeBox(Vec3::Constant(-r), Vec3::Constant(r)), std::move(world), cube(0, 10),
                at(2, 2, 2), at(8, 2, 2), fraction);
}

/// A hollow box [3, 7]^3 with 0.3-thick walls and a square slot of side 2 in its +x face; the
/// goal is inside, the start outside; cube robot of side 0.8.
inline SyntheticProblem boxWithSlot() {
  const double a = 3.0, b = 7.0, t = 0.3, s0 = 4.0, s1 = 6.0;
  TriangleMesh world;
  world.append(makeBox({a, a, a}, {a + t, b, b}));  // -x face
  world.append(makeBox({a, a, a}, {b, a + t, b}));  // -y, +y
  world.append(makeBox({a, b - t, a}, {b, b, b}));
  world.append(makeBox({a, a, a}, {b, b, a + t}));  // -z, +z
  world.append(makeBox({a, a, b - t}, {b, b, b}));
  // +x face with the slot at (y, z) in [s0, s1]^2.
  world.append(makeBox({b - t, a, a}, {b, s0, b}));
  world.append(makeBox({b - t, s1, a}, {b, b, b}));
  world.append(makeBox({b - t, s0, a}, {b, s1, s0}));
  world.append(makeBox({b - t, s0, s1}, {b, s1, b}));
  return finish(makeBox(Vec3::Constant(-0.4), Vec3::Constant(0.4)), std::move(world), cube(0, 10),
                at(9, 9, 1), at(5, 5, 5));
}

}  // namespace voxprm::testing
