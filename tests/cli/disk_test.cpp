// Disk and memory failures, end to end (docs/errors.md, "Disk and memory"): the real voxprm
// binary under a file-size limit (RLIMIT_FSIZE with SIGXFSZ ignored, so a write fails with
// EFBIG), writing into a read-only folder (as user nobody: root ignores permission bits), two
// processes writing one file at once, and under an address-space or data-segment limit
// (RLIMIT_AS, RLIMIT_DATA). Each failure is one line "voxprm: error: <message>", exit status 2,
// nothing on stdout, and no output or temporary file left.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"

#if defined(__SANITIZE_ADDRESS__)
#define VOXPRM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VOXPRM_TEST_ASAN 1
#endif
#endif

namespace voxprm {
namespace {

namespace fs = std::filesystem;
using testing::ChildSetup;
using testing::CliRun;
using testing::runVoxprmWith;

const fs::path kData = VOXPRM_DATA_DIR "/omplapp";
constexpr uid_t kNobody = 65534;

// ASan reserves terabytes of address space for its shadow memory: no address-space limit
// leaves it room to start (scripts/sanitize.sh runs this suite under ASan).
#ifdef VOXPRM_TEST_ASAN
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> words(const std::string& args) {
  std::istringstream in(args);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// A folder of its own for each test, holding Easy (data/omplapp's Easy.cfg and meshes, so
/// that messages name relative files); the folder is readable and writable by everyone (the
/// read-only tests run voxprm as nobody), its parents readable.
fs::path fixtureDir(const std::string& name) {
  const fs::path root = testing::scratchDir();
  fs::permissions(root, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
  const fs::path d = root / "disk" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  fs::permissions(root / "disk", fs::perms::owner_all | fs::perms::group_read |
                                     fs::perms::group_exec | fs::perms::others_read |
                                     fs::perms::others_exec);
  fs::permissions(d, fs::perms::all);
  for (const char* f : {"Easy_robot.dae", "Easy_env.dae", "Easy.cfg"})
    fs::copy_file(kData / f, d / f);
  return d;
}

/// The temporary files (writeFileAtomic's "<file>.tmp.<pid>.<n>") anywhere under `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      out.push_back(e.path().string());
  return out;
}

/// One line on stderr, exit 2, nothing on stdout, `output` absent, no temporary file.
void expectRefused(const CliRun& r, const std::string& message, const fs::path& dir,
                   const std::string& output, const std::string& what) {
  EXPECT_EQ(r.status, 2) << what << "\n" << r.err;
  EXPECT_EQ(r.err, "voxprm: error: " + message + "\n") << what;
  EXPECT_EQ(r.out, "") << what;
  if (!output.empty()) {
    EXPECT_FALSE(fs::exists(dir / output)) << what << ": " << output;
  }
  EXPECT_EQ(temporaries(dir), std::vector<std::string>{}) << what;
}

// ---- A file-size limit: every write fails with EFBIG ----------------------------------------

struct FullDiskCase {
  const char* name;
  std::string args;     // run in the case's folder
  std::string message;  // after "voxprm: error: "
  std::string output;   // must not exist afterwards ("" for none)
};

// 100 bytes: every output is larger, so the first write is cut short and the next one fails;
// the partial temporary file must go.
constexpr rlim_t kFileSizeLimit = 100;

const std::vector<FullDiskCase> kFullDisk = {
    {"PlanOut", "plan Easy.cfg -q --threads 1 --out p.path",
     "--out: cannot write 'p.path': File too large", "p.path"},
    {"PlanSlices", "plan Easy.cfg -q --threads 1 --slices s",
     "--slices: cannot write 's/Easy_roadmap_x.png': File too large", "s"},
    {"ViewGlb", "view Easy.cfg -q --glb v.glb", "--glb: cannot write 'v.glb': File too large",
     "v.glb"},
    {"ViewPly", "view Easy.cfg -q --ply v.ply", "--ply: cannot write 'v.ply': File too large",
     "v.ply"},
    {"VoxelizeSlices", "voxelize Easy.cfg -q --resolution 16 --out-dir vox",
     "--out-dir: cannot write 'vox/Easy_slice_x.png': File too large", "vox"},
    {"VoxelizeSliceIntoNestedFolder",
     "voxelize Easy.cfg -q --resolution 16 --slice z=-300 --out-dir a/b/vox",
     "--out-dir: cannot write 'a/b/vox/Easy_slice_z=-300.png': File too large", "a"},
    {"DensityOut", "density Easy.cfg -q --samples 50 --resolution 16 --out d.png",
     "--out: cannot write 'd.png': File too large", "d.png"},
    {"BenchOutDir",
     "bench Easy.cfg -q --no-ompl --runs 1 --ours uniform --time-limit 1 --out-dir b",
     "--out-dir: cannot write 'b/runs.csv': File too large", "b"},
    {"RoadmapBuildOut", "roadmap build Easy.cfg -q --samples 50 --threads 1 --out m.vxr",
     "--out: cannot write 'm.vxr': File too large", "m.vxr"},
    {"ScanOutDir", "scan Easy.cfg -q --beams 4 --horizontal 16 --out-dir sc",
     "--out-dir: cannot write 'sc/scan_000000_0.000000.ply': File too large", "sc"},
};

class FullDiskTest : public ::testing::TestWithParam<FullDiskCase> {};

TEST_P(FullDiskTest, OneLineExitTwoNoFile) {
  const FullDiskCase& c = GetParam();
  const fs::path d = fixtureDir(std::string("full_") + c.name);
  const CliRun r = runVoxprmWith(words(c.args), {.file_size_limit = kFileSizeLimit}, d);
  expectRefused(r, c.message, d, c.output, c.args);
}

INSTANTIATE_TEST_SUITE_P(Disk, FullDiskTest, ::testing::ValuesIn(kFullDisk),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Disk, HtmlViewerUnderAFileSizeLimit) {
  const fs::path d = fixtureDir("full_html");
  const CliRun r = runVoxprmWith(words("view Easy.cfg -q --html v.html"),
                                 {.file_size_limit = kFileSizeLimit}, d);
  if (r.err.find("without the web viewer") != std::string::npos)
    GTEST_SKIP() << "voxprm was built without the web viewer";
  expectRefused(r, "--html: cannot write 'v.html': File too large", d, "v.html", "view --html");
}

TEST(Disk, QueryOutUnderAFileSizeLimitLeavesTheRoadmapAsItWas) {
  const fs::path d = fixtureDir("full_query");
  const CliRun build = runVoxprmWith(
      words("roadmap build Easy.cfg -q --samples 200 --threads 1 --out m.vxr"), {}, d);
  ASSERT_EQ(build.status, 0) << build.err;
  const std::string before = slurp(d / "m.vxr");
  // Easy's start and goal (data/omplapp/Easy.cfg).
  const std::string q =
      "query m.vxr -q --start 270 160 -200 0 0 0 1 --goal 270 160 -400 0 0 0 1 "
      "--grow --threads 1 --time-limit " +
      testing::scaledSeconds(10) + " --out q.path";
  const CliRun r = runVoxprmWith(words(q), {.file_size_limit = kFileSizeLimit}, d);
  expectRefused(r, "--out: cannot write 'q.path': File too large", d, "q.path", q);
  EXPECT_EQ(slurp(d / "m.vxr"), before);
}

TEST(Disk, QueryGrowUnderAFileSizeLimitLeavesTheRoadmapAsItWas) {
  // A tiny roadmap that cannot answer Easy's query: --grow grows it, and saving it fails.
  const fs::path d = fixtureDir("full_grow");
  const CliRun build = runVoxprmWith(
      words("roadmap build Easy.cfg -q --samples 32 --resolution 48 --seed 9 --out tiny.vxr"), {},
      d);
  ASSERT_EQ(build.status, 0) << build.err;
  const std::string before = slurp(d / "tiny.vxr");
  const std::string q =
      "query tiny.vxr -q --start 270 160 -200 0 0 0 1 --goal 270 160 -400 0 0 "
      "0 1 --threads 1 --time-limit " +
      testing::scaledSeconds(10);
  const CliRun no = runVoxprmWith(words(q), {}, d);
  if (no.status == 0) GTEST_SKIP() << "32 samples happened to connect Easy";
  const CliRun r = runVoxprmWith(words(q + " --grow"), {.file_size_limit = kFileSizeLimit}, d);
  expectRefused(r, "--grow: cannot write 'tiny.vxr': File too large", d, "", q + " --grow");
  EXPECT_EQ(slurp(d / "tiny.vxr"), before);
}

TEST(Disk, NpyAfterWrittenSlicesKeepsTheSlicesWhole) {
  // A limit that the slices fit under and the occupancy grid (32 x 25 x 31 bytes and its
  // header) does not: the files written before the failing one stay, each whole.
  const fs::path d = fixtureDir("full_npy");
  const std::string args = "voxelize Easy.cfg -q --resolution 32 --npy --out-dir ";
  const CliRun ok = runVoxprmWith(words(args + "ref"), {}, d);
  ASSERT_EQ(ok.status, 0) << ok.err;
  std::uintmax_t largest_slice = 0;
  for (const char* a : {"x", "y", "z"})
    largest_slice = std::max(largest_slice,
                             fs::file_size(d / "ref" / (std::string("Easy_slice_") + a + ".png")));
  const rlim_t limit = largest_slice + 1;
  ASSERT_GT(fs::file_size(d / "ref" / "Easy_occupancy.npy"), limit);
  const CliRun r = runVoxprmWith(words(args + "vox"), {.file_size_limit = limit}, d);
  expectRefused(r, "--out-dir: cannot write 'vox/Easy_occupancy.npy': File too large", d,
                "vox/Easy_occupancy.npy", args);
  for (const char* a : {"x", "y", "z"}) {
    const std::string png = std::string("Easy_slice_") + a + ".png";
    EXPECT_EQ(slurp(d / "vox" / png), slurp(d / "ref" / png)) << png;
  }
}

// ---- A read-only folder -------------------------------------------------------------------------

struct ReadOnlyCase {
  const char* name;
  std::string args;
  std::string message;
  std::string output;
};

const std::vector<ReadOnlyCase> kReadOnly = {
    {"PlanOut", "plan Easy.cfg -q --out ro/p.path",
     "--out: cannot write 'ro/p.path': Permission denied", "ro/p.path"},
    {"PlanSlices", "plan Easy.cfg -q --out p.path --slices ro/s",
     "--slices: cannot create folder 'ro/s': Permission denied", "p.path"},
    {"ViewGlb", "view Easy.cfg -q --ply v.ply --glb ro/v.glb",
     "--glb: cannot write 'ro/v.glb': Permission denied", "v.ply"},
    {"VoxelizeOutDirInside", "voxelize Easy.cfg -q --resolution 16 --out-dir ro/vox",
     "--out-dir: cannot create folder 'ro/vox': Permission denied", "ro/vox"},
    {"VoxelizeOutDirItself", "voxelize Easy.cfg -q --resolution 16 --out-dir ro",
     "--out-dir: cannot write in folder 'ro': Permission denied", "ro/Easy_slice_x.png"},
    {"DensityOut", "density Easy.cfg -q --out ro/d.png",
     "--out: cannot write 'ro/d.png': Permission denied", "ro/d.png"},
    {"BenchOutDir", "bench Easy.cfg -q --no-ompl --out-dir ro/b",
     "--out-dir: cannot create folder 'ro/b': Permission denied", "ro/b"},
    {"RoadmapBuildOut", "roadmap build Easy.cfg -q --out ro/m.vxr",
     "--out: cannot write 'ro/m.vxr': Permission denied", "ro/m.vxr"},
    {"ScanOutDir", "scan Easy.cfg -q --out-dir ro/sc",
     "--out-dir: cannot create folder 'ro/sc': Permission denied", "ro/sc"},
};

class ReadOnlyFolderTest : public ::testing::TestWithParam<ReadOnlyCase> {};

// Root writes into a mode-555 folder anyway: the child runs as nobody (65534) when the tests run
// as root, else as the user itself, whom the mode stops.
TEST_P(ReadOnlyFolderTest, RefusedBeforeAnyWork) {
  const ReadOnlyCase& c = GetParam();
  const fs::path d = fixtureDir(std::string("ro_") + c.name);
  fs::create_directories(d / "ro");
  fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                fs::perms::group_exec | fs::perms::others_read |
                                fs::perms::others_exec);
  ChildSetup setup;
  if (::geteuid() == 0) {
    setup.user = kNobody;
    setup.group = kNobody;
  }
  const CliRun r = runVoxprmWith(words(c.args), setup, d);
  if (r.status == testing::kChildSetupFailed)
    GTEST_SKIP() << "cannot run voxprm as user nobody here: " << r.err;
  expectRefused(r, c.message, d, c.output, c.args);
  EXPECT_TRUE(fs::is_empty(d / "ro"));
}

INSTANTIATE_TEST_SUITE_P(Disk, ReadOnlyFolderTest, ::testing::ValuesIn(kReadOnly),
                         [](const auto& info) { return std::string(info.param.name); });

// ---- Two writers of one file --------------------------------------------------------------------

/// A .path file: lines of 7 finite numbers. False for anything else (a torn write).
bool wholePathFile(const std::string& text) {
  if (text.empty() || text.back() != '\n') return false;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    int n = 0;
    for (double v; in >> v; ++n)
      if (!std::isfinite(v)) return false;
    if (n != 7 || !in.eof()) return false;
  }
  return true;
}

/// A binary glTF file whose header, chunk lengths and JSON chunk are whole.
bool wholeGlb(const std::string& bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 28 || bytes.compare(0, 4, "glTF") != 0 || u32(4) != 2 ||
      u32(8) != bytes.size())
    return false;
  const std::uint32_t json = u32(12);
  if (u32(16) != 0x4E4F534Au || 20 + std::uint64_t{json} + 8 > bytes.size()) return false;
  const std::uint32_t bin = u32(20 + json);
  if (20 + std::uint64_t{json} + 8 + bin != bytes.size()) return false;
  return nlohmann::json::accept(bytes.substr(20, json));
}

