#include "voxprm/sensor/octomap_prior.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <system_error>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/sensor/text_scan.h"

namespace voxprm {
namespace {

using sensor_detail::LineReader;
using sensor_detail::numberText;
using sensor_detail::parseCount;
using sensor_detail::parseDouble;
using sensor_detail::splitWords;
using sensor_detail::trimmed;

constexpr int kTreeDepth = 16;  // OctoMap's fixed depth: leaves at depth 16 are resolution wide
constexpr std::uint64_t kBytesPerNode = 96;  // an OctoMap node, its child array and malloc's share
constexpr const char* kBinaryMagic = "# Octomap OcTree binary file";
constexpr const char* kTextMagic = "# Octomap OcTree file";

std::string quoted(const std::string& name) { return "octomap file '" + name + "'"; }

struct Header {
  std::string id;
  std::uint64_t size{0};
  double resolution{0.0};
  std::size_t data{0};
};

// OctoMap's header (AbstractOcTree::readHeader): the magic line, then keyword lines until "data";
// '#' lines are comments and other keywords are skipped, as OctoMap does.
Header parseHeader(std::string_view bytes, OctoMapFormat format, const std::string& name) {
  const std::string_view magic = format == OctoMapFormat::bt ? kBinaryMagic : kTextMagic;
  if (bytes.substr(0, magic.size()) != magic) {
    const std::string_view other = format == OctoMapFormat::bt ? kTextMagic : kBinaryMagic;
    throw InputError(
        quoted(name) + " does not start with '" + std::string(magic) + "'" +
        (bytes.substr(0, other.size()) == other
             ? format == OctoMapFormat::bt ? " (it is a .ot file)" : " (it is a .bt file)"
             : ""));
  }
  LineReader lines(bytes);
  std::string_view line;
  lines.next(line);
  Header h;
  bool have_id = false, have_size = false, have_res = false;
  std::vector<std::string_view> w;
  while (true) {
    if (!lines.next(line)) throw InputError(quoted(name) + " has a header without a 'data' line");
    const std::string at = name + ":" + std::to_string(lines.lineNo()) + ": ";
    splitWords(trimmed(line), w);
    if (w.empty() || w[0].front() == '#') continue;
    if (w[0] == "data") {
      h.data = lines.position();
      break;
    }
    if (w[0] != "id" && w[0] != "size" && w[0] != "res") continue;
    if (w.size() != 2)
      throw InputError(at + "expected '" + std::string(w[0]) + " <value>', got '" +
                       std::string(trimmed(line)) + "'");
    if (w[0] == "id") {
      h.id = w[1];
      have_id = true;
      if (format == OctoMapFormat::ot && h.id != "OcTree")
        throw InputError(at + "tree type '" + h.id + "' is not read (only 'OcTree')");
    } else if (w[0] == "size") {
      if (!parseCount(w[1], h.size))
        throw InputError(at + "size '" + std::string(w[1]) + "' is not a whole number");
      have_size = true;
    } else {
      // Bounded so that the tree's extent (2^16 cells each way) and its cell centres stay
      // normal finite numbers.
      if (!parseDouble(w[1], h.resolution) || !(h.resolution >= 1e-30 && h.resolution <= 1e30))
        throw InputError(at + "res '" + std::string(w[1]) +
                         "' is not a resolution in [1e-30, 1e30]");
      have_res = true;
    }
  }
  if (!have_id) throw InputError(quoted(name) + " has a header without an 'id' line");
  if (!have_size) throw InputError(quoted(name) + " has a header without a 'size' line");
  if (!have_res) throw InputError(quoted(name) + " has a header without a 'res' line");
  return h;
}

// Walks the tree data as OctoMap's reader will, checking that it stays inside the bytes, inside
// the 16 levels, has no inner node without children and (.ot) only finite values.
struct Walk {
  std::string_view d;
  std::size_t pos{0};
  std::uint64_t nodes{0};
  std::uint64_t leaves{0};
  const std::string& name;

  [[noreturn]] void truncated() const {
    throw InputError(quoted(name) + " is truncated: its tree data ends inside a node (" +
                     std::to_string(d.size()) + " bytes of data)");
  }
  [[noreturn]] void tooDeep(std::size_t at) const {
    throw InputError(quoted(name) + " has a node below the octree's " + std::to_string(kTreeDepth) +
                     " levels (data byte " + std::to_string(at) + ")");
  }

