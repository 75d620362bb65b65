// Determinism across processes and thread counts (src/voxprm/planning/prm.cpp, "Determinism"):
// the same problem, seed and config give byte-identical path files, byte-identical scenes
// (the PLY holds every roadmap vertex and edge) and identical counters in the --json report,
// in separate processes, and - for a solved run - whatever the thread count.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace voxprm {
namespace {

namespace fs = std::filesystem;
const fs::path kEasy = VOXPRM_DATA_DIR "/omplapp/Easy.cfg";

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct PlanOutput {
  std::string path;   // the .path file's bytes
  std::string scene;  // the .ply file's bytes (world, path, roadmap vertices and edges)
  nlohmann::json report;
};

// The report without what legitimately differs between runs: times (keys ending in _s), the
// thread count, file names.
nlohmann::json counters(nlohmann::json j) {
  for (auto it = j.begin(); it != j.end();) {
    const std::string& k = it.key();
    const bool time = k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0;
    it = time || k == "threads" || k == "out" ? j.erase(it) : std::next(it);
  }
  return j;
}

PlanOutput plan(const std::string& planner, const std::string& sampler, int seed, int threads,
                const std::string& tag) {
  const fs::path dir = testing::scratchDir();
  const fs::path out = dir / (tag + ".path"), ply = dir / (tag + ".ply");
  const testing::CliRun r = testing::runVoxprm(
      "plan " + testing::quoted(kEasy) + " --planner " + planner + " --sampler " + sampler +
      " --seed " + std::to_string(seed) + " --threads " + std::to_string(threads) +
      " --time-limit 120 --json --out " + testing::quoted(out) + " --ply " + testing::quoted(ply));
  EXPECT_EQ(r.status, 0) << tag << ": " << r.err;  // solved: the property is about solved runs
  PlanOutput run;
  run.path = bytesOf(out);
  run.scene = bytesOf(ply);
  run.report = r.status == 0 ? counters(nlohmann::json::parse(r.out)) : nlohmann::json();
  EXPECT_FALSE(run.path.empty()) << tag;
  return run;
}

struct Config {
  const char* planner;
  const char* sampler;
  int seed;
};

void PrintTo(const Config& c, std::ostream* os) { *os << c.planner << "_" << c.sampler; }

class DeterminismTest : public ::testing::TestWithParam<Config> {};

TEST_P(DeterminismTest, SameSeedSameResultAcrossProcessesAndThreadCounts) {
  const Config& c = GetParam();
  const std::string tag = std::string(c.planner) + "_" + c.sampler;
  // Three processes with 2 threads, one with 1 thread.
  const PlanOutput first = plan(c.planner, c.sampler, c.seed, 2, tag + "_t2_a");
  ASSERT_FALSE(first.report.is_null());
  EXPECT_EQ(first.report["solved"], true);
  for (const char* again : {"_t2_b", "_t2_c"}) {
    const PlanOutput r = plan(c.planner, c.sampler, c.seed, 2, tag + again);
    EXPECT_EQ(r.path, first.path) << again;
    EXPECT_EQ(r.scene, first.scene) << again;
    EXPECT_EQ(r.report, first.report) << again;
  }
  const PlanOutput one = plan(c.planner, c.sampler, c.seed, 1, tag + "_t1");
  EXPECT_EQ(one.path, first.path);
  EXPECT_EQ(one.scene, first.scene);
  EXPECT_EQ(one.report, first.report);
  // The roadmap is not trivial, so the comparison means something.
  EXPECT_GT(first.report["roadmap_vertices"].get<int>(), 10);
  EXPECT_GT(first.report["roadmap_edges"].get<int>(), 10);
}

INSTANTIATE_TEST_SUITE_P(Easy, DeterminismTest,
                         ::testing::Values(Config{"prm", "uniform", 7}, Config{"prm", "voxel", 7},
                                           // the late bridge share from the second batch on
                                           Config{"prm", "voxel:late_after=1", 7},
                                           Config{"lazyprm", "uniform", 7}),
                         [](const auto& info) {
                           std::string name =
                               std::string(info.param.planner) + "_" + info.param.sampler;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

// The seed matters: another seed gives another roadmap (else the tests above prove nothing).
TEST(Determinism, AnotherSeedAnotherRoadmap) {
  const PlanOutput a = plan("lazyprm", "uniform", 7, 2, "seed_7");
  const PlanOutput b = plan("lazyprm", "uniform", 8, 2, "seed_8");
  EXPECT_NE(a.scene, b.scene);
}

}  // namespace
}  // namespace voxprm
