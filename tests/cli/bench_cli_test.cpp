// `voxprm bench`: one run writes runs.csv (one RFC 4180 row per run, a sampler's settings
// quoted), summary.md (a row per configuration) and the PNG plot; two runs with the same seeds
// build the same roadmaps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// An RFC 4180 reader (quoted fields, doubled quotes), independent of the writer.
std::vector<std::vector<std::string>> readCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1, std::vector<std::string>(1));
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        rows.back().back().push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        rows.back().back().push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().emplace_back();
    } else if (c == '\n') {
      rows.emplace_back(1);
    } else {
      rows.back().back().push_back(c);
    }
  }
  if (rows.back().size() == 1 && rows.back()[0].empty()) rows.pop_back();
  return rows;
}

// The rows as maps from the header's names.
std::vector<std::map<std::string, std::string>> runsOf(const std::filesystem::path& dir) {
  const auto rows = readCsv(slurp(dir / "runs.csv"));
  std::vector<std::map<std::string, std::string>> out;
  if (rows.empty()) return out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), rows[0].size()) << "row " << r;
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c)
      m[rows[0][c]] = rows[r][c];
    out.push_back(m);
  }
  return out;
}

TEST(BenchCli, WritesOneCsvRowPerRunASummaryAndAPlot) {
  const std::string mixture = "voxel:uniform=0.5,gaussian=0.25";
  const auto dir = testing::scratchDir() / "bench-a";
  const testing::CliRun r = testing::runVoxprm(
      "bench " + testing::quoted(kData / "Easy.cfg") +
      " --no-ompl --runs 2 --seed 5 --time-limit " + testing::scaledSeconds(20) +
      " --ours uniform '" + mixture + "' --out-dir " + testing::quoted(dir) + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto runs = runsOf(dir);
  ASSERT_EQ(runs.size(), 4u);
  std::map<std::string, std::vector<std::string>> seeds;
  for (const auto& row : runs) {
    EXPECT_EQ(row.at("problem"), "Easy");
    EXPECT_EQ(row.at("planner"), "voxprm-prm");
    EXPECT_EQ(row.at("solved"), "1") << row.at("sampler");
    EXPECT_EQ(row.at("fine_recheck_ok"), "1") << row.at("sampler");
    EXPECT_GT(std::stoul(row.at("roadmap_vertices")), 1u);
    EXPECT_GT(std::stoul(row.at("motion_checks")), 0u);
    EXPECT_EQ(row.at("collision_checks"), row.at("state_checks"));  // the old name, one release
    seeds[row.at("sampler")].push_back(row.at("seed"));
  }
  // Both configurations, seeds 5 and 6 each; the mixture's commas stayed inside its field.
  const std::vector<std::string> five_six{"5", "6"};
  EXPECT_EQ(seeds["uniform"], five_six);
  EXPECT_EQ(seeds[mixture], five_six);

  const std::string md = slurp(dir / "summary.md");
  EXPECT_NE(md.find("| Easy | voxprm-prm | uniform | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Easy | voxprm-prm | " + mixture + " | 2/2 |"), std::string::npos) << md;
  EXPECT_EQ(slurp(dir / "time_to_solve.png").substr(0, 8), "\x89PNG\r\n\x1a\n");

  // Same seeds, same roadmaps and checks: only the clock differs between two benches.
  const auto dir2 = testing::scratchDir() / "bench-b";
  ASSERT_EQ(testing::runVoxprm("bench " + testing::quoted(kData / "Easy.cfg") +
                               " --no-ompl --runs 2 --seed 5 --time-limit " +
                               testing::scaledSeconds(20) + " --ours uniform '" + mixture +
                               "' --out-dir " + testing::quoted(dir2) + " -q")
                .status,
            0);
  const auto again = runsOf(dir2);
  ASSERT_EQ(again.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (const char* key :
         {"sampler", "seed", "state_checks", "fcl_calls", "motion_checks", "roadmap_vertices",
          "roadmap_edges", "samples", "path_length", "path_states"})
      EXPECT_EQ(again[i].at(key), runs[i].at(key)) << key << " in row " << i;
}

TEST(BenchCli, JsonSummarizesEachConfiguration) {
  const auto dir = testing::scratchDir() / "bench-json";
  const testing::CliRun r =
      testing::runVoxprm("bench " + testing::quoted(kData / "Easy.cfg") +
                         " --no-ompl --runs 2 --seed 5 --time-limit " + testing::scaledSeconds(20) +
                         " --ours voxel --out-dir " + testing::quoted(dir) + " --json -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 2);
  ASSERT_EQ(j["summary"].size(), 1u);
  const auto& s = j["summary"][0];
  EXPECT_EQ(s["problem"], "Easy");
  EXPECT_EQ(s["planner"], "voxprm-prm");
  EXPECT_EQ(s["sampler"], "voxel");
  EXPECT_EQ(s["runs"], 2);
  EXPECT_EQ(s["solved"], 2);
  EXPECT_EQ(s["fine_recheck_failures"], 0);
  // The medians of the rows runs.csv holds.
  const auto runs = runsOf(dir);
  ASSERT_EQ(runs.size(), 2u);
  const double checks =
      (std::stod(runs[0].at("state_checks")) + std::stod(runs[1].at("state_checks"))) / 2;
  EXPECT_DOUBLE_EQ(s["state_checks_median"].get<double>(), checks);
  EXPECT_LE(s["time_q1_s"].get<double>(), s["time_median_s"].get<double>());
}

}  // namespace
}  // namespace voxprm