TEST(Disk, TwoViewsWritingOneGlbLeaveOneWholeFile) {
  // view is quick, so the two writes of each round overlap and either may land last.
  const fs::path d = fixtureDir("two_views");
  fs::copy_file(kData / "Easy.path", d / "Easy.path");
  auto view = [&](int poses, const std::string& out) {
    return words("view Easy.cfg -q --path Easy.path --poses " + std::to_string(poses) + " --glb " +
                 out);
  };
  ASSERT_EQ(runVoxprmWith(view(2, "two.glb"), {}, d).status, 0);
  ASSERT_EQ(runVoxprmWith(view(200, "many.glb"), {}, d).status, 0);
  const std::string two = slurp(d / "two.glb"), many = slurp(d / "many.glb");
  ASSERT_NE(two, many);
  ASSERT_TRUE(wholeGlb(two) && wholeGlb(many));
  int saw_two = 0, saw_many = 0;
  for (int round = 0; round < 8; ++round) {
    fs::remove(d / "same.glb");
    CliRun a, b;
    std::thread ta([&] { a = runVoxprmWith(view(2, "same.glb"), {}, d); });
    std::thread tb([&] { b = runVoxprmWith(view(200, "same.glb"), {}, d); });
    ta.join();
    tb.join();
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    const std::string now = slurp(d / "same.glb");
    ASSERT_TRUE(wholeGlb(now)) << "round " << round;
    ASSERT_TRUE(now == two || now == many) << "round " << round;
    (now == two ? saw_two : saw_many)++;
    EXPECT_EQ(temporaries(d), std::vector<std::string>{}) << "round " << round;
  }
  std::cout << "last writer: --poses 2 " << saw_two << " times, --poses 200 " << saw_many
            << " times\n";
}