  // .bt (OccupancyOcTreeBase::readBinaryNode): an inner node is two bytes holding two bits per
  // child, 01 occupied leaf, 10 free leaf, 11 inner node (read next, in child order), 00 none.
  void binaryNode(int depth) {
    if (d.size() - pos < 2) truncated();
    const std::size_t at = pos;
    const auto b0 = static_cast<unsigned char>(d[pos]);
    const auto b1 = static_cast<unsigned char>(d[pos + 1]);
    pos += 2;
    bool inner[8] = {};
    bool any = false;
    for (int i = 0; i < 8; ++i) {
      const unsigned bits = ((i < 4 ? b0 : b1) >> (2 * (i % 4))) & 3u;
      if (bits == 0) continue;
      any = true;
      ++nodes;
      if (bits == 3) {
        inner[i] = true;
        if (depth + 1 >= kTreeDepth) tooDeep(at);
      } else {
        ++leaves;
      }
    }
    if (!any)
      throw InputError(quoted(name) + " has an inner node without children (data byte " +
                       std::to_string(at) + ")");
    for (int i = 0; i < 8; ++i)
      if (inner[i]) binaryNode(depth + 1);
  }

  // .ot (OcTreeBaseImpl::readNodesRecurs): a node is its float log-odds and a byte with one bit
  // per existing child, the children following in order.
  void textNode(int depth) {
    if (d.size() - pos < 5) truncated();
    const std::size_t at = pos;
    float value = 0;
    std::memcpy(&value, d.data() + pos, 4);
    const auto children = static_cast<unsigned char>(d[pos + 4]);
    pos += 5;
    ++nodes;
    if (!std::isfinite(value))
      throw InputError(quoted(name) + " has a non-finite log-odds value " + numberText(value) +
                       " (data byte " + std::to_string(at) + ")");
    if (children == 0) {
      ++leaves;
      return;
    }
    if (depth >= kTreeDepth) tooDeep(at);
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) textNode(depth + 1);
  }
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

OctoMapFormat octoMapFormatOf(const std::filesystem::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".bt") return OctoMapFormat::bt;
  if (ext == ".ot") return OctoMapFormat::ot;
  throw InputError("cannot read octomap file '" + file.string() + "': unknown extension '" +
                   file.extension().string() + "' (valid: .bt, .ot)");
}

OctoMapPrior parseOctoMap(std::string_view bytes, OctoMapFormat format, const std::string& name,
                          std::uint64_t memory_limit_bytes) {
  const Header h = parseHeader(bytes, format, name);
  Walk walk{bytes.substr(h.data), 0, 0, 0, name};
  if (!walk.d.empty() || (format == OctoMapFormat::bt && h.size > 0)) {
    walk.nodes = format == OctoMapFormat::bt ? 1 : 0;  // .bt: the root is implicit
    if (format == OctoMapFormat::bt)
      walk.binaryNode(0);
    else
      walk.textNode(0);
  }
  if (walk.pos < walk.d.size())
    throw InputError(quoted(name) + " has " + std::to_string(walk.d.size() - walk.pos) +
                     " bytes after its tree data");
  if (walk.nodes != h.size)
    throw InputError(quoted(name) + " has " + std::to_string(walk.nodes) +
                     " nodes, its header declares " + std::to_string(h.size));
  requireMemory(walk.nodes * kBytesPerNode + walk.leaves * sizeof(OctoLeaf) + walk.d.size(),
                memory_limit_bytes, "octomap '" + name + "'",
                std::to_string(walk.nodes) + " octree nodes at about " +
                    std::to_string(kBytesPerNode) + " B and " + std::to_string(walk.leaves) +
                    " leaves at " + std::to_string(sizeof(OctoLeaf)) + " B");

  OctoMapPrior out;
  out.resolution = h.resolution;
  out.nodes = walk.nodes;
  if (walk.nodes == 0) return out;
  octomap::OcTree tree(h.resolution);
  std::istringstream in(std::string(walk.d), std::ios::binary);
  if (format == OctoMapFormat::bt)
    tree.readBinaryData(in);
  else
    tree.readData(in);
  VOXPRM_DEMAND(tree.size() == walk.nodes, "OctoMap read another tree than the one checked");
  out.leaves.reserve(walk.leaves);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getKey();
    const unsigned depth = it.getDepth();
    out.leaves.push_back(
        OctoLeaf{Vec3(tree.keyToCoord(key[0], depth), tree.keyToCoord(key[1], depth),
                      tree.keyToCoord(key[2], depth)),
                 it.getSize(), it->getLogOdds()});
  }
  VOXPRM_DEMAND(out.leaves.size() == walk.leaves, "OctoMap has other leaves than the ones checked");
  return out;
}

