#pragma once
// A voxel map held by Python (voxel_map.cpp binds it as voxprm.VoxelMap); plan results and
// roadmaps hand out their sampler's map as one.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "voxprm/voxel/voxel_map.h"

namespace voxprm::python {

/// A VoxelMap held by Python. Its flags, distance and medial-distance buffers are exposed as
/// read-only NumPy views (no copy; the array's base is this object, which keeps the map alive).
/// Occupancy and medial are bits of the one flag byte per voxel, which NumPy cannot view as
/// booleans: each is unpacked once, on first access, into a byte mask this object owns.
class PyVoxelMap {
 public:
  explicit PyVoxelMap(std::shared_ptr<const VoxelMap> map) : map_(std::move(map)) {}
  [[nodiscard]] const VoxelMap& map() const { return *map_; }

  [[nodiscard]] const std::vector<std::uint8_t>& mask(std::uint8_t bit) {
    std::optional<std::vector<std::uint8_t>>& m = bit == kVoxelOccupied ? occupancy_ : medial_;
    if (!m) {
      const std::span<const std::uint8_t> flags = map_->flags();
      m.emplace(flags.size());
      for (std::size_t i = 0; i < flags.size(); ++i) (*m)[i] = (flags[i] & bit) ? 1 : 0;
    }
    return *m;
  }

 private:
  std::shared_ptr<const VoxelMap> map_;
  std::optional<std::vector<std::uint8_t>> occupancy_, medial_;
};

}  // namespace voxprm::python
