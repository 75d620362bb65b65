// The bad-input catalogue (docs/errors.md), end to end: each row runs the real voxprm binary on
// a fixture written here and asserts exit status 2, exactly one stderr line
// "voxprm: error: <message>", nothing on stdout, and that the run's output file or folder does
// not exist afterwards. The cfg parser's own catalogue (line numbers, every key) is
// tests/problem/problem_test.cpp; this table covers every way bad input reaches the CLI.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
const fs::path kData = VOXPRM_DATA_DIR "/omplapp";

// Easy with its meshes beside it; every run uses relative names, so messages are exact.
const std::string kEasyCfg =
    "[problem]\n"               // 1
    "robot = Easy_robot.dae\n"  // 2
    "world = Easy_env.dae\n"    // 3
    "start.x = 270.0\n"         // 4
    "start.y = 160.0\n"         // 5
    "start.z = -200.0\n"        // 6
    "start.theta = 0\n"         // 7
    "start.axis.x = 1\n"        // 8
    "start.axis.y = 0\n"        // 9
    "start.axis.z = 0\n"        // 10
    "goal.x = 270.0\n"          // 11
    "goal.y = 160.0\n"          // 12
    "goal.z = -400.0\n"         // 13
    "goal.theta = 0\n"          // 14
    "goal.axis.x = 1\n"         // 15
    "goal.axis.y = 0\n"         // 16
    "goal.axis.z = 0\n"         // 17
    "volume.min.x = 14.46\n"    // 18
    "volume.min.y = -24.25\n"   // 19
    "volume.min.z = -504.85\n"  // 20
    "volume.max.x = 457.96\n"   // 21
    "volume.max.y = 321.25\n"   // 22
    "volume.max.z = -72.85\n"   // 23
    "[benchmark]\n"             // 24
    "time_limit = 20.0\n";      // 25

