#include "voxprm/voxel/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <optional>

#include <Eigen/Eigenvalues>

#include "voxprm/core/checks.h"
#include "voxprm/core/error.h"
#include "voxprm/core/memory.h"
#include "voxprm/core/parallel.h"
#include "voxprm/core/timer.h"
#include "voxprm/voxel/medial.h"
#include "voxprm/voxel/passage_frame_impl.h"
#include "voxprm/voxel/voxelize.h"

namespace voxprm {

void VoxelConfig::validate() const {
  requireNonNegative("voxel config voxel_size_m", voxel_size_m);
  if (voxel_size_m == 0.0) requireAtLeast("voxel config cells_longest_axis", cells_longest_axis, 1);
  requireInRange("voxel config relaxation", relaxation, kRelaxationRange);
  requireThreadCount("voxel config threads", threads, 0);
}

std::uint64_t VoxelConfig::bytesPerVoxel() const {
  return 1 + 4 + (nearest_obstacle ? 4 : 0) + (medial_distance ? 4 : 0);
}

std::uint64_t voxelMapBytes(const GridGeometry& grid, const VoxelConfig& cfg) {
  return static_cast<std::uint64_t>(grid.voxelCount()) * cfg.bytesPerVoxel();
}

GridGeometry voxelGridFor(const Aabb& box, const VoxelConfig& cfg) {
  cfg.validate();
  return cfg.voxel_size_m > 0.0 ? GridGeometry::fromVoxelSize(box, cfg.voxel_size_m)
                                : GridGeometry::fromCellsLongestAxis(box, cfg.cells_longest_axis);
}

VoxelMap VoxelMap::fromFields(const GridGeometry& grid, Metric metric, int relaxation,
                              std::span<const std::uint8_t> flags,
                              std::span<const float> distance_m,
                              std::span<const float> medial_distance_m) {
  const std::size_t n = grid.voxelCount();
  VOXPRM_DEMAND(flags.size() == n && distance_m.size() == n &&
                    (medial_distance_m.empty() || medial_distance_m.size() == n),
                "voxel map fields do not match the grid");
  VoxelMap map(grid);
  map.metric_ = metric;
  map.relaxation_ = relaxation;
  map.flags_.assign(flags.begin(), flags.end());
  map.distance_m_.assign(distance_m.begin(), distance_m.end());
  map.medial_distance_m_.assign(medial_distance_m.begin(), medial_distance_m.end());
  VoxelMapStats& st = map.stats_;
  double best = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (flags[i] & kVoxelOccupied) ++st.occupied_voxels;
    if (flags[i] & kVoxelMedial) ++st.medial_voxels;
    best = std::max(best, static_cast<double>(distance_m[i]));
  }
  st.free_voxels = n - st.occupied_voxels;
  st.max_clearance_m = best;
  st.flags_bytes = n;
  st.distance_bytes = 4 * static_cast<std::uint64_t>(n);
  st.medial_distance_bytes = 4 * static_cast<std::uint64_t>(medial_distance_m.size());
  st.buffer_bytes = st.flags_bytes + st.distance_bytes + st.medial_distance_bytes;
  return map;
}

