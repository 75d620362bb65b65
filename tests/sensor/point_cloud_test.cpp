#include "voxprm/sensor/point_cloud.h"

#include <gtest/gtest.h>
#include <lzf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../support/input_error.h"
#include "sensor_files.h"

namespace voxprm {
namespace {

using testing::Bytes;
using testing::messageOf;
using testing::sensorScratch;
using F = PointCloudFormat;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

PointCloud parse(const std::string& bytes, F format, const std::string& name = "mem") {
  return parsePointCloud(bytes, format, name);
}

void expectPoints(const PointCloud& c, const std::vector<Vec3f>& points,
                  const std::vector<float>& intensity, std::uint64_t skipped) {
  ASSERT_EQ(c.points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_EQ(c.points[i], points[i]) << "point " << i;
  EXPECT_EQ(c.intensity, intensity);
  EXPECT_EQ(c.skipped_no_return, skipped);
}

const std::string kPlyXyzLe =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
    "y\nproperty float z\nend_header\n";

// ---- PLY ---------------------------------------------------------------------------------

TEST(PointCloudPly, AsciiWithIntensityOtherPropertiesAndAFaceElement) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty float intensity\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0.5 -1.25 3 255 0.75\n"
      "1e-3\t2 -0 0 10\r\n"
      "nan 1 2 7 1\n"
      "3 0 1 2\n";
  expectPoints(parse(ply, F::ply), {{0.5f, -1.25f, 3.0f}, {0.001f, 2.0f, -0.0f}}, {0.75f, 10.0f},
               1);
}

TEST(PointCloudPly, BinaryLittleEndianDoublesAfterAnElementWithLists) {
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement camera 2\nproperty list uchar int ids\n"
      "property float f\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty ushort intensity\nend_header\n");
  b.le<std::uint8_t>(2).le<std::int32_t>(7).le<std::int32_t>(8).le(1.5f);
  b.le<std::uint8_t>(0).le(2.5f);
  b.le(0.1).le(0.2).le(0.3).le<std::uint16_t>(500);
  b.le(-4.0).le(5e10).le(6.0).le<std::uint16_t>(65535);
  expectPoints(parse(b.s, F::ply), {{0.1f, 0.2f, 0.3f}, {-4.0f, 5e10f, 6.0f}}, {500.0f, 65535.0f},
               0);
}

TEST(PointCloudPly, BinaryBigEndianWithAListInsideTheVertexAndNoIntensity) {
  Bytes b;
  b.text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property list uchar float extra\nproperty float y\nproperty float z\nend_header\n");
  b.be(1.0f).be<std::uint8_t>(2).be(9.0f).be(9.0f).be(2.0f).be(3.0f);
  b.be(kNaN).be<std::uint8_t>(0).be(0.0f).be(0.0f);
  b.be(-7.5f).be<std::uint8_t>(1).be(9.0f).be(8.0f).be(-0.125f);
  expectPoints(parse(b.s, F::ply), {{1, 2, 3}, {-7.5f, 8, -0.125f}}, {}, 1);
}

TEST(PointCloudPly, ReadsAFileByItsExtensionInAnyCase) {
  const auto file = sensorScratch() / "upper.PLY";
  Bytes b;
  b.text(kPlyXyzLe);
  for (float v : {1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f, 8.f, 9.f}) b.le(v);
  testing::writeBytes(file, b.s);
  expectPoints(readPointCloud(file), {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}, {}, 0);
}

// Every prefix of a binary PLY is refused with an InputError (never read past the end).
TEST(PointCloudPly, EveryPrefixOfABinaryFileIsRefused) {
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list uchar int ids\n"
      "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property list ushort uchar tags\nend_header\n");
  b.le<std::uint8_t>(1).le<std::int32_t>(5);
  b.le(1.f).le(2.f).le(3.f).le<std::uint16_t>(2).le<std::uint8_t>(1).le<std::uint8_t>(2);
  b.le(4.f).le(5.f).le(6.f).le<std::uint16_t>(0);
  expectPoints(parse(b.s, F::ply), {{1, 2, 3}, {4, 5, 6}}, {}, 0);
  for (std::size_t n = 0; n < b.s.size(); ++n)
    EXPECT_NE(messageOf([&] { (void)parse(b.s.substr(0, n), F::ply); }), "<no InputError>") << n;
}

