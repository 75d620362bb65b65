#include "voxprm/sensor/octomap_prior.h"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../support/input_error.h"
#include "sensor_files.h"

namespace voxprm {
namespace {

using testing::messageOf;
using testing::sensorScratch;

constexpr double kRes = 0.1;

// A small map as a sensor would make it: rays from the origin that end on a wall (x = 1.05) and
// on a box, with free space along them, so that the tree has leaves of several sizes (pruned
// free space), occupied leaves and unknown space.
octomap::OcTree makeTree() {
  octomap::OcTree tree(kRes);
  octomap::Pointcloud scan;
  for (double y = -0.8; y <= 0.8; y += 0.05)
    for (double z = -0.3; z <= 0.6; z += 0.05) scan.push_back(1.05f, y, z);
  for (double x = 0.3; x <= 0.55; x += 0.05) scan.push_back(x, -0.35f, 0.0f);
  tree.insertPointCloud(scan, octomap::point3d(0, 0, 0));
  tree.updateNode(octomap::point3d(-0.55f, 0.25f, 0.05f), true);  // an obstacle seen once
  return tree;
}

std::vector<OctoLeaf> leavesOf(const octomap::OcTree& tree) {
  std::vector<OctoLeaf> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const auto k = it.getKey();
    const unsigned d = it.getDepth();
    out.push_back(
        OctoLeaf{Vec3(tree.keyToCoord(k[0], d), tree.keyToCoord(k[1], d), tree.keyToCoord(k[2], d)),
                 it.getSize(), it->getLogOdds()});
  }
  return out;
}

void expectSameLeaves(const std::vector<OctoLeaf>& a, const std::vector<OctoLeaf>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre, b[i].centre) << i;
    EXPECT_EQ(a[i].size, b[i].size) << i;
    EXPECT_EQ(a[i].log_odds, b[i].log_odds) << i;
  }
}

TEST(OctoMapPrior, ReadsOtAndBtWrittenByOctoMap) {
  octomap::OcTree tree = makeTree();
  const auto ot = sensorScratch() / "map.ot";
  const auto bt = sensorScratch() / "map.bt";
  ASSERT_TRUE(tree.write(ot.string()));
  const std::vector<OctoLeaf> full = leavesOf(tree);
  const std::size_t full_nodes = tree.size();
  ASSERT_TRUE(tree.writeBinary(bt.string()));  // max-likelihood values, pruned
  const std::vector<OctoLeaf> binary = leavesOf(tree);

  const OctoMapPrior a = readOctoMap(ot);
  EXPECT_EQ(a.resolution, kRes);
  EXPECT_EQ(a.nodes, full_nodes);
  expectSameLeaves(a.leaves, full);
  bool several_sizes = false, some_free = false, some_occupied = false;
  for (const auto& l : a.leaves) {
    several_sizes |= l.size > kRes;
    some_free |= l.log_odds < 0;
    some_occupied |= l.log_odds > 0;
  }
  EXPECT_TRUE(several_sizes && some_free && some_occupied);

  const OctoMapPrior b = readOctoMap(bt);
  EXPECT_EQ(b.resolution, kRes);
  EXPECT_EQ(b.nodes, tree.size());
  expectSameLeaves(b.leaves, binary);
  for (const auto& l : b.leaves)  // .bt holds states: OctoMap's clamping bounds
    EXPECT_TRUE(l.log_odds == tree.getClampingThresMaxLog() ||
                l.log_odds == tree.getClampingThresMinLog());
}

TEST(OctoMapPrior, EmptyTrees) {
  octomap::OcTree tree(0.25);
  const auto ot = sensorScratch() / "empty.ot";
  const auto bt = sensorScratch() / "empty.bt";
  ASSERT_TRUE(tree.write(ot.string()));
  ASSERT_TRUE(tree.writeBinary(bt.string()));
  for (const auto& f : {ot, bt}) {
    const OctoMapPrior m = readOctoMap(f);
    EXPECT_EQ(m.resolution, 0.25);
    EXPECT_EQ(m.nodes, 0u);
    EXPECT_TRUE(m.leaves.empty());
  }
}

