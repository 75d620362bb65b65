// Fuzz target: OctoMap bytes -> parseOctoMap (checked here, then read by liboctomap) ->
// resampleLogOdds on a small lattice.
//
// The first input byte picks .bt or .ot and the lattice; the rest is the file. InputError is an
// accepted outcome; anything else that escapes, a sanitizer report, or a broken invariant aborts.
// Invariants: finite leaf centres and log-odds, each leaf's size the resolution times a power of
// two up to 2^16, each centre on that level's cell centres; every resampled voxel is unknown or
// holds the log-odds of some leaf.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

#include "voxprm/core/error.h"
#include "voxprm/sensor/octomap_prior.h"

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "sensor_octomap: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t knobs = data[0];
  const auto format = (knobs & 1) ? voxprm::OctoMapFormat::ot : voxprm::OctoMapFormat::bt;
  voxprm::OctoMapPrior map;
  try {
    map = voxprm::parseOctoMap(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1),
                               format, "fuzz", std::uint64_t{64} << 20);
  } catch (const voxprm::InputError&) {
    return 0;
  }
  if (!(map.resolution > 0) || !std::isfinite(map.resolution)) fail("bad resolution");
  if (map.leaves.size() > map.nodes) fail("more leaves than nodes");
  std::set<float> values;
  for (const auto& l : map.leaves) {
    if (!l.centre.allFinite() || !std::isfinite(l.log_odds)) fail("a non-finite leaf");
    const double levels = std::log2(l.size / map.resolution);
    if (!(levels >= -1e-9 && levels <= 16 + 1e-9 && std::abs(levels - std::round(levels)) < 1e-9))
      fail("a leaf of size " + std::to_string(l.size));
    for (int a = 0; a < 3; ++a) {
      const double cell = l.centre[a] / l.size - 0.5;  // an integer for a cell centre
      if (l.size < map.resolution * 65536 && std::abs(cell - std::round(cell)) > 1e-6)
        fail("a leaf centre off its level's cells");
    }
    values.insert(l.log_odds);
  }
  // A lattice around the origin, of 1 to 4 finest cells per voxel, shifted by a part of one.
  voxprm::LatticeBox box;
  box.voxel_size = map.resolution * (1 + ((knobs >> 1) & 3));
  box.origin = voxprm::Vec3::Constant(map.resolution * ((knobs >> 3) & 7) / 8.0);
  box.lo = voxprm::Vec3i::Constant(-4);
  box.dims = voxprm::Vec3i::Constant(8);
  const auto v = voxprm::resampleLogOdds(map, box, 0.0f, std::uint64_t{64} << 20);
  for (float x : v)
    if (!std::isnan(x) && !values.count(x)) fail("a resampled value that is no leaf's");
  return 0;
}