// ---- PCD ---------------------------------------------------------------------------------

const std::string kPcdXyziHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
    "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
    "POINTS 3\n";

TEST(PointCloudPcd, AsciiAsPclWritesIt) {
  const std::string pcd = kPcdXyziHeader + "DATA ascii\n1 2 3 0.5\n-1.5 0.25 1e2 7\n\n4 5 6 8\n";
  expectPoints(parse(pcd, F::pcd), {{1, 2, 3}, {-1.5f, 0.25f, 100}, {4, 5, 6}}, {0.5f, 7, 8}, 0);
}

TEST(PointCloudPcd, BinaryOrganizedWithPaddingAndNoReturns) {
  // PCL's PointXYZRGB layout: x y z, 4 padding bytes, rgb; a 2 x 2 organized cloud whose
  // second point has no return (NaN coordinates).
  Bytes b;
  b.text(
      "VERSION .7\nFIELDS x y z _ rgb\nSIZE 4 4 4 1 4\nTYPE F F F U F\nCOUNT 1 1 1 4 1\n"
      "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA binary\n");
  const float pts[4][3] = {{1, 2, 3}, {kNaN, kNaN, kNaN}, {-1, -2, -3}, {0.5f, 0, 1e-30f}};
  for (const auto& p : pts) b.le(p[0]).le(p[1]).le(p[2]).le<std::uint32_t>(0).le(7.0f);
  expectPoints(parse(b.s, F::pcd), {{1, 2, 3}, {-1, -2, -3}, {0.5f, 0, 1e-30f}}, {}, 1);
}

TEST(PointCloudPcd, BinaryDoublesAndAnIntegerIntensityWithoutCountOrPoints) {
  Bytes b;
  b.text("FIELDS intensity x y z\nSIZE 1 8 8 8\nTYPE U F F F\nWIDTH 2\nHEIGHT 1\nDATA binary\n");
  b.le<std::uint8_t>(200).le(0.1).le(-0.2).le(1e3);
  b.le<std::uint8_t>(3).le(4.0).le(5.0).le(6.0);
  expectPoints(parse(b.s, F::pcd), {{0.1f, -0.2f, 1000}, {4, 5, 6}}, {200, 3}, 0);
}

TEST(PointCloudPcd, BinaryCompressedAsPclWritesIt) {
  // PCL's binary_compressed: the fields' values one field after the other (padding left out),
  // LZF-compressed, behind the compressed and the uncompressed size.
  const float x[3] = {1, 4, kNaN}, y[3] = {2, 5, 0}, z[3] = {3, 6, 0};
  const std::uint16_t in[3] = {10, 20, 30};
  Bytes packed;
  for (float v : x) packed.le(v);
  for (float v : y) packed.le(v);
  for (float v : z) packed.le(v);
  for (auto v : in) packed.le(v);
  std::string out(packed.s.size() * 2 + 64, '\0');
  const unsigned c = lzf_compress(packed.s.data(), static_cast<unsigned>(packed.s.size()),
                                  out.data(), static_cast<unsigned>(out.size()));
  ASSERT_GT(c, 0u);
  Bytes b;
  b.text(
      "VERSION 0.7\nFIELDS x y z _ intensity\nSIZE 4 4 4 4 2\nTYPE F F F U U\n"
      "COUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n"
      "DATA binary_compressed\n");
  b.le<std::uint32_t>(c).le<std::uint32_t>(static_cast<std::uint32_t>(packed.s.size()));
  b.text(out.substr(0, c));
  expectPoints(parse(b.s, F::pcd), {{1, 2, 3}, {4, 5, 6}}, {10, 20}, 1);
  // Corrupt LZF data and a wrong uncompressed size are refused.
  std::string bad = b.s;
  bad[bad.size() - c] = static_cast<char>(0xff);  // a back reference before the start
  EXPECT_EQ(messageOf([&] { (void)parse(bad, F::pcd, "lzf.pcd"); }),
            "point cloud file 'lzf.pcd': its binary_compressed data is not valid LZF data of 42 "
            "bytes");
  std::string wrong = b.s;
  wrong[wrong.size() - c - 4] = 41;
  EXPECT_EQ(messageOf([&] { (void)parse(wrong, F::pcd, "lzf.pcd"); }),
            "point cloud file 'lzf.pcd': its compressed data unpacks to 41 bytes, but the 3 "
            "points its PCD header declares need 42");
  for (std::size_t n = 0; n < b.s.size(); ++n)
    EXPECT_NE(messageOf([&] { (void)parse(b.s.substr(0, n), F::pcd); }), "<no InputError>") << n;
}