// On the octree's own lattice (voxel = resolution, origin 0), each voxel is inside one leaf or
// unknown: the resampled value is what OctoMap's search gives at the voxel's centre.
TEST(OctoMapPrior, ResampleOnTheOctreeLatticeIsOctoMapsSearch) {
  octomap::OcTree tree = makeTree();
  std::stringstream s;
  ASSERT_TRUE(tree.write(s));
  const OctoMapPrior map = parseOctoMap(s.str(), OctoMapFormat::ot, "mem.ot");
  const LatticeBox box{Vec3::Zero(), kRes, Vec3i(-14, -12, -8), Vec3i(28, 24, 16)};
  const std::vector<float> v = resampleLogOdds(map, box);
  ASSERT_EQ(v.size(), 28u * 24 * 16);
  std::size_t unknown = 0, occupied = 0;
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 28; ++i) {
        const Vec3 c = (box.lo + Vec3i(i, j, k)).cast<double>().array() * kRes + 0.5 * kRes;
        const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
        const float got = v[i + 28 * (j + 24 * k)];
        if (n == nullptr) {
          EXPECT_TRUE(std::isnan(got)) << i << " " << j << " " << k;
          ++unknown;
        } else {
          EXPECT_EQ(got, n->getLogOdds()) << i << " " << j << " " << k;
          occupied += got > 0;
        }
      }
  EXPECT_GT(unknown, 0u);
  EXPECT_GT(occupied, 0u);
}

// On any other lattice: the definition, evaluated voxel by voxel over all leaves.
TEST(OctoMapPrior, ResampleOnACoarserShiftedLatticeFollowsTheDefinition) {
  octomap::OcTree tree = makeTree();
  std::stringstream s;
  ASSERT_TRUE(tree.write(s));
  const OctoMapPrior map = parseOctoMap(s.str(), OctoMapFormat::ot, "mem.ot");
  const double h = 0.27;
  const LatticeBox box{Vec3(0.013, -0.04, 0.02), h, Vec3i(-6, -5, -3), Vec3i(11, 10, 6)};
  const std::vector<float> v = resampleLogOdds(map, box);
  std::size_t partial_free = 0, partial_occupied = 0;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 11; ++i) {
        const Vec3 lo = box.origin + (box.lo + Vec3i(i, j, k)).cast<double>() * h;
        float best = -std::numeric_limits<float>::infinity();
        double covered = 0;
        for (const OctoLeaf& l : map.leaves) {
          double vol = 1;
          for (int a = 0; a < 3; ++a)
            vol *= std::max(0.0, std::min(lo[a] + h, l.centre[a] + l.size / 2) -
                                     std::max(lo[a], l.centre[a] - l.size / 2));
          if (vol > 1e-12) {
            best = std::max(best, l.log_odds);
            covered += vol;
          }
        }
        const bool whole = covered >= h * h * h * (1 - 1e-6);
        const float want = std::isinf(best) || (best <= 0 && !whole)
                               ? std::numeric_limits<float>::quiet_NaN()
                               : best;
        const float got = v[i + 11 * (j + 10 * k)];
        if (std::isnan(want))
          EXPECT_TRUE(std::isnan(got)) << i << " " << j << " " << k;
        else
          EXPECT_EQ(got, want) << i << " " << j << " " << k;
        partial_free += !std::isinf(best) && !whole && best <= 0;
        partial_occupied += !whole && best > 0;
      }
  EXPECT_GT(partial_free, 0u);  // the rule's two cases both occur
  EXPECT_GT(partial_occupied, 0u);
  EXPECT_EQ(messageOf([&] {
              (void)resampleLogOdds(map, {Vec3::Zero(), 0.1, Vec3i::Zero(), Vec3i(100, 100, 100)},
                                    0.0f, 1 << 20);
            }),
            "prior map lattice needs 15.3 MiB (100 x 100 x 100 voxels at 16 B per voxel), more "
            "than the memory limit of 1.00 MiB");
}

// ---- bad input ---------------------------------------------------------------------------

std::string btOf(octomap::OcTree tree) {
  std::stringstream s;
  tree.writeBinary(s);
  return s.str();
}