void write(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

// Easy's cfg with one line replaced (`from` must be a whole line of kEasyCfg).
void writeCfg(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = kEasyCfg;
  const auto at = text.find(from + "\n");
  if (at == std::string::npos) throw std::runtime_error("no line '" + from + "'");
  text.replace(at, from.size() + 1, to.empty() ? "" : to + "\n");
  write(testing::scratchDir() / name, text);
}

template <class T>
std::string bytesOf(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}

// A binary STL: 80-byte header, the declared triangle count, `records` 50-byte records.
std::string binaryStl(std::uint32_t declared, int records) {
  std::string s(80, '\0');
  s += bytesOf(declared);
  const float rec[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (int i = 0; i < records; ++i) s += bytesOf(rec) + std::string(2, '\0');
  return s;
}

// Writes every fixture once into the scratch folder (the runs' working directory).
void writeFixtures() {
  static const bool done = [] {
    const fs::path d = testing::scratchDir();
    fs::copy_file(kData / "Easy_robot.dae", d / "Easy_robot.dae");
    fs::copy_file(kData / "Easy_env.dae", d / "Easy_env.dae");
    write(d / "easy.cfg", kEasyCfg);
    write(d / "Easy.path", "270 160 -200 0 0 0 1\n");
    fs::create_directories(d / "folder.cfg");
    fs::create_directories(d / "meshdir.dae");
    // A FIFO blocks a reader until a writer comes: without the regular-file check, a hang.
    ::mkfifo((d / "fifo.cfg").c_str(), 0644);
    ::mkfifo((d / "fifo.dae").c_str(), 0644);
    write(d / "afile", "x");
    std::string binary;
    for (int i = 0; i < 256; ++i) binary.push_back(static_cast<char>(i));
    write(d / "binary.cfg", binary);
    write(d / "binary.path", binary);
    write(d / "short.path", "1 2 3 0 0 0\n");
    write(d / "traj.txt", "0 270 160 -200 0 0 0 1\n0.1 270 160 -210 0 0 0 1\n");
    write(d / "short_traj.txt", "0 270 160 -200 0 0 0 1\n0.1 270 160 -210 0 0 1\n");
    write(d / "negative_traj.txt", "-1 270 160 -200 0 0 0 1\n");
    fs::create_directories(d / "oldscans");
    write(d / "oldscans" / "scan_000000_0.000000.ply", "x");

    writeCfg("noequals.cfg", "start.y = 160.0", "start.y 160.0");
    writeCfg("nokey.cfg", "goal.z = -400.0", "");
    writeCfg("nonnumeric.cfg", "start.x = 270.0", "start.x = abc");
    writeCfg("nan.cfg", "start.x = 270.0", "start.x = nan");
    writeCfg("inf.cfg", "goal.y = 160.0", "goal.y = -inf");
    writeCfg("zeroaxis.cfg", "goal.axis.x = 1", "goal.axis.x = 0");
    writeCfg("volume.cfg", "volume.max.z = -72.85", "volume.max.z = -504.85");
    writeCfg("timelimit.cfg", "time_limit = 20.0", "time_limit = 0");
    writeCfg("repeat.cfg", "goal.theta = 0", "start.x = 271\ngoal.theta = 0");
    // Start / goal on the wall between them (validate's first collision on the straight line).
    writeCfg("startcontact.cfg", "start.z = -200.0", "start.z = -315");
    writeCfg("goalcontact.cfg", "goal.z = -400.0", "goal.z = -315");
    writeCfg("nomesh.cfg", "robot = Easy_robot.dae", "robot = nope.dae");
    writeCfg("meshdir.cfg", "world = Easy_env.dae", "world = meshdir.dae");
    writeCfg("meshfifo.cfg", "world = Easy_env.dae", "world = fifo.dae");
    // Meshes: each as the world of a cfg.
    const std::vector<std::pair<std::string, std::string>> meshes = {
        {"empty.stl", ""},
        {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
        {"degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n"},
        {"garbage.xyz", "this is not a mesh\n"},
        {"truncated.stl", binaryStl(1000, 2)},
        {"huge.stl", binaryStl(0xffffffffu, 1)},
        {"truncated.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1000\n"
         "property list uchar int vertex_indices\nend_header\n" +
             std::string(36, '\0') + "\3" + std::string(12, '\0')},
    };
    for (const auto& [file, bytes] : meshes) {
      write(d / file, bytes);
      writeCfg("world_" + file + ".cfg", "world = Easy_env.dae", "world = " + file);
    }
    return true;
  }();
  (void)done;
}

struct BadInput {
  const char* name;
  std::string args;     // after `voxprm`, run in the scratch folder
  std::string message;  // stderr is exactly "voxprm: error: " + message + "\n"
  std::string output;   // must not exist after the run ("" when the case has none)
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

const std::string kSamplers =
    "uniform, gaussian, bridge, obstacle, maxclear, medial, medial-band, voxel";

// Thread counts: lo..8 x the machine's hardware threads (std::thread::hardware_concurrency(), 1
// when unknown), the reason in the message.
const std::int64_t kHardwareThreads =
    std::thread::hardware_concurrency() == 0 ? 1 : std::thread::hardware_concurrency();
const std::int64_t kMaxThreads = 8 * kHardwareThreads;
std::string threadsMessage(const std::string& option, std::int64_t lo, const std::string& got) {
  return option + ": must be in " + std::to_string(lo) + ".." + std::to_string(kMaxThreads) +
         " (8 x the " + std::to_string(kHardwareThreads) +
         (kHardwareThreads == 1 ? " hardware thread" : " hardware threads") + "), got " + got;
}
const std::string kOneThreadTooMany = std::to_string(kMaxThreads + 1);

const std::string kSeedMessage = "--seed: must be a non-negative integer below 2^64, got ";
// A query that needs no roadmap file: its options are checked before the file is read.
const std::string kQuery =
    "query m.vxr --start 270 160 -200 0 0 0 1 --goal 270 160 -400 0 0 0 1 --out q.path";

// The catalogue. Keep docs/errors.md in step (same case names).
const std::vector<BadInput> kCatalogue = {
    // Files.
    {"CfgMissing", "plan nope.cfg --out p.path",
     "cannot read problem file 'nope.cfg': no such file", "p.path"},
    {"CfgIsAFolder", "plan folder.cfg --out p.path",
     "cannot read problem file 'folder.cfg': it is a directory", "p.path"},
    {"CfgIsBinary", "plan binary.cfg --out p.path",
     "binary.cfg: not a text cfg file (binary data at byte 0)", "p.path"},
    {"CfgIsAFifo", "plan fifo.cfg --out p.path",
     "cannot read problem file 'fifo.cfg': not a regular file", "p.path"},
    {"PathIsADevice", "validate easy.cfg /dev/zero",
     "cannot read path file '/dev/zero': not a regular file", ""},
    {"MeshMissing", "plan nomesh.cfg --out p.path",
     "cannot read mesh file 'nope.dae': no such file", "p.path"},
    {"MeshIsAFolder", "plan meshdir.cfg --out p.path",
     "cannot read mesh file 'meshdir.dae': it is a directory", "p.path"},
    {"MeshIsAFifo", "plan meshfifo.cfg --out p.path",
     "cannot read mesh file 'fifo.dae': not a regular file", "p.path"},
    // The cfg's contents.
    {"CfgLineWithoutEquals", "plan noequals.cfg --out p.path",
     "noequals.cfg:5: expected 'key = value', got 'start.y 160.0'", "p.path"},
    {"CfgMissingKey", "plan nokey.cfg --out p.path",
     "nokey.cfg: missing required key 'goal.z' in [problem]", "p.path"},
    {"CfgNonNumeric", "plan nonnumeric.cfg --out p.path",
     "nonnumeric.cfg:4: key 'start.x' has a non-numeric value 'abc'", "p.path"},
    {"CfgNaN", "plan nan.cfg --out p.path", "nan.cfg:4: key 'start.x' must be finite, not 'nan'",
     "p.path"},
    {"CfgInfinite", "plan inf.cfg --out p.path",
     "inf.cfg:12: key 'goal.y' must be finite, not '-inf'", "p.path"},
    {"CfgZeroAxis", "plan zeroaxis.cfg --out p.path",
     "zeroaxis.cfg:15: rotation axis 'goal.axis' is zero", "p.path"},
    {"CfgVolumeMinNotBelowMax", "voxelize volume.cfg --out-dir vox",
     "volume.cfg:23: volume.min.z = -504.85 is not below volume.max.z = -504.85", "vox"},
    {"CfgTimeLimitZero", "plan timelimit.cfg --out p.path",
     "timelimit.cfg:25: key 'time_limit' must be positive, not '0'", "p.path"},
    {"CfgRepeatedKey", "plan repeat.cfg --out p.path",
     "repeat.cfg:14: key 'start.x' repeats line 4", "p.path"},
    {"StartInContact", "plan startcontact.cfg --out p.path",
     "startcontact.cfg: start pose (x, y, z = 270, 160, -315) is in contact with the world mesh "
     "'Easy_env.dae'",
     "p.path"},
    {"GoalInContact", "plan goalcontact.cfg --out p.path",
     "goalcontact.cfg: goal pose (x, y, z = 270, 160, -315) is in contact with the world mesh "
     "'Easy_env.dae'",
     "p.path"},
    // Meshes.
    {"MeshEmpty", "plan world_empty.stl.cfg --out p.path",
     "cannot read mesh file 'empty.stl': File is empty", "p.path"},
    {"MeshWithoutTriangles", "plan world_points.obj.cfg --out p.path",
     "cannot read mesh file 'points.obj': Validation failed: Mesh  contains no faces", "p.path"},
    {"MeshOnlyDegenerate", "plan world_degenerate.obj.cfg --out p.path",
     "mesh file 'degenerate.obj' has only degenerate triangles (2)", "p.path"},
    {"MeshUnknownFormat", "plan world_garbage.xyz.cfg --out p.path",
     "cannot read mesh file 'garbage.xyz': No suitable reader found for the file format of file "
     "\"garbage.xyz\".",
     "p.path"},
    {"MeshTruncatedStl", "plan world_truncated.stl.cfg --out p.path",
     "mesh file 'truncated.stl' is truncated: the 1000 triangles its binary STL header declares "
     "need at least 50084 bytes, the file has 184",
     "p.path"},
    {"MeshHugeStl", "voxelize huge.stl --out-dir vox",
     "mesh file 'huge.stl' is truncated: the 4294967295 triangles its binary STL header declares "
     "need at least 214748364834 bytes, the file has 134",
     "vox"},
    {"MeshTruncatedPly", "voxelize truncated.ply --out-dir vox",
     "mesh file 'truncated.ply' is truncated: the 1000 'face' elements its binary PLY header "
     "declares need at least 222 bytes, the file has 221",
     "vox"},
    // plan's options.
    {"PlanTimeLimitZero", "plan easy.cfg --time-limit 0 --out p.path",
     "--time-limit: must be a positive number of seconds, got 0", "p.path"},
    {"PlanTimeLimitNegative", "plan easy.cfg --time-limit -1 --out p.path",
     "--time-limit: must be a positive number of seconds, got -1", "p.path"},
    {"PlanTimeLimitNaN", "plan easy.cfg --time-limit nan --out p.path",
     "--time-limit: must be a positive number of seconds, got nan", "p.path"},
    {"PlanTimeLimitMinusInfinity", "plan easy.cfg --time-limit -inf --out p.path",
     "--time-limit: must be a positive number of seconds, got -inf", "p.path"},
    {"PlanThreadsZero", "plan easy.cfg --threads 0 --out p.path",
     threadsMessage("--threads", 1, "0"), "p.path"},
    {"PlanThreadsNegative", "plan easy.cfg --threads -1 --out p.path",
     threadsMessage("--threads", 1, "-1"), "p.path"},
    {"PlanThreadsOneTooMany", "plan easy.cfg --threads " + kOneThreadTooMany + " --out p.path",
     threadsMessage("--threads", 1, kOneThreadTooMany), "p.path"},
    {"PlanThreadsABillion", "plan easy.cfg --threads 1000000000 --out p.path",
     threadsMessage("--threads", 1, "1000000000"), "p.path"},
    {"PlanSeedNegative", "plan easy.cfg --seed -5 --out p.path", kSeedMessage + "-5", "p.path"},
    {"PlanSeedTwoToThe64", "plan easy.cfg --seed 18446744073709551616 --out p.path",
     kSeedMessage + "18446744073709551616", "p.path"},
    {"PlanSeedFraction", "plan easy.cfg --seed 1.5 --out p.path", kSeedMessage + "1.5", "p.path"},
    {"PlanExpandEveryNegative", "plan easy.cfg --expand-every -1 --out p.path",
     "--expand-every: must be in 0..4294967295, got -1", "p.path"},
    {"PlanExpandEveryTooLarge", "plan easy.cfg --expand-every 4294967296 --out p.path",
     "--expand-every: must be in 0..4294967295, got 4294967296", "p.path"},
    {"PlanThreadsNotANumber", "plan easy.cfg --threads two --out p.path",
     "Could not convert: --threads = two (see voxprm --help)", "p.path"},
    {"PlanRelaxationOutOfRange", "plan easy.cfg --relaxation 27 --out p.path",
     "--relaxation: must be in 0..26, got 27", "p.path"},
    {"PlanRelaxationBelowTheDefault", "plan easy.cfg --relaxation -2 --out p.path",
     "--relaxation: must be in 0..26, got -2", "p.path"},
    {"PlanResolutionOutOfRange", "plan easy.cfg --resolution 100000 --out p.path",
     "--resolution: must be in 2..2048, got 100000", "p.path"},
    {"PlanResolutionOne", "plan easy.cfg --resolution 1 --out p.path",
     "--resolution: must be in 2..2048, got 1", "p.path"},
    {"PlanGridOverMemoryLimit", "plan easy.cfg --resolution 2048 --out p.path",
     "voxel map needs 54.7 GiB (2048 x 1596 x 1995 voxels at 9 B per voxel), more than the "
     "memory limit of 8.00 GiB",
     "p.path"},
    {"PlanUnknownSampler", "plan easy.cfg --sampler magic --out p.path",
     "unknown sampler 'magic' (valid: " + kSamplers + ")", "p.path"},
    {"PlanUnknownPlanner", "plan easy.cfg --planner rrt --out p.path",
     "unknown planner 'rrt' (valid: prm, lazyprm, prmstar, rrtconnect, portfolio)", "p.path"},
    {"PlanUnknownSamplerSetting", "plan easy.cfg --sampler voxel:colour=1 --out p.path",
     "unknown voxel sampler setting 'colour' (valid: resolution, relaxation, band, alpha, "
     "uniform, gaussian, refine, dither, aligned, bridge, late_bridge, late_after, "
     "bridge_sigma, bridge_near, passage, robot_aware, border, triangles)",
     "p.path"},
    {"PlanSamplerRelaxationOutOfRange", "plan easy.cfg --sampler voxel:relaxation=30 --out p.path",
     "voxel sampler setting 'relaxation': must be in 0..26, got 30", "p.path"},
    {"PlanSamplerLateBridgeTooLarge", "plan easy.cfg --sampler voxel:late_bridge=1.5 --out p.path",
     "voxel sampler setting 'late_bridge': must be in [0, 1], got 1.5", "p.path"},
    {"PlanSamplerBridgeNearNegative", "plan easy.cfg --sampler voxel:bridge_near=-1 --out p.path",
     "voxel sampler setting 'bridge_near': must be a finite number >= 0, got -1", "p.path"},
    {"PlanSamplerBridgeSigmaNegative",
     "plan easy.cfg --sampler voxel:bridge_sigma=-0.5 --out p.path",
     "voxel sampler setting 'bridge_sigma': must be a finite number >= 0, got -0.5", "p.path"},
    {"PlanSamplerResolutionOverflow", "plan easy.cfg --sampler voxel:resolution=1e12 --out p.path",
     "voxel sampler setting 'resolution': must be in 2..2048, got 1e+12", "p.path"},
    {"PlanSamplerRefineNegative", "plan easy.cfg --sampler voxel:refine=-5 --out p.path",
     "voxel sampler setting 'refine': must be in 0..1000, got -5", "p.path"},
    {"PlanSamplerSettingRepeated",
     "plan easy.cfg --sampler voxel:band=4,uniform=0.3,band=5 --out p.path",
     "voxel sampler setting 'band' is given twice: 'band=4' and 'band=5'", "p.path"},
    {"PlanUnknownConnectStrategy", "plan easy.cfg --connect bogus --out p.path",
     "unknown --connect strategy 'bogus' (valid: all, component)", "p.path"},
    {"PlanRotationWeightNegative", "plan easy.cfg --rotation-weight -2 --out p.path",
     "--rotation-weight: must be a finite number >= 0, got -2", "p.path"},
    {"PlanRotationWeightInfinite", "plan easy.cfg --rotation-weight inf --out p.path",
     "--rotation-weight: must be a finite number >= 0, got inf", "p.path"},
    {"PlanSimplifyTooMany", "plan easy.cfg --simplify 101 --out p.path",
     "--simplify: must be in 0..100, got 101", "p.path"},
    {"PlanOutInMissingFolder", "plan easy.cfg --out nodir/p.path",
     "--out: cannot write 'nodir/p.path': folder 'nodir' does not exist", "nodir"},
    {"PlanOutIsAFolder", "plan easy.cfg --out folder.cfg --ply p.ply",
     "--out: cannot write 'folder.cfg': it is a directory", "p.ply"},
    {"PlanSlicesIntoAFile", "plan easy.cfg --out p.path --slices afile/s",
     "--slices: cannot create folder 'afile/s': 'afile' is a file", "p.path"},
    // roadmap build's options.
    {"RoadmapSamplesZero", "roadmap build easy.cfg --out m.vxr --samples 0",
     "--samples: must be in 1..4294967295, got 0", "m.vxr"},
    {"RoadmapSamplesNegative", "roadmap build easy.cfg --out m.vxr --samples -1",
     "--samples: must be in 1..4294967295, got -1", "m.vxr"},
    {"RoadmapSamplesTooMany", "roadmap build easy.cfg --out m.vxr --samples 4294967296",
     "--samples: must be in 1..4294967295, got 4294967296", "m.vxr"},
    {"RoadmapTimeLimitNaN", "roadmap build easy.cfg --out m.vxr --time-limit nan",
     "--time-limit: must be a positive number of seconds, got nan", "m.vxr"},
    {"RoadmapSeedNegative", "roadmap build easy.cfg --out m.vxr --seed -1", kSeedMessage + "-1",
     "m.vxr"},
    {"RoadmapThreadsABillion", "roadmap build easy.cfg --out m.vxr --threads 1000000000",
     threadsMessage("--threads", 1, "1000000000"), "m.vxr"},
    {"RoadmapNeighborsNegative", "roadmap build easy.cfg --out m.vxr --neighbors -1",
     "--neighbors: must be in 0..4294967295, got -1", "m.vxr"},
    {"RoadmapResolutionOutOfRange", "roadmap build easy.cfg --out m.vxr --resolution 2049",
     "--resolution: must be in 2..2048, got 2049", "m.vxr"},
    {"RoadmapRelaxationOutOfRange", "roadmap build easy.cfg --out m.vxr --relaxation 27",
     "--relaxation: must be in 0..26, got 27", "m.vxr"},
    // query's options (checked before the roadmap file is read).
    {"QueryTimeLimitZero", kQuery + " --time-limit 0",
     "--time-limit: must be a positive number of seconds, got 0", "q.path"},
    {"QueryTimeLimitNaN", kQuery + " --time-limit nan",
     "--time-limit: must be a positive number of seconds, got nan", "q.path"},
    {"QueryThreadsZero", kQuery + " --threads 0", threadsMessage("--threads", 1, "0"), "q.path"},
    {"QueryThreadsABillion", kQuery + " --threads 1000000000",
     threadsMessage("--threads", 1, "1000000000"), "q.path"},
    {"QueryStartNotFinite",
     "query m.vxr --start 270 nan -200 0 0 0 1 --goal 270 160 -400 0 0 0 1 --out q.path",
     "--start: must be 7 finite numbers (x y z qx qy qz qw), got nan", "q.path"},
    // voxelize's options.
    {"VoxelizeResolutionZero", "voxelize easy.cfg --resolution 0 --out-dir vox",
     "--resolution: must be in 1..4096, got 0", "vox"},
    {"VoxelizeResolutionTooLarge", "voxelize easy.cfg --resolution 100000 --out-dir vox",
     "--resolution: must be in 1..4096, got 100000", "vox"},
    {"VoxelizeGridTooLarge", "voxelize easy.cfg --resolution 4096 --out-dir vox",
     "voxel grid: 4096 x 3191 x 3990 voxels is too large for exact float32 distances (the sum "
     "of (cells - 1)^2 over the axes must stay below 2^24, e.g. 2365 cells per axis for a cube)",
     "vox"},
    {"VoxelizeThreadsNegative", "voxelize easy.cfg --threads -1 --out-dir vox",
     threadsMessage("--threads", 0, "-1"), "vox"},
    {"VoxelizeThreadsOneTooMany",
     "voxelize easy.cfg --threads " + kOneThreadTooMany + " --out-dir vox",
     threadsMessage("--threads", 0, kOneThreadTooMany), "vox"},
    {"VoxelizeMaxMemoryNaN", "voxelize easy.cfg --max-memory-mb nan --out-dir vox",
     "--max-memory-mb: must be a positive number, got nan", "vox"},
    {"VoxelizeVoxelSizeNaN", "voxelize easy.cfg --voxel-size nan --out-dir vox",
     "--voxel-size: must be a positive number of metres, got nan", "vox"},
    {"VoxelizeSliceAtNaN", "voxelize easy.cfg --slice-at 0 nan 0 --out-dir vox",
     "--slice-at: must be 3 finite numbers (X Y Z in metres), got nan", "vox"},
    {"VoxelizeSliceAtOutsideTheGrid",
     "voxelize easy.cfg --resolution 16 --slice-at 0 0 0 --out-dir vox",
     "--slice-at 0 0 0: outside the grid, which spans (14.46, -24.25, -504.85) .. (457.96, "
     "336.094, -61.35)",
     "vox"},
    {"VoxelizeGridOverMemoryLimit",
     "voxelize easy.cfg --resolution 1000 --max-memory-mb 64 --out-dir vox",
     "voxel map needs 3.54 GiB (1000 x 780 x 975 voxels at 5 B per voxel), more than the memory "
     "limit of 64.0 MiB",
     "vox"},
    {"VoxelizeVoxelSizeZero", "voxelize easy.cfg --voxel-size 0 --out-dir vox",
     "--voxel-size: must be a positive number of metres, got 0", "vox"},
    {"VoxelizeRelaxationOutOfRange", "voxelize easy.cfg --relaxation -1 --out-dir vox",
     "--relaxation: must be in 0..26, got -1", "vox"},
    {"VoxelizeUnknownMetric", "voxelize easy.cfg --metric manhattan --out-dir vox",
     "--metric: unknown metric 'manhattan' (expected euclidean or chessboard)", "vox"},
    {"VoxelizeBadSlice", "voxelize easy.cfg --slice w=1 --out-dir vox",
     "--slice: expected AXIS=POSITION such as z=0.4 (axis x, y or z, position in metres), got "
     "'w=1'",
     "vox"},
    {"VoxelizeSliceOutsideTheGrid",
     "voxelize easy.cfg --resolution 16 --slice z=-300 --slice z=5000 --out-dir vox",
     "--slice z=5000: outside the grid, which spans -504.85 .. -61.35 along that axis", "vox"},
    {"VoxelizeOutDirUnderAFile", "voxelize easy.cfg --resolution 16 --out-dir afile/vox",
     "--out-dir: cannot create folder 'afile/vox': 'afile' is a file", ""},
    // validate's options and path files.
    {"ValidateScaleZero", "validate easy.cfg Easy.path --resolution-scale 0",
     "--resolution-scale: must be in (0, 1e6], got 0", ""},
    {"ValidateScaleNaN", "validate easy.cfg Easy.path --resolution-scale nan",
     "--resolution-scale: must be in (0, 1e6], got nan", ""},
    {"ValidateScaleTooLarge", "validate easy.cfg Easy.path --resolution-scale 2e6",
     "--resolution-scale: must be in (0, 1e6], got 2e+06", ""},
    {"ValidatePathMissing", "validate easy.cfg nope.path",
     "cannot read path file 'nope.path': no such file", ""},
    {"ValidatePathBinary", "validate easy.cfg binary.path",
     "binary.path: not a text path file (binary data at byte 0)", ""},
    {"ValidatePathShortLine", "validate easy.cfg short.path",
     "short.path:1: expected 7 numbers 'x y z qx qy qz qw', got '1 2 3 0 0 0'", ""},
    // view's options.
    {"ViewNothingToWrite", "view easy.cfg",
     "view: nothing to write: give --html, --glb and/or --ply", ""},
    {"ViewPosesNegative", "view easy.cfg --glb v.glb --poses -1",
     "--poses: must be in 0..10000, got -1", "v.glb"},
    {"ViewPosesTooMany", "view easy.cfg --glb v.glb --poses 10001",
     "--poses: must be in 0..10000, got 10001", "v.glb"},
    {"ViewDurationZero", "view easy.cfg --glb v.glb --duration 0",
     "--duration: must be in (0, 1e6] seconds, got 0", "v.glb"},
    {"ViewDurationTooLong", "view easy.cfg --glb v.glb --duration 1e7",
     "--duration: must be in (0, 1e6] seconds, got 1e+07", "v.glb"},
    {"ViewResolutionOne", "view easy.cfg --glb v.glb --medial --resolution 1",
     "--resolution: must be in 2..2048, got 1", "v.glb"},
    {"ViewRelaxationOutOfRange", "view easy.cfg --glb v.glb --medial --relaxation 30",
     "--relaxation: must be in 0..26, got 30", "v.glb"},
    {"ViewOutputInMissingFolder", "view easy.cfg --ply v.ply --glb nodir/v.glb",
     "--glb: cannot write 'nodir/v.glb': folder 'nodir' does not exist", "v.ply"},
    // density's options.
    {"DensitySamplesZero", "density easy.cfg --samples 0 --out d.png",
     "--samples: must be in 1..2147483647, got 0", "d.png"},
    {"DensitySamplesTooMany", "density easy.cfg --samples 2147483648 --out d.png",
     "--samples: must be in 1..2147483647, got 2147483648", "d.png"},
    {"DensityBinsOne", "density easy.cfg --bins 1 --out d.png", "--bins: must be in 2..1000, got 1",
     "d.png"},
    {"DensityBinsTooMany", "density easy.cfg --bins 1001 --out d.png",
     "--bins: must be in 2..1000, got 1001", "d.png"},
    {"DensityResolutionZero", "density easy.cfg --resolution 0 --out d.png",
     "--resolution: must be in 2..2048, got 0", "d.png"},
    {"DensityResolutionTooLarge", "density easy.cfg --resolution 2049 --out d.png",
     "--resolution: must be in 2..2048, got 2049", "d.png"},
    {"DensitySeedNegative", "density easy.cfg --seed -1 --out d.png", kSeedMessage + "-1", "d.png"},
    {"DensityUnknownSampler", "density easy.cfg --samplers uniform magic --out d.png",
     "--samplers: unknown sampler 'magic' (valid: " + kSamplers + ")", "d.png"},
    {"DensityOutInMissingFolder", "density easy.cfg --out nodir/d.png",
     "--out: cannot write 'nodir/d.png': folder 'nodir' does not exist", "nodir"},
    // bench's options.
    {"BenchRunsZero", "bench easy.cfg --no-ompl --runs 0 --out-dir b",
     "--runs: must be in 1..2147483647, got 0", "b"},
    {"BenchRunsTooMany", "bench easy.cfg --no-ompl --runs 2147483648 --out-dir b",
     "--runs: must be in 1..2147483647, got 2147483648", "b"},
    {"BenchThreadsZero", "bench easy.cfg --no-ompl --threads 0 --out-dir b",
     threadsMessage("--threads", 1, "0"), "b"},
    {"BenchThreadsABillion", "bench easy.cfg --no-ompl --threads 1000000000 --out-dir b",
     threadsMessage("--threads", 1, "1000000000"), "b"},
    {"BenchThreadsListWithZero", "bench easy.cfg --no-ompl --threads 1 2 0 --out-dir b",
     threadsMessage("--threads", 1, "0"), "b"},
    {"BenchSeedNegative", "bench easy.cfg --no-ompl --seed -5 --out-dir b", kSeedMessage + "-5",
     "b"},
    {"BenchSeedTwoToThe64", "bench easy.cfg --no-ompl --seed 18446744073709551616 --out-dir b",
     kSeedMessage + "18446744073709551616", "b"},
    {"BenchRotationWeightNegative", "bench easy.cfg --no-ompl --rotation-weight -1 --out-dir b",
     "--rotation-weight: must be a finite number >= 0, got -1", "b"},
    {"BenchSimplifyNegative", "bench easy.cfg --no-ompl --simplify -1 --out-dir b",
     "--simplify: must be in 0..100, got -1", "b"},
    {"BenchTimeLimitNegative", "bench easy.cfg --no-ompl --time-limit -1 --out-dir b",
     "--time-limit: must be a positive number of seconds, got -1", "b"},
    {"BenchTimeLimitZero", "bench easy.cfg --no-ompl --time-limit 0 --out-dir b",
     "--time-limit: must be a positive number of seconds, got 0", "b"},
    {"BenchTimeLimitNaN", "bench easy.cfg --no-ompl --time-limit nan --out-dir b",
     "--time-limit: must be a positive number of seconds, got nan", "b"},
    {"BenchOutDirUnderAFile", "bench easy.cfg --no-ompl --out-dir afile/b",
     "--out-dir: cannot create folder 'afile/b': 'afile' is a file", ""},
    {"BenchUnknownSampler", "bench easy.cfg --no-ompl --ours uniform magic --out-dir b",
     "--ours: unknown sampler 'magic' (valid: " + kSamplers + ")", "b"},
    {"BenchUnknownPlanner", "bench easy.cfg --no-ompl --planners prm rrt --out-dir b",
     "--planners: unknown planner 'rrt' (valid: prm, lazyprm, prmstar, rrtconnect, portfolio)",
     "b"},
    {"BenchCfgMissing", "bench nope.cfg --no-ompl --out-dir b",
     "cannot read problem file 'nope.cfg': no such file", "b"},
    // scan's options.
    {"ScanBeamsZero", "scan easy.cfg --beams 0 --out-dir sc", "--beams: must be in 1..4096, got 0",
     "sc"},
    {"ScanHorizontalTooMany", "scan easy.cfg --horizontal 1048577 --out-dir sc",
     "--horizontal: must be in 1..1048576, got 1048577", "sc"},
    {"ScanTooManyRays", "scan easy.cfg --beams 4096 --horizontal 1048576 --out-dir sc",
     "--beams x --horizontal: must be at most 67108864 rays a scan, got 4096 x 1048576 = "
     "4294967296",
     "sc"},
    {"ScanFovUpBelowFovDown", "scan easy.cfg --fov-up 10 --fov-down 20 --out-dir sc",
     "--fov-up: must be at least --fov-down (20), got 10", "sc"},
    {"ScanFovDownOutOfRange", "scan easy.cfg --fov-down -91 --out-dir sc",
     "--fov-down: must be in [-90, 90], got -91", "sc"},
    {"ScanRateZero", "scan easy.cfg --rate 0 --out-dir sc", "--rate: must be in (0, 10000], got 0",
     "sc"},
    {"ScanRangeZero", "scan easy.cfg --range 0 --out-dir sc",
     "--range: must be a finite number > 0, got 0", "sc"},
    {"ScanNoiseNegative", "scan easy.cfg --noise -0.5 --out-dir sc",
     "--noise: must be a finite number >= 0, got -0.5", "sc"},
    {"ScanSpeedZero", "scan easy.cfg --speed 0 --out-dir sc",
     "--speed: must be a finite number > 0, got 0", "sc"},
    {"ScanSeedNegative", "scan easy.cfg --seed -1 --out-dir sc", kSeedMessage + "-1", "sc"},
    {"ScanThreadsZero", "scan easy.cfg --threads 0 --out-dir sc",
     threadsMessage("--threads", 1, "0"), "sc"},
    {"ScanMountFourNumbers", "scan easy.cfg --mount 1 2 3 4 --out-dir sc",
     "--mount: expected 3 numbers (X Y Z) or 7 (X Y Z QX QY QZ QW), got 4", "sc"},
    {"ScanMountNotUnit", "scan easy.cfg --mount 1 2 3 0 0 0 2 --out-dir sc",
     "--mount: quaternion (qx qy qz qw) must have unit length, got norm 2", "sc"},
    {"ScanUnknownFormat", "scan easy.cfg --format pcd --out-dir sc",
     "unknown --format 'pcd' (valid: ply, bin)", "sc"},
    {"ScanMaxOutputZero", "scan easy.cfg --max-output-mb 0 --out-dir sc",
     "--max-output-mb: must be a positive number, got 0", "sc"},
    {"ScanOutputOverTheLimit",
     "scan easy.cfg --trajectory traj.txt --max-output-mb 0.5 --out-dir sc",
     "scan output needs up to 776.0 KiB (2 scans of up to 32768 points at 12 B per point), more "
     "than the output limit of 512.0 KiB (--max-output-mb)",
     "sc"},
    {"ScanTrajectoryWithSpeed", "scan easy.cfg --trajectory traj.txt --speed 3 --out-dir sc",
     "--trajectory excludes --speed (see voxprm --help)", "sc"},
    {"ScanTrajectoryMissing", "scan easy.cfg --trajectory nope.txt --out-dir sc",
     "cannot read trajectory file 'nope.txt': no such file", "sc"},
    {"ScanTrajectoryShortLine", "scan easy.cfg --trajectory short_traj.txt --out-dir sc",
     "short_traj.txt:2: expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got 7: '0.1 270 160 "
     "-210 0 0 1'",
     "sc"},
    {"ScanTrajectoryNegativeTime", "scan easy.cfg --trajectory negative_traj.txt --out-dir sc",
     "--trajectory: 'negative_traj.txt' pose 1 has timestamp -1; scan file names need timestamps "
     "in [0, 1e12) s",
     "sc"},
    {"ScanOutDirHoldsScans", "scan easy.cfg --out-dir oldscans",
     "--out-dir: folder 'oldscans' already holds 1 scan file (first: "
     "'scan_000000_0.000000.ply'); give a new or empty folder: a scan folder is read whole",
     "oldscans/trajectory.txt"},
    {"ScanOutDirUnderAFile", "scan easy.cfg --out-dir afile/sc",
     "--out-dir: cannot create folder 'afile/sc': 'afile' is a file", ""},
    {"ScanCfgMissing", "scan nope.cfg --out-dir sc",
     "cannot read problem file 'nope.cfg': no such file", "sc"},
    {"ScanStartInContact", "scan startcontact.cfg --out-dir sc",
     "startcontact.cfg: start pose (x, y, z = 270, 160, -315) is in contact with the world mesh "
     "'Easy_env.dae'",
     "sc"},
    // Usage.
    {"UnknownOption", "plan easy.cfg --colour red --out p.path",
     "The following arguments were not expected: red --colour (see voxprm --help)", "p.path"},
};

class BadInputTest : public ::testing::TestWithParam<BadInput> {
 protected:
  void SetUp() override { writeFixtures(); }
};

TEST_P(BadInputTest, OneLineExitTwoNoOutput) {
  const BadInput& c = GetParam();
  const testing::CliRun r = testing::runVoxprm(c.args);
  EXPECT_EQ(r.status, 2) << c.args;
  EXPECT_EQ(r.err, "voxprm: error: " + c.message + "\n") << c.args;
  EXPECT_EQ(r.out, "") << c.args;
  if (!c.output.empty()) {
    EXPECT_FALSE(fs::exists(testing::scratchDir() / c.output)) << c.output;
  }
  // No temporary file of an interrupted atomic write is left behind either.
  for (const auto& e : fs::recursive_directory_iterator(testing::scratchDir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputTest, ::testing::ValuesIn(kCatalogue),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(BadInput, UnreadableCfgAndMesh) {
  writeFixtures();
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not stop reads";
  const fs::path d = testing::scratchDir();
  write(d / "locked.cfg", kEasyCfg);
  fs::permissions(d / "locked.cfg", fs::perms::none);
  testing::CliRun r = testing::runVoxprm("plan locked.cfg --out p.path");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "voxprm: error: cannot read problem file 'locked.cfg': Permission denied\n");
  fs::copy_file(d / "Easy_env.dae", d / "locked.dae");
  fs::permissions(d / "locked.dae", fs::perms::none);
  writeCfg("lockedmesh.cfg", "world = Easy_env.dae", "world = locked.dae");
  r = testing::runVoxprm("plan lockedmesh.cfg --out p.path");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "voxprm: error: cannot read mesh file 'locked.dae': Unable to open file "
            "\"locked.dae\".\n");
  EXPECT_FALSE(fs::exists(d / "p.path"));
}

TEST(BadInput, UnknownOmplSamplerListsTheValidOnes) {
  writeFixtures();
  const testing::CliRun r = testing::runVoxprm("bench easy.cfg --ompl uniform magic --out-dir b");
  EXPECT_EQ(r.status, 2);
  if (r.err.find("built without OMPL") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.err,
            "voxprm: error: --ompl: unknown OMPL sampler 'magic' (valid: uniform, gaussian, "
            "obstacle, bridge, maxclear, voxel)\n");
  EXPECT_FALSE(fs::exists(testing::scratchDir() / "b"));
}

// An unknown --ompl-planners name: one line listing every valid one (and 'all'), exit 2, no
// output folder.
TEST(BadInput, UnknownOmplPlannerListsTheValidOnes) {
  writeFixtures();
  const testing::CliRun r =
      testing::runVoxprm("bench easy.cfg --ompl-planners rrtconnect magic --out-dir b");
  EXPECT_EQ(r.status, 2);
  if (r.err.find("built without OMPL") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.err,
            "voxprm: error: --ompl-planners: unknown OMPL planner 'magic' (valid: rrt, "
            "rrtconnect, lazyrrt, trrt, bitrrt, rlrt, birlrt, est, biest, projest, sbl, kpiece, "
            "bkpiece, lbkpiece, stride, pdst, prm, lazyprm, rrtstar, rrtsharp, rrtxstatic, "
            "prmstar, lazyprmstar, fmt, bfmt, bitstar, abitstar, aitstar, sst, all)\n");
  EXPECT_FALSE(fs::exists(testing::scratchDir() / "b"));
}

// Not an error: as OMPL.app, a start or goal outside the cfg volume grows the position bounds.
TEST(BadInput, StartOutsideTheVolumeGrowsTheBounds) {
  writeFixtures();
  writeCfg("outside.cfg", "start.x = 270.0", "start.x = 470.0");
  const testing::CliRun r =
      testing::runVoxprm("plan outside.cfg --sampler uniform --time-limit 1 --json");
  EXPECT_TRUE(r.status == 0 || r.status == 1) << r.status << " " << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace voxprm
