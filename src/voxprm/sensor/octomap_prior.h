#pragma once
// Prior maps from OctoMap files (.bt: occupied/free only; .ot: full log-odds), read with
// Debian's liboctomap after the file's header and tree structure have been checked here (OctoMap
// itself trusts its input: a truncated or corrupt file makes it read past the end, recurse
// without bound or build nodes below its 16 levels).
//
// The map is its leaves: boxes of side resolution * 2^k (k = 16 - depth) centred on the
// octree's cells, each with a log-odds value. A .bt leaf's value is OctoMap's clamping bound
// for its state, as OctoMap's own reader sets it (occupied: log(0.971 / 0.029) = 3.51, free:
// log(0.1192 / 0.8808) = -2.00); a .ot leaf keeps its stored value. Space outside every leaf is
// unknown.
//
// resampleLogOdds puts the map onto a voxel lattice (the rolling map's: voxel (I, J, K) is
// origin + [I, I+1) h x [J, J+1) h x [K, K+1) h) over a box of lattice voxels. A voxel's value
// is the largest log-odds among the leaves that overlap it with positive volume, so an obstacle
// anywhere in the voxel counts; it is unknown (NaN) when no leaf overlaps it, and also when that
// largest value is not above `occupied_above` (not an obstacle) and the leaves do not cover
// the whole voxel (part of it was never observed, so it is not known to be free).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "voxprm/core/memory.h"
#include "voxprm/core/types.h"

namespace voxprm {

struct OctoLeaf {
  Vec3 centre{Vec3::Zero()};
  double size{0.0};  ///< side of the cube
  float log_odds{0.0f};
};

struct OctoMapPrior {
  double resolution{0.0};        ///< of the finest level
  std::uint64_t nodes{0};        ///< inner nodes and leaves, as the header's "size"
  std::vector<OctoLeaf> leaves;  ///< in OctoMap's leaf-iterator order
};

enum class OctoMapFormat { bt, ot };

/// The format of `file` by its extension: .bt or .ot (any case).
/// @throws InputError "cannot read octomap file '<file>': unknown extension ..."
[[nodiscard]] OctoMapFormat octoMapFormatOf(const std::filesystem::path& file);

/// Reads a .bt or .ot file. Only OcTree files (OctoMap's occupancy octree) are read as .ot; a .bt
/// holds occupancy bits whatever tree wrote it. @throws InputError naming the file (and the
/// header line) and the offending value, or when the tree would exceed `memory_limit_bytes`.
[[nodiscard]] OctoMapPrior readOctoMap(const std::filesystem::path& file,
                                       std::uint64_t memory_limit_bytes = kDefaultMemoryLimitBytes);

/// Parses OctoMap bytes in memory; `name` stands for the file name in messages.
[[nodiscard]] OctoMapPrior parseOctoMap(
    std::string_view bytes, OctoMapFormat format, const std::string& name,
    std::uint64_t memory_limit_bytes = kDefaultMemoryLimitBytes);

/// A box of lattice voxels: voxels lo + [0, dims) of the lattice with `origin` and `voxel_size`.
struct LatticeBox {
  Vec3 origin{Vec3::Zero()};
  double voxel_size{1.0};
  Vec3i lo{Vec3i::Zero()};
  Vec3i dims{Vec3i::Zero()};
};

/// Per-voxel log-odds of `map` over `box` (see above), x fastest: voxel lo + (i, j, k) at
/// i + dims.x * (j + dims.y * k); NaN where unknown. @pre voxel_size > 0, dims >= 0
/// @throws InputError when the box's arrays would exceed `memory_limit_bytes`.
[[nodiscard]] std::vector<float> resampleLogOdds(
    const OctoMapPrior& map, const LatticeBox& box, float occupied_above = 0.0f,
    std::uint64_t memory_limit_bytes = kDefaultMemoryLimitBytes);

}  // namespace voxprm