VoxelMap buildVoxelMap(const TriangleMesh& world, const Aabb& box, const VoxelConfig& cfg) {
  Stopwatch total;
  VoxelMap map(voxelGridFor(box, cfg));
  const GridGeometry& grid = map.grid_;
  const std::size_t n = grid.voxelCount();
  const std::uint64_t bytes = voxelMapBytes(grid, cfg);
  const std::string detail =
      grid.dimsString() + " voxels at " + std::to_string(cfg.bytesPerVoxel()) + " B per voxel";
  requireMemory(bytes, cfg.memory_limit_bytes, "voxel map", detail);
  if (cfg.nearest_obstacle && n >= kNoVoxel)
    throw InputError("voxel map: nearest_obstacle needs fewer than 2^32 voxels, the grid has " +
                     grid.dimsString());
  const unsigned threads = resolveThreads(cfg.threads);
  map.metric_ = cfg.metric;
  map.relaxation_ = cfg.relaxation;
  VoxelMapStats& st = map.stats_;
  st.buffer_bytes = bytes;
  st.flags_bytes = n;
  st.distance_bytes = 4 * static_cast<std::uint64_t>(n);
  st.nearest_bytes = cfg.nearest_obstacle ? 4 * static_cast<std::uint64_t>(n) : 0;
  st.medial_distance_bytes = cfg.medial_distance ? 4 * static_cast<std::uint64_t>(n) : 0;

  auto stageDone = [&] {
    if (cfg.progress != nullptr) cfg.progress->add(n);
  };
  try {
    Stopwatch sw;
    map.flags_.resize(n);  // zeros: see HugePageAllocator
    st.surface_voxels = voxelizeSurface(world, grid, map.flags_, threads);
    st.voxelize_s = sw.seconds();
    stageDone();
    sw.reset();
    if (cfg.fill_solid)
      st.filled_voxels = fillSolid(grid, map.flags_, cfg.free_seeds_world, threads);
    if (cfg.border_as_obstacle) st.border_voxels = markBorderOccupied(grid, map.flags_);
    st.fill_s = sw.seconds();
    stageDone();
    st.occupied_voxels = st.surface_voxels + st.filled_voxels + st.border_voxels;
    st.free_voxels = n - st.occupied_voxels;

    sw.reset();
    map.distance_m_.resize(n);
    if (cfg.nearest_obstacle) map.nearest_.resize(n);
    const DistanceOptions dopt{.metric = cfg.metric,
                               .threads = threads,
                               .squared = false,
                               .scale = static_cast<float>(grid.voxelSize())};
    distanceTransform(map.flags_, kVoxelOccupied, grid.dims(), dopt, map.distance_m_, map.nearest_);
    st.distance_s = sw.seconds();
    stageDone();

    sw.reset();
    st.medial_voxels =
        markMedial(map.distance_m_, grid.dims(), cfg.relaxation, map.flags_, threads);
    // The largest clearance, as a parallel reduction.
    std::vector<float> best(threads, 0.0f);
    parallelBlocks(n, threads, [&](std::size_t b, std::size_t e, unsigned t) {
      float m = 0.0f;
      for (std::size_t v = b; v < e; ++v) m = std::max(m, map.distance_m_[v]);
      best[t] = m;
    });
    st.max_clearance_m = *std::max_element(best.begin(), best.end());
    st.medial_s = sw.seconds();
    stageDone();

    if (cfg.medial_distance) {
      sw.reset();
      map.medial_distance_m_.resize(n);
      distanceTransform(map.flags_, kVoxelMedial, grid.dims(), dopt, map.medial_distance_m_);
      st.medial_distance_s = sw.seconds();
      stageDone();
    }
    st.total_s = total.seconds();
    return map;
  } catch (const std::bad_alloc&) {
    // Under an address-space limit the threads' stacks and arenas and the stages' scratch
    // buffers, which the estimate leaves out, can tip a map that passed it.
    rethrowAllocationFailure(bytes, "voxel map", detail);
  }
}

PassageFrame VoxelMap::passageFrame(std::size_t id, int spacing) const {
  return passageFrameOf(*this, grid_, id, spacing);
}

std::vector<std::size_t> VoxelMap::select(const VoxelQuery& q) const {
  const bool use_md = q.max_medial_distance_m < std::numeric_limits<double>::infinity();
  VOXPRM_DEMAND(!use_md || !medial_distance_m_.empty(),
                "max_medial_distance_m needs a map built with medial_distance");
  Vec3i lo = Vec3i::Zero(), hi = grid_.dims() - Vec3i::Ones();
  if (q.box_world) {
    // Voxels whose centre origin + (c + 0.5) h lies in [min, max].
    const Vec3 a = grid_.toIndexSpace(q.box_world->min).array() - 0.5;
    const Vec3 b = grid_.toIndexSpace(q.box_world->max).array() - 0.5;
    for (int ax = 0; ax < 3; ++ax) {
      const double first = std::ceil(a[ax]), last = std::floor(b[ax]);
      lo[ax] = static_cast<int>(std::clamp(first, 0.0, static_cast<double>(grid_.dims()[ax])));
      hi[ax] = static_cast<int>(std::clamp(last, -1.0, static_cast<double>(grid_.dims()[ax] - 1)));
      if (!(first <= last) || lo[ax] > hi[ax]) return {};
    }
  }
  std::vector<std::size_t> out;
  const std::uint8_t need = static_cast<std::uint8_t>(q.medial_only ? kVoxelMedial : 0);
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j) {
      const std::size_t row = grid_.linear(Vec3i(0, j, k));
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::size_t v = row + static_cast<std::size_t>(i);
        const std::uint8_t f = flags_[v];
        if ((f & need) != need) continue;
        if (q.free_only && (f & kVoxelOccupied)) continue;
        const double d = distance_m_[v];
        if (d < q.min_clearance_m || d > q.max_clearance_m) continue;
        if (use_md && !(medial_distance_m_[v] <= q.max_medial_distance_m)) continue;
        out.push_back(v);
      }
    }
  return out;
}

}  // namespace voxprm
