#pragma once
// VoxelField::passageFrame's method, written once over any field type: VoxelField's default
// reads through the interface, the dense VoxelMap (final) instantiates it with its own reads
// called directly. Included only by their two source files. See voxel_field.h for the method.
#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Eigenvalues>

#include "voxprm/core/error.h"
#include "voxprm/voxel/voxel_field.h"

namespace voxprm {

template <class Field>
PassageFrame passageFrameOf(const Field& field, const GridGeometry& gd, std::size_t id,
                            int spacing) {
  VOXPRM_DEMAND(id < gd.voxelCount() && spacing >= 1, "passageFrame: bad voxel or spacing");
  PassageFrame out;
  if (field.occupied(id)) return out;
  const Vec3i c = gd.voxel(id);
  const double inv = 0.5 / gd.voxelSize();
  // The central-difference gradient at q; none when a difference leaves the grid or meets an
  // infinite distance (a world without obstacles).
  const auto gradient = [&](const Vec3i& q) -> std::optional<Vec3> {
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      const Vec3i lo = q - Vec3i::Unit(a), hi = q + Vec3i::Unit(a);
      if (!gd.contains(lo) || !gd.contains(hi)) return std::nullopt;
      g[a] = (field.voxelDistance(gd.linear(hi)) - field.voxelDistance(gd.linear(lo))) * inv;
      if (!std::isfinite(g[a])) return std::nullopt;
    }
    return g;
  };
  // The 26 neighbours (and c itself) at `step` voxels that lie in the grid, each as
  // (offset, voxel, its linear index).
  const auto neighbours = [&](int step, const auto& visit) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i d(dx, dy, dz), q = c + step * d;
          if (gd.contains(q)) visit(d, q, gd.linear(q));
        }
  };
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  int n = 0;
  neighbours(spacing, [&](const Vec3i&, const Vec3i& q, std::size_t qi) {
    if (field.occupied(qi)) return;
    if (const auto g = gradient(q)) {
      tensor += *g * g->transpose();
      ++n;
    }
  });
  if (n > 0) tensor /= n;
  // A passage one voxel wide has no gradient inside it (every difference meets a wall on both
  // sides): there the frame comes from where the walls are, the mean of u u^T over the unit
  // directions u to the occupied voxels of the 26-neighbourhood, less its isotropic part and
  // shifted so that its weakest eigenvalue is 0 (all 26 occupied give a multiple of the
  // identity, no direction). A tube then has its free axis weakest, a slot its walls' normal
  // strongest, as with the gradients. (Mathematically the shift alone would do, and one
  // eigen-solve; but in a tube the two strong directions are degenerate, and the solver's
  // choice there depends on the last bit, so this order is kept: it is the one the recorded
  // benchmarks ran.)
  constexpr double kWeakGradient = 0.05;
  if (n == 0 || tensor.trace() < kWeakGradient) {
    Eigen::Matrix3d walls = Eigen::Matrix3d::Zero();
    int walled = 0;
    neighbours(1, [&](const Vec3i& d, const Vec3i&, std::size_t qi) {
      if (d.isZero() || !field.occupied(qi)) return;
      const Vec3 u = d.cast<double>().normalized();
      walls += u * u.transpose();
      ++walled;
    });
    if (walled > 0 && walled < 26) {
      walls /= walled;
      walls -= Eigen::Matrix3d::Identity() * (walls.trace() / 3.0);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> we(walls);
      tensor = walls - Eigen::Matrix3d::Identity() * we.eigenvalues()[0];
    } else if (n == 0) {
      return out;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(tensor);  // ascending
  for (int k = 0; k < 3; ++k) {
    out.axes.col(k) = eig.eigenvectors().col(2 - k);
    out.strength[k] = std::max(0.0, eig.eigenvalues()[2 - k]);
  }
  out.valid = true;
  return out;
}

}  // namespace voxprm