// ---- KITTI -------------------------------------------------------------------------------

TEST(PointCloudKitti, RecordsOfFourFloats) {
  Bytes b;
  b.le(1.f)
      .le(2.f)
      .le(3.f)
      .le(0.25f)
      .le(kNaN)
      .le(0.f)
      .le(0.f)
      .le(0.f)
      .le(-1.f)
      .le(-2.f)
      .le(-3.f)
      .le(1.f);
  expectPoints(parse(b.s, F::kitti), {{1, 2, 3}, {-1, -2, -3}}, {0.25f, 1}, 1);
  expectPoints(parse("", F::kitti), {}, {}, 0);
}

// An intensity is copied as the file has it, a signalling NaN's bits too (a conversion through
// double would quiet it), so that writing the cloud back gives the file's bytes.
TEST(PointCloudKitti, IntensityBitsAreKept) {
  const std::uint32_t snan = 0xffbf0000u;
  Bytes b;
  b.le(1.f).le(2.f).le(3.f).le(snan);
  const PointCloud c = parse(b.s, F::kitti);
  ASSERT_EQ(c.intensity.size(), 1u);
  std::uint32_t bits = 0;
  std::memcpy(&bits, c.intensity.data(), 4);
  EXPECT_EQ(bits, snan);
  EXPECT_EQ(encodePointCloud(c, F::kitti), b.s);
  const PointCloud p = parse(encodePointCloud(c, F::ply), F::ply);
  std::memcpy(&bits, p.intensity.data(), 4);
  EXPECT_EQ(bits, snan);
}

// ---- writers -----------------------------------------------------------------------------

PointCloud randomCloud(std::size_t n, bool intensity, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-100, 100);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    if (intensity) c.intensity.push_back(u(rng));
  }
  c.points.emplace_back(-0.0f, std::numeric_limits<float>::denorm_min(),
                        std::numeric_limits<float>::max());
  if (intensity) c.intensity.push_back(kNaN);
  return c;
}

void expectSameBits(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_EQ(a.intensity.size(), b.intensity.size());
  // (memcmp must not see an empty vector's null data)
  EXPECT_TRUE(a.points.empty() ||
              std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Vec3f)) == 0);
  EXPECT_TRUE(a.intensity.empty() ||
              std::memcmp(a.intensity.data(), b.intensity.data(), a.intensity.size() * 4) == 0);
  EXPECT_EQ(b.skipped_no_return, 0u);
}

TEST(PointCloudWriters, PlyAndKittiRoundTripBitForBit) {
  for (bool with_i : {true, false}) {
    const PointCloud c = randomCloud(1000, with_i, with_i ? 1 : 2);
    const auto ply = sensorScratch() / "round.ply";
    const auto bin = sensorScratch() / "round.bin";
    writePointCloud(ply, c);
    writePointCloud(bin, c);
    expectSameBits(c, readPointCloud(ply));
    EXPECT_EQ(testing::readBytes(bin).size(), 16 * c.points.size());
    PointCloud from_bin = readPointCloud(bin);
    if (!with_i) {  // KITTI always has an intensity: 0 when the cloud had none
      EXPECT_EQ(from_bin.intensity, std::vector<float>(c.points.size(), 0.0f));
      from_bin.intensity.clear();
    }
    expectSameBits(c, from_bin);
  }
}

