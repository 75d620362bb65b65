#include "voxprm/viz/npy.h"

#include <bit>
#include <cstring>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

namespace voxprm {

static_assert(std::endian::native == std::endian::little,
              ".npy data is written as little-endian raw memory");

namespace {

std::string header(const char* descr, std::span<const std::size_t> shape, std::size_t count) {
  std::size_t product = 1;
  std::string dims;
  for (std::size_t d : shape) {
    product *= d;
    if (!dims.empty()) dims += ", ";
    dims += std::to_string(d);
  }
  VOXPRM_DEMAND(product == count, "npy shape does not match the data size");
  if (shape.size() == 1) dims += ",";
  std::string dict =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64.
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(dict.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += dict;
  return out;
}

template <class T>
std::string npy(const char* descr, std::span<const T> data, std::span<const std::size_t> shape) {
  std::string out = header(descr, shape, data.size());
  const std::size_t at = out.size();
  out.resize(at + data.size_bytes());
  if (!data.empty()) std::memcpy(out.data() + at, data.data(), data.size_bytes());
  return out;
}

// Writes one bit of the flags as a 0/1 byte array.
void writeFlagBit(const std::filesystem::path& file, const VoxelMap& map, std::uint8_t bit) {
  const auto shape = npyShape(map.grid());
  const auto flags = map.flags();
  std::string out = header("|u1", shape, flags.size());
  const std::size_t at = out.size();
  out.resize(at + flags.size());
  for (std::size_t v = 0; v < flags.size(); ++v) out[at + v] = (flags[v] & bit) ? 1 : 0;
  writeFileAtomic(file, out);
}

}  // namespace

std::string npyBytes(std::span<const float> data, std::span<const std::size_t> shape) {
  return npy("<f4", data, shape);
}

std::string npyBytes(std::span<const std::uint8_t> data, std::span<const std::size_t> shape) {
  return npy("|u1", data, shape);
}

std::vector<std::size_t> npyShape(const GridGeometry& grid) {
  return {static_cast<std::size_t>(grid.dims().z()), static_cast<std::size_t>(grid.dims().y()),
          static_cast<std::size_t>(grid.dims().x())};
}

void writeDistanceNpy(const std::filesystem::path& file, const VoxelMap& map) {
  writeFileAtomic(file, npyBytes(map.distance(), npyShape(map.grid())));
}

void writeOccupancyNpy(const std::filesystem::path& file, const VoxelMap& map) {
  writeFlagBit(file, map, kVoxelOccupied);
}

void writeMedialNpy(const std::filesystem::path& file, const VoxelMap& map) {
  writeFlagBit(file, map, kVoxelMedial);
}

}  // namespace voxprm