OctoMapPrior readOctoMap(const std::filesystem::path& file, std::uint64_t memory_limit_bytes) {
  const OctoMapFormat format = octoMapFormatOf(file);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec)
    requireMemory(size, memory_limit_bytes, "octomap file '" + file.string() + "'",
                  "its bytes, read whole");
  return parseOctoMap(readFile(file, "octomap file"), format, file.string(), memory_limit_bytes);
}

std::vector<float> resampleLogOdds(const OctoMapPrior& map, const LatticeBox& box,
                                   float occupied_above, std::uint64_t memory_limit_bytes) {
  VOXPRM_DEMAND(box.voxel_size > 0 && std::isfinite(box.voxel_size), "voxel size must be > 0");
  VOXPRM_DEMAND((box.dims.array() >= 0).all(), "box dimensions must be >= 0");
  const std::uint64_t n = static_cast<std::uint64_t>(box.dims.x()) *
                          static_cast<std::uint64_t>(box.dims.y()) *
                          static_cast<std::uint64_t>(box.dims.z());
  requireMemory(n * (2 * sizeof(float) + sizeof(double)), memory_limit_bytes, "prior map lattice",
                std::to_string(box.dims.x()) + " x " + std::to_string(box.dims.y()) + " x " +
                    std::to_string(box.dims.z()) + " voxels at 16 B per voxel");
  constexpr float kNone = -std::numeric_limits<float>::infinity();
  std::vector<float> best(n, kNone);
  std::vector<double> covered(n, 0.0);
  const double h = box.voxel_size;
  const double thin = 1e-9 * h;  // thinner overlaps are touching faces, not overlaps
  std::vector<double> overlap[3];
  for (const OctoLeaf& leaf : map.leaves) {
    int first[3], last[3];
    bool empty = false;
    for (int a = 0; a < 3 && !empty; ++a) {
      const double lo_w = leaf.centre[a] - 0.5 * leaf.size;
      const double hi_w = leaf.centre[a] + 0.5 * leaf.size;
      const double f = std::max<double>(box.lo[a], std::floor((lo_w - box.origin[a]) / h));
      const double l = std::min<double>(static_cast<double>(box.lo[a]) + box.dims[a] - 1,
                                        std::ceil((hi_w - box.origin[a]) / h) - 1);
      if (!(f <= l)) {
        empty = true;
        break;
      }
      first[a] = static_cast<int>(f);
      last[a] = static_cast<int>(l);
      overlap[a].clear();
      for (int i = first[a]; i <= last[a]; ++i) {
        const double v0 = box.origin[a] + i * h;
        const double ov = std::min(hi_w, v0 + h) - std::max(lo_w, v0);
        overlap[a].push_back(ov > thin ? ov : 0.0);
      }
    }
    if (empty) continue;
    for (int k = first[2]; k <= last[2]; ++k) {
      const double oz = overlap[2][k - first[2]];
      if (oz == 0.0) continue;
      for (int j = first[1]; j <= last[1]; ++j) {
        const double oyz = overlap[1][j - first[1]] * oz;
        if (oyz == 0.0) continue;
        const std::uint64_t row =
            static_cast<std::uint64_t>(box.dims.x()) *
            (static_cast<std::uint64_t>(j - box.lo.y()) +
             static_cast<std::uint64_t>(box.dims.y()) * static_cast<std::uint64_t>(k - box.lo.z()));
        for (int i = first[0]; i <= last[0]; ++i) {
          const double v = overlap[0][i - first[0]] * oyz;
          if (v == 0.0) continue;
          const std::uint64_t idx = row + static_cast<std::uint64_t>(i - box.lo.x());
          best[idx] = std::max(best[idx], leaf.log_odds);
          covered[idx] += v;
        }
      }
    }
  }
  const double whole = h * h * h * (1 - 1e-6);
  std::vector<float> out(n);
  for (std::uint64_t i = 0; i < n; ++i)
    out[i] = best[i] != kNone && (best[i] > occupied_above || covered[i] >= whole)
                 ? best[i]
                 : std::numeric_limits<float>::quiet_NaN();
  return out;
}

}  // namespace voxprm