TEST(PointCloudWriters, PlyHeaderIsPlain) {
  PointCloud c;
  c.points = {{1, 2, 3}};
  c.intensity = {4};
  const std::string b = encodePointCloud(c, F::ply);
  EXPECT_EQ(b.substr(0, b.size() - 16),
            "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
            "property float y\nproperty float z\nproperty float intensity\nend_header\n");
  c.intensity.clear();
  const std::string xyz = encodePointCloud(c, F::ply);
  EXPECT_EQ(xyz.substr(0, xyz.size() - 12),
            "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n");
  EXPECT_EQ(messageOf([&] { writePointCloud(sensorScratch() / "out.pcd", c); }),
            "cannot write point cloud file '" + (sensorScratch() / "out.pcd").string() +
                "': PCD is read only (write .ply or .bin)");
  EXPECT_EQ(messageOf([&] { writePointCloud(sensorScratch() / "out.xyz", c); }),
            "cannot write point cloud file '" + (sensorScratch() / "out.xyz").string() +
                "': unknown extension '.xyz' (valid: .ply, .pcd, .bin)");
}

// ---- bad input: the catalogue ------------------------------------------------------------

struct BadCloud {
  const char* case_name;
  std::string bytes;
  F format;
  const char* file;
  std::string message;
};

void PrintTo(const BadCloud& c, std::ostream* os) { *os << c.case_name; }

std::string plyXyzLe(int records) {
  Bytes b;
  b.text(kPlyXyzLe);
  for (int i = 0; i < 3 * records; ++i) b.le(static_cast<float>(i));
  return b.s;
}

std::string kittiRecords(std::initializer_list<float> v) {
  Bytes b;
  for (float x : v) b.le(x);
  return b.s;
}

std::string plyDoubles(double x) {
  Bytes b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n");
  b.le(x).le(0.0).le(0.0);
  return b.s;
}

std::string pcdXyzBinary(int records) {
  Bytes b;
  b.text("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n");
  for (int i = 0; i < 3 * records; ++i) b.le(static_cast<float>(i));
  return b.s;
}

std::string pcdCompressedClaiming(std::uint32_t unpacked) {
  Bytes b;
  b.text("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000\nHEIGHT 1\nDATA binary_compressed\n");
  b.le<std::uint32_t>(10).le(unpacked).text(std::string(10, '\0'));
  return b.s;
}

const std::string kPlyAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nend_header\n";

class BadCloudTest : public ::testing::TestWithParam<BadCloud> {};