std::string otOf(const octomap::OcTree& tree) {
  std::stringstream s;
  tree.write(s);
  return s.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string parseMessage(const std::string& bytes, OctoMapFormat f, const std::string& name) {
  return messageOf([&] { (void)parseOctoMap(bytes, f, name); });
}

// The header's "size" value.
std::string sizeIn(const std::string& file) {
  const auto at = file.find("\nsize ") + 6;
  return file.substr(at, file.find('\n', at) - at);
}

TEST(OctoMapPrior, BadInputCatalogue) {
  constexpr auto BT = OctoMapFormat::bt;
  constexpr auto OT = OctoMapFormat::ot;
  const octomap::OcTree tree = makeTree();
  const std::string bt = btOf(tree);
  const std::string ot = otOf(tree);
  const auto data = [](const std::string& s) { return s.find("data\n") + 5; };
  const std::string size = sizeIn(bt);

  const std::string cut = bt.substr(0, bt.size() - 3);
  EXPECT_EQ(parseMessage(cut, BT, "cut.bt"),
            "octomap file 'cut.bt' is truncated: its tree data ends inside a node (" +
                std::to_string(cut.size() - data(cut)) + " bytes of data)");
  EXPECT_EQ(parseMessage(bt + "xyz", BT, "long.bt"),
            "octomap file 'long.bt' has 3 bytes after its tree data");
  EXPECT_EQ(parseMessage(replaced(bt, "size " + size, "size 7"), BT, "size.bt"),
            "octomap file 'size.bt' has " + size + " nodes, its header declares 7");
  EXPECT_EQ(parseMessage(replaced(bt, "res 0.1", "res -0.1"), BT, "res.bt"),
            "res.bt:6: res '-0.1' is not a resolution in [1e-30, 1e30]");
  EXPECT_EQ(parseMessage(replaced(bt, "res 0.1", "res nan"), BT, "res.bt"),
            "res.bt:6: res 'nan' is not a resolution in [1e-30, 1e30]");
  EXPECT_EQ(parseMessage(replaced(bt, "size " + size, "size lots"), BT, "size.bt"),
            "size.bt:5: size 'lots' is not a whole number");
  EXPECT_EQ(parseMessage(replaced(bt, "data\n", "dat\n"), BT, "nodata.bt"),
            "octomap file 'nodata.bt' has a header without a 'data' line");
  EXPECT_EQ(parseMessage(ot, BT, "map.bt"),
            "octomap file 'map.bt' does not start with '# Octomap OcTree binary file' (it is a "
            ".ot file)");
  EXPECT_EQ(parseMessage(bt, OT, "map.ot"),
            "octomap file 'map.ot' does not start with '# Octomap OcTree file' (it is a .bt "
            "file)");
  EXPECT_EQ(parseMessage("PK\x03\x04", BT, "zip.bt"),
            "octomap file 'zip.bt' does not start with '# Octomap OcTree binary file'");

  // A .ot of another tree type.
  octomap::ColorOcTree color(kRes);
  color.updateNode(octomap::point3d(0.5f, 0.5f, 0.5f), true);
  std::stringstream cs;
  color.write(cs);
  EXPECT_EQ(parseMessage(cs.str(), OT, "color.ot"),
            "color.ot:4: tree type 'ColorOcTree' is not read (only 'OcTree')");

  // A non-finite value in a .ot: the root's log-odds.
  std::string nan_ot = ot;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_ot.data() + data(ot), &nan, 4);
  EXPECT_EQ(parseMessage(nan_ot, OT, "nan.ot"),
            "octomap file 'nan.ot' has a non-finite log-odds value nan (data byte 0)");

  // Hand-made .bt data: a chain of 16 inner nodes, each with one inner child (child 0, bits
  // 11), the last of which would be below the 16 levels.
  const std::string head = "# Octomap OcTree binary file\nid OcTree\nsize 17\nres 0.1\ndata\n";
  std::string chain;
  for (int i = 0; i < 16; ++i) chain += std::string("\x03\x00", 2);
  EXPECT_EQ(parseMessage(head + chain, BT, "deep.bt"),
            "octomap file 'deep.bt' has a node below the octree's 16 levels (data byte 30)");
  EXPECT_EQ(
      parseMessage(replaced(head, "size 17", "size 1") + std::string(2, '\0'), BT, "hollow.bt"),
      "octomap file 'hollow.bt' has an inner node without children (data byte 0)");
}

TEST(OctoMapPrior, EveryPrefixIsRefused) {
  const octomap::OcTree tree = makeTree();
  const std::string bt = btOf(tree);
  const std::string ot = otOf(tree);
  for (std::size_t n = 0; n < bt.size(); ++n)
    ASSERT_NE(parseMessage(bt.substr(0, n), OctoMapFormat::bt, "p.bt"), "<no InputError>") << n;
  for (std::size_t n = 0; n < ot.size(); n += 7)
    ASSERT_NE(parseMessage(ot.substr(0, n), OctoMapFormat::ot, "p.ot"), "<no InputError>") << n;
}

TEST(OctoMapPrior, FileErrors) {
  const auto f = sensorScratch() / "map.vdb";
  EXPECT_EQ(
      messageOf([&] { (void)readOctoMap(f); }),
      "cannot read octomap file '" + f.string() + "': unknown extension '.vdb' (valid: .bt, .ot)");
  const auto g = sensorScratch() / "none.bt";
  EXPECT_EQ(messageOf([&] { (void)readOctoMap(g); }),
            "cannot read octomap file '" + g.string() + "': no such file");
}

}  // namespace
}  // namespace voxprm
