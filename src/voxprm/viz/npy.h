#pragma once
// NumPy .npy files (format version 1.0) for voxel grids, so Python users can np.load them.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "voxprm/voxel/voxel_map.h"

namespace voxprm {

/// The bytes of a .npy v1.0 file holding `data` in C order with the given shape: the magic
/// "\x93NUMPY", version 1.0, a little-endian uint16 header length, the header dict
/// "{'descr': '<f4', 'fortran_order': False, 'shape': (..), }" padded with spaces and a final
/// '\n' so that the data starts at a multiple of 64 bytes, then the raw little-endian values.
/// @pre the product of shape equals data.size()
[[nodiscard]] std::string npyBytes(std::span<const float> data, std::span<const std::size_t> shape);
/// Same for bytes ('|u1').
[[nodiscard]] std::string npyBytes(std::span<const std::uint8_t> data,
                                   std::span<const std::size_t> shape);

/// Shape (nz, ny, nx) of a voxel grid: arr[k, j, i] is voxel (i, j, k), because the grid's
/// linear index i + nx (j + ny k) is C order for that shape.
[[nodiscard]] std::vector<std::size_t> npyShape(const GridGeometry& grid);

/// Writes the distance field (metres, '<f4', shape (nz, ny, nx)) atomically.
/// @throws InputError when the file cannot be written.
void writeDistanceNpy(const std::filesystem::path& file, const VoxelMap& map);
/// Writes the occupancy (1 occupied, 0 free, '|u1', shape (nz, ny, nx)) atomically.
void writeOccupancyNpy(const std::filesystem::path& file, const VoxelMap& map);
/// Writes the medial mask (1 medial, 0 not, '|u1', shape (nz, ny, nx)) atomically.
void writeMedialNpy(const std::filesystem::path& file, const VoxelMap& map);

}  // namespace voxprm