TEST_P(BadCloudTest, OneMessageNamingFileLineAndValue) {
  const BadCloud& c = GetParam();
  EXPECT_EQ(messageOf([&] { (void)parsePointCloud(c.bytes, c.format, c.file); }), c.message);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, BadCloudTest,
    ::testing::Values(
        BadCloud{"PlyBinaryTruncated", plyXyzLe(2), F::ply, "cut.ply",
                 "point cloud file 'cut.ply' is truncated: the 3 vertices its binary PLY header "
                 "declares need at least 151 bytes, the file has 139"},
        BadCloud{"PlyAsciiTruncated", kPlyAsciiHead + "1 2 3\n4 5 6\n", F::ply, "short.ply",
                 "point cloud file 'short.ply' is truncated: its PLY header declares 3 vertices, "
                 "the file has 2"},
        BadCloud{"PlyNoEndHeader", "ply\nformat ascii 1.0\nelement vertex 1\n", F::ply, "h.ply",
                 "point cloud file 'h.ply' is a PLY file whose header has no 'end_header'"},
        BadCloud{"PlyNotPly", "solid cube\n", F::ply, "cube.ply",
                 "point cloud file 'cube.ply' is not a PLY file (it does not start with 'ply')"},
        BadCloud{"PlyNoVertex", "ply\nformat ascii 1.0\nelement face 0\nend_header\n", F::ply,
                 "f.ply", "point cloud file 'f.ply' has no 'vertex' element"},
        BadCloud{"PlyNoZ",
                 "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                 "y\nend_header\n",
                 F::ply, "xy.ply", "point cloud file 'xy.ply' has no vertex property 'z'"},
        BadCloud{"PlyIntegerCoordinate",
                 "ply\nformat ascii 1.0\nelement vertex 0\nproperty int x\nend_header\n", F::ply,
                 "i.ply", "i.ply:4: vertex property 'x' must be float or double"},
        BadCloud{"PlyUnknownType",
                 "ply\nformat ascii 1.0\nelement vertex 0\nproperty half x\nend_header\n", F::ply,
                 "t.ply",
                 "t.ply:4: unknown PLY property type 'half' (valid: char, uchar, short, ushort, "
                 "int, uint, float, double, int8 ... float64)"},
        BadCloud{"PlyUnknownFormat", "ply\nformat binary_middle_endian 1.0\nend_header\n", F::ply,
                 "m.ply",
                 "m.ply:2: unknown PLY format 'binary_middle_endian' (valid: ascii, "
                 "binary_little_endian, binary_big_endian)"},
        BadCloud{"PlyBadCount", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n", F::ply,
                 "c.ply",
                 "c.ply:3: element 'vertex' has a count 'many' that is not a whole number"},
        BadCloud{"PlyAsciiInfinite", kPlyAsciiHead + "1 inf 2\n", F::ply, "inf.ply",
                 "inf.ply:8: vertex 0 has an infinite coordinate (y = inf)"},
        BadCloud{"PlyAsciiNonNumeric", kPlyAsciiHead + "1 2 3\n4 five 6\n", F::ply, "n.ply",
                 "n.ply:9: vertex 1 has a non-numeric y 'five'"},
        BadCloud{"PlyAsciiValueCount", kPlyAsciiHead + "1 2 3 4\n", F::ply, "v.ply",
                 "v.ply:8: vertex 0 has 4 values, its PLY header's properties need 3"},
        BadCloud{"PlyBinaryBeyondFloat", plyDoubles(1e300), F::ply, "big.ply",
                 "point cloud file 'big.ply': vertex 0 has a coordinate beyond float's range "
                 "(x = 1e+300)"},
        BadCloud{"PlyBinaryInfinite", plyDoubles(-std::numeric_limits<double>::infinity()), F::ply,
                 "inf.ply",
                 "point cloud file 'inf.ply': vertex 0 has an infinite coordinate (x = -inf)"},
        BadCloud{"PcdAsciiFewerPointsThanDeclared", kPcdXyziHeader + "DATA ascii\n1 2 3 4\n",
                 F::pcd, "short.pcd",
                 "point cloud file 'short.pcd' is truncated: its PCD header declares 3 points, "
                 "the data has 1"},
        BadCloud{"PcdAsciiMorePointsThanDeclared",
                 kPcdXyziHeader + "DATA ascii\n1 2 3 4\n1 2 3 4\n1 2 3 4\n1 2 3 4\n", F::pcd,
                 "long.pcd", "long.pcd:15: more points than the 3 its PCD header declares"},
        BadCloud{"PcdBinaryFewerBytesThanDeclared", pcdXyzBinary(2), F::pcd, "short.pcd",
                 "point cloud file 'short.pcd' is truncated: the 3 points its PCD header "
                 "declares need 36 bytes of binary data, the file has 24"},
        BadCloud{"PcdBinaryMoreBytesThanDeclared", pcdXyzBinary(4), F::pcd, "long.pcd",
                 "point cloud file 'long.pcd' has 12 bytes after the 3 points its PCD header "
                 "declares"},
        BadCloud{"PcdPointsNotWidthTimesHeight",
                 "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 640\nHEIGHT 480\nPOINTS 1000\n"
                 "DATA binary\n",
                 F::pcd, "wh.pcd", "wh.pcd:6: POINTS 1000 is not WIDTH x HEIGHT = 640 x 480"},
        BadCloud{"PcdCompressedClaimsTooMuch", pcdCompressedClaiming(12000000), F::pcd, "huge.pcd",
                 "point cloud file 'huge.pcd': its 10 bytes of compressed data cannot unpack to "
                 "12000000 bytes (LZF unpacks at most 88-fold)"},
        BadCloud{"PcdAsciiInfinite", kPcdXyziHeader + "DATA ascii\n-inf 2 3 4\n", F::pcd, "inf.pcd",
                 "inf.pcd:12: point 0 has an infinite coordinate (x = -inf)"},
        BadCloud{"PcdAsciiValueCount", kPcdXyziHeader + "DATA ascii\n1 2 3\n", F::pcd, "v.pcd",
                 "v.pcd:12: point 0 has 3 values, the PCD header's fields need 4"},
        BadCloud{"PcdViewpointNotIdentity",
                 "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\n"
                 "VIEWPOINT 1 0 0 1 0 0 0\nDATA ascii\n",
                 F::pcd, "vp.pcd",
                 "vp.pcd:6: VIEWPOINT '1 0 0 1 0 0 0' is not the identity '0 0 0 1 0 0 0' (the "
                 "points are read in the sensor frame; the sensor's pose comes from the "
                 "trajectory)"},
        BadCloud{"PcdNoZ", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 0\nHEIGHT 1\nDATA ascii\n",
                 F::pcd, "xy.pcd", "point cloud file 'xy.pcd' has no field 'z' (FIELDS x y)"},
        BadCloud{"PcdIntegerCoordinate",
                 "FIELDS x y z\nSIZE 4 4 4\nTYPE F I F\nWIDTH 0\nHEIGHT 1\nDATA ascii\n", F::pcd,
                 "i.pcd", "i.pcd:3: field 'y' must be TYPE F with COUNT 1, got TYPE I COUNT 1"},
        BadCloud{"PcdSizeCount",
                 "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nDATA ascii\n", F::pcd,
                 "s.pcd", "s.pcd:2: SIZE has 2 values, FIELDS has 3"},
        BadCloud{"PcdBadSize",
                 "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nDATA "
                 "ascii\n",
                 F::pcd, "s.pcd",
                 "s.pcd:2: SIZE '2' of field 'z' is not a size of TYPE F (4 or 8)"},
        BadCloud{"PcdUnknownData",
                 "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nDATA binary_lz4\n",
                 F::pcd, "d.pcd",
                 "d.pcd:6: unknown DATA 'binary_lz4' (valid: ascii, binary, binary_compressed)"},
        BadCloud{"PcdNoData", "FIELDS x y z\n", F::pcd, "d.pcd",
                 "point cloud file 'd.pcd' has a PCD header without a 'DATA' line"},
        BadCloud{"PcdUnknownKeyword", "FIELDS x y z\nCOLOUR red\n", F::pcd, "k.pcd",
                 "k.pcd:2: unknown PCD header keyword 'COLOUR'"},
        BadCloud{"KittiNotMultipleOf16", std::string(17, '\0'), F::kitti, "odd.bin",
                 "point cloud file 'odd.bin' has 17 bytes, not a whole number of 16-byte KITTI "
                 "records (float32 x, y, z, intensity)"},
        BadCloud{"KittiInfinite", kittiRecords({1, 2, 3, 4, 5, 6, -kInf, 7}), F::kitti, "inf.bin",
                 "point cloud file 'inf.bin': point 1 has an infinite coordinate (z = -inf)"}),
    [](const auto& info) { return std::string(info.param.case_name); });

