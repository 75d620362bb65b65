// Fuzz target: bytes -> readRoadmapFile (.vxr), with a round-trip oracle.
//
// Each input is read twice: as it is (the header's magic, version, length and checksum refuse
// almost every mutation, which tests those checks) and with the header repaired (magic,
// version, payload length and checksum recomputed for the bytes after the first 32), so that
// mutations reach the payload's parse. A refusal must be one InputError line naming the file
// (reader_fuzz.h); anything else thrown, a sanitizer report, or a broken property aborts.
// Properties of an accepted file: edges u < v < vertices with state 0 or 1; finite poses with
// unit quaternions; a voxel map's dims >= 1, finite origin, finite positive voxel size, and
// fields of dims' product voxels. Round trip: written back by writeRoadmapFile, the file has the
// input's size and differs from it in at most two payload bytes (the "has voxel map" and "has
// medial distance" flags, read as != 0, are written as 1) when written in the version it was
// read in; read again and written again it gives the same bytes.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "reader_fuzz.h"
#include "voxprm/core/file_io.h"
#include "voxprm/problem/roadmap_file.h"

namespace {

using voxprm::fuzz::fail;

constexpr std::size_t kHeaderBytes = 32;

std::string slurp(const std::filesystem::path& file) { return voxprm::readFile(file, "fuzz file"); }

void checkContents(const voxprm::RoadmapFile& c) {
  const std::size_t vertices = c.poses.size();
  for (const voxprm::Pose& x : c.poses) {
    if (!x.p.allFinite() || !x.q.coeffs().allFinite()) fail("accepted a non-finite pose");
    if (!(std::abs(x.q.norm() - 1.0) <= 1e-6))
      fail("accepted a quaternion of norm " + std::to_string(x.q.norm()));
  }
  for (const voxprm::RoadmapEdge& e : c.edges) {
    if (!(e.u < e.v && e.v < vertices))
      fail("accepted edge " + std::to_string(e.u) + "-" + std::to_string(e.v) + " of " +
           std::to_string(vertices) + " vertices");
    if (e.state != voxprm::EdgeState::kUnchecked && e.state != voxprm::EdgeState::kValid)
      fail("accepted an edge state " + std::to_string(static_cast<int>(e.state)));
  }
  if (c.voxel_map) {
    const voxprm::StoredVoxelMap& m = *c.voxel_map;
    if ((m.dims.array() < 1).any()) fail("accepted voxel dims below 1");
    if (!(m.voxel_size_m > 0.0) || !std::isfinite(m.voxel_size_m) || !m.origin_world.allFinite())
      fail("accepted a voxel grid whose size or origin is not finite and positive");
    if (m.metric != voxprm::Metric::euclidean && m.metric != voxprm::Metric::chessboard)
      fail("accepted an unknown metric");
    // The product in 128 bits: the fields' sizes must equal it exactly.
    const unsigned __int128 n = static_cast<unsigned __int128>(m.dims.x()) *
                                static_cast<unsigned __int128>(m.dims.y()) *
                                static_cast<unsigned __int128>(m.dims.z());
    if (n != m.flags.size() || n != m.distance_m.size() ||
        (!m.medial_distance_m.empty() && n != m.medial_distance_m.size()))
      fail("accepted voxel fields that do not match dims " + std::to_string(m.dims.x()) + " x " +
           std::to_string(m.dims.y()) + " x " + std::to_string(m.dims.z()));
  }
}

/// The accepted `input` (file `file`) written back and read again.
void roundTrip(const voxprm::RoadmapFile& c, const std::string& input) {
  const auto again = voxprm::fuzz::g_dir / "again.vxr";
  // In the version it was read in, so that an older file comes back byte for byte.
  voxprm::writeRoadmapFile(again, c, c.version);
  const std::string written = slurp(again);
  if (written.size() != input.size())
    fail("written back as " + std::to_string(written.size()) + " bytes, read from " +
         std::to_string(input.size()));
  int differing = 0;
  for (std::size_t i = kHeaderBytes; i < written.size(); ++i) differing += written[i] != input[i];
  if (differing > 2)
    fail("written back with " + std::to_string(differing) + " payload bytes changed");
  voxprm::RoadmapFile back;
  if (!voxprm::fuzz::readsOrRefuses(again, [&] { back = voxprm::readRoadmapFile(again); }))
    fail("refused the file its writer wrote");
  if (back.poses.size() != c.poses.size() || back.edges.size() != c.edges.size() ||
      back.voxel_map.has_value() != c.voxel_map.has_value())
    fail("read back with other counts");
  const auto third = voxprm::fuzz::g_dir / "third.vxr";
  voxprm::writeRoadmapFile(third, back, back.version);
  if (slurp(third) != written) fail("read back and written again, the bytes differ");
}

void readOne(const std::string& bytes) {
  const auto file = voxprm::fuzz::writeInput("input.vxr", bytes);
  voxprm::RoadmapFile c;
  if (!voxprm::fuzz::readsOrRefuses(file, [&] { c = voxprm::readRoadmapFile(file); })) return;
  checkContents(c);
  roundTrip(c, bytes);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  voxprm::fuzz::initScratch("roadmap_read");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  readOne(input);
  // The same payload behind a valid header.
  std::string repaired = input;
  if (repaired.size() < kHeaderBytes) repaired.resize(kHeaderBytes, '\0');
  std::memcpy(repaired.data(), "VOXPRMRM", 8);
  const std::uint32_t version = voxprm::kRoadmapFileVersion, reserved = 0;
  const std::uint64_t payload = repaired.size() - kHeaderBytes;
  const std::uint64_t checksum = voxprm::contentHash64(
      std::as_bytes(std::span(repaired.data() + kHeaderBytes, static_cast<std::size_t>(payload))));
  std::memcpy(repaired.data() + 8, &version, 4);
  std::memcpy(repaired.data() + 12, &reserved, 4);
  std::memcpy(repaired.data() + 16, &payload, 8);
  std::memcpy(repaired.data() + 24, &checksum, 8);
  if (repaired != input) readOne(repaired);
  return 0;
}