TEST(Disk, TwoPlansWritingOneOutLeaveOneWholeFile) {
  const fs::path d = fixtureDir("two_writers");
  auto plan = [&](int seed, const std::string& out) {
    return words("plan Easy.cfg -q --threads 1 --seed " + std::to_string(seed) + " --out " + out);
  };
  // Each seed's own path, written alone.
  for (int seed : {1, 2}) {
    const CliRun r = runVoxprmWith(plan(seed, "seed" + std::to_string(seed) + ".path"), {}, d);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string one = slurp(d / "seed1.path"), two = slurp(d / "seed2.path");
  ASSERT_NE(one, two);
  ASSERT_TRUE(wholePathFile(one) && wholePathFile(two));
  int saw_one = 0, saw_two = 0;
  for (int round = 0; round < 4; ++round) {
    fs::remove(d / "same.path");
    CliRun a, b;
    std::thread ta([&] { a = runVoxprmWith(plan(1, "same.path"), {}, d); });
    std::thread tb([&] { b = runVoxprmWith(plan(2, "same.path"), {}, d); });
    ta.join();
    tb.join();
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    const std::string now = slurp(d / "same.path");
    ASSERT_TRUE(wholePathFile(now)) << "round " << round;
    ASSERT_TRUE(now == one || now == two) << "round " << round;
    (now == one ? saw_one : saw_two)++;
    EXPECT_EQ(temporaries(d), std::vector<std::string>{}) << "round " << round;
  }
  std::cout << "last writer: seed 1 " << saw_one << " times, seed 2 " << saw_two << " times\n";
}

// ---- Memory: an address-space or data-segment limit -----------------------------------------

// `ulimit -v 1000000` (KiB).
constexpr rlim_t kAddressSpaceLimit = 1000000ULL * 1024;

TEST(Memory, VoxelizeBeyondTheAddressSpaceLimitIsRefusedBeforeAllocating) {
  if (kAsan) GTEST_SKIP() << "ASan's shadow memory does not fit under an address-space limit";
  const fs::path d = fixtureDir("as_voxelize");
  // 3.54 GiB: under the default --max-memory-mb of 8 GiB, over the address-space limit.
  const CliRun r = runVoxprmWith(words("voxelize Easy.cfg -q --resolution 1000 --out-dir vox"),
                                 {.address_space_limit = kAddressSpaceLimit}, d);
  expectRefused(r,
                "voxel map needs 3.54 GiB (1000 x 780 x 975 voxels at 5 B per voxel), more than "
                "the address space left under the limit of 976.6 MiB (ulimit -v)",
                d, "vox", "voxelize");
}

TEST(Memory, PlanBeyondTheAddressSpaceLimitIsRefusedBeforeAllocating) {
  if (kAsan) GTEST_SKIP() << "ASan's shadow memory does not fit under an address-space limit";
  const fs::path d = fixtureDir("as_plan");
  const CliRun r = runVoxprmWith(words("plan Easy.cfg -q --resolution 1000 --out p.path"),
                                 {.address_space_limit = kAddressSpaceLimit}, d);
  expectRefused(r,
                "voxel map needs 6.37 GiB (1000 x 780 x 975 voxels at 9 B per voxel), more than "
                "the address space left under the limit of 976.6 MiB (ulimit -v)",
                d, "p.path", "plan");
}

TEST(Memory, VoxelizeBeyondTheDataSegmentLimitIsRefusedBeforeAllocating) {
  if (kAsan) GTEST_SKIP() << "ASan's shadow memory does not fit under a data-segment limit";
  const fs::path d = fixtureDir("data_voxelize");
  const CliRun r = runVoxprmWith(words("voxelize Easy.cfg -q --resolution 1000 --out-dir vox"),
                                 {.data_limit = 1ULL << 30}, d);
  expectRefused(r,
                "voxel map needs 3.54 GiB (1000 x 780 x 975 voxels at 5 B per voxel), more than "
                "the data segment left under the limit of 1.00 GiB (ulimit -d)",
                d, "vox", "voxelize");
}

TEST(Memory, AMapThatFitsIsBuiltUnderTheAddressSpaceLimit) {
  if (kAsan) GTEST_SKIP() << "ASan's shadow memory does not fit under an address-space limit";
  const fs::path d = fixtureDir("as_fits");
  const CliRun r = runVoxprmWith(words("voxelize Easy.cfg -q --resolution 64 --out-dir vox"),
                                 {.address_space_limit = kAddressSpaceLimit}, d);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "vox" / "Easy_slice_z.png"));
}

}  // namespace
}  // namespace voxprm