TEST(PointCloudFiles, FileErrorsNameTheFile) {
  const auto dir = sensorScratch();
  EXPECT_EQ(messageOf([&] { (void)readPointCloud(dir / "nope.ply"); }),
            "cannot read point cloud file '" + (dir / "nope.ply").string() + "': no such file");
  EXPECT_EQ(messageOf([&] { (void)readPointCloud(dir / "cloud.xyz"); }),
            "cannot read point cloud file '" + (dir / "cloud.xyz").string() +
                "': unknown extension '.xyz' (valid: .ply, .pcd, .bin)");
  const auto bin = dir / "mem.bin";
  testing::writeBytes(bin, std::string(16 * 1000, '\0'));
  EXPECT_EQ(messageOf([&] {
              (void)parsePointCloud(testing::readBytes(bin), F::kitti, "mem.bin", 15000);
            }),
            "point cloud 'mem.bin' needs 15.6 KiB (1000 points at 16 B per point), more than the "
            "memory limit of 14.6 KiB");
  EXPECT_EQ(messageOf([&] { (void)readPointCloud(bin, 1000); }),
            "point cloud file '" + bin.string() +
                "' needs 15.6 KiB (its bytes, read whole), more than the memory limit of 1000 B");
}

}  // namespace
}  // namespace voxprm
