// `voxprm bench`: one run writes runs.csv (one RFC 4180 row per run, a sampler's settings
// quoted), summary.md (a row per configuration) and the PNG plot; two runs with the same seeds
// build the same roadmaps. With --ompl-planners, OMPL's planners get rows of their own, their
// simplified paths' 10x re-check flags agree with `voxprm validate`, and the summary names
// OMPL's best configuration.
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
  EXPECT_NE(md.find("| Easy | voxprm-prm | uniform | 2 | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Easy | voxprm-prm | " + mixture + " | 2 | 2/2 |"), std::string::npos) << md;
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

bool ompl(const testing::CliRun& r) {
  return r.err.find("built without OMPL") == std::string::npos;
}

// `voxprm validate <cfg> <path> --resolution-scale 0.1`: whether the path passes the 10x finer
// re-check, by a process of its own.
bool validAtTenfold(const std::filesystem::path& cfg, const std::filesystem::path& path) {
  const testing::CliRun v =
      testing::runVoxprm("validate " + testing::quoted(cfg) + " " + testing::quoted(path) +
                         " --resolution-scale 0.1 --json -q");
  EXPECT_TRUE(v.status == 0 || v.status == 1) << v.err;
  const auto j = nlohmann::json::parse(v.out);
  EXPECT_EQ(j["valid"].get<bool>(), v.status == 0);
  return j["valid"].get<bool>();
}

// Rows of their own for OMPL's planners (OMPL's defaults, one thread) beside voxprm's rows at
// two thread counts; the simplification's columns; every saved path re-validated by
// `voxprm validate` at 10x, its verdict the CSV's flag; the summary's best OMPL configuration.
TEST(BenchCli, OmplPlannersRowsSimplifiedPathsAndTheirBest) {
  const auto dir = testing::scratchDir() / "bench-planners";
  const auto cfg = kData / "Easy.cfg";
  const testing::CliRun r = testing::runVoxprm(
      "bench " + testing::quoted(cfg) + " --runs 2 --seed 3 --time-limit " +
      testing::scaledSeconds(20) +
      " --threads 1 2 --ours voxel --ompl-planners rrtconnect kpiece --save-paths --out-dir " +
      testing::quoted(dir) + " --json -q");
  if (!ompl(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const auto runs = runsOf(dir);
  ASSERT_EQ(runs.size(), 8u);  // 2 runs x (rrtconnect, kpiece, voxprm t1, voxprm t2)
  std::map<std::string, int> rows;
  int ompl_checked = 0;
  for (const auto& row : runs) {
    const std::string name = row.at("planner") + " " + row.at("sampler") + " t" + row.at("threads");
    ++rows[name];
    const bool ours = row.at("planner") == "voxprm-prm";
    if (row.at("solved") != "1") {
      EXPECT_EQ(row.at("fine_recheck_ok"), "") << name;
      EXPECT_EQ(row.at("path_file"), "") << name;
      continue;
    }
    EXPECT_FALSE(row.at("path_turning_rad").empty()) << name;
    EXPECT_GE(std::stod(row.at("path_turning_rad")), 0.0) << name;
    // The saved path, re-checked by validate, has the CSV's verdict.
    ASSERT_FALSE(row.at("path_file").empty()) << name;
    EXPECT_EQ(validAtTenfold(cfg, dir / row.at("path_file")), row.at("fine_recheck_ok") == "1")
        << name << " " << row.at("path_file");
    if (ours) {
      EXPECT_EQ(row.at("fine_recheck_ok"), "1");  // voxprm re-validates before it returns
      EXPECT_EQ(row.at("simplify_s"), "");
      EXPECT_EQ(row.at("raw_path_file"), "");
      continue;
    }
    ++ompl_checked;
    EXPECT_GE(std::stod(row.at("simplify_s")), 0.0) << name;
    EXPECT_FALSE(row.at("simplify_state_checks").empty()) << name;
    EXPECT_GT(std::stod(row.at("raw_path_length")), 0.0) << name;
    EXPECT_GE(std::stoul(row.at("raw_path_states")), 2u) << name;
    ASSERT_FALSE(row.at("raw_path_file").empty()) << name;
    EXPECT_EQ(validAtTenfold(cfg, dir / row.at("raw_path_file")),
              row.at("raw_fine_recheck_ok") == "1")
        << name << " " << row.at("raw_path_file");
  }
  EXPECT_EQ(rows["ompl-rrtconnect default t1"], 2);
  EXPECT_EQ(rows["ompl-kpiece default t1"], 2);
  EXPECT_EQ(rows["voxprm-prm voxel t1"], 2);
  EXPECT_EQ(rows["voxprm-prm voxel t2"], 2);
  EXPECT_EQ(rows.size(), 4u);  // no ompl-prm rows: --ompl's defaults stay off
  ASSERT_GT(ompl_checked, 0) << "no OMPL run solved Easy in 20 s";

  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["summary"].size(), 4u);
  for (const auto& s : j["summary"]) {
    if (s["planner"] == "voxprm-prm") {
      EXPECT_TRUE(s["raw_fine_recheck_failures"].is_null());
    } else {
      EXPECT_EQ(s["threads"], 1);
      EXPECT_EQ(s["sampler"], "default");
      if (s["solved"].get<int>() > 0) {
        EXPECT_FALSE(s["simplify_s_median"].is_null());
      }
    }
  }
  ASSERT_EQ(j["against_ompl_best"].size(), 1u);
  const auto& a = j["against_ompl_best"][0];
  EXPECT_EQ(a["problem"], "Easy");
  const std::string best = a["ompl_best"]["planner"];
  EXPECT_TRUE(best == "ompl-rrtconnect" || best == "ompl-kpiece") << best;
  ASSERT_EQ(a["voxprm"].size(), 2u);
  const std::string md = slurp(dir / "summary.md");
  EXPECT_NE(md.find("| Easy | ompl-rrtconnect | default | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Easy | ompl-kpiece | default | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Against OMPL's best configuration"), std::string::npos) << md;
  for (const auto& v : a["voxprm"]) {
    const std::string verdict = v["time_verdict"];
    if (a["ompl_best"]["censored"].get<bool>()) {
      EXPECT_TRUE(v["time_ratio"].is_null());
      EXPECT_EQ(verdict, "OMPL unsolved in " +
                             std::to_string(2 - a["ompl_best"]["solved"].get<int>()) + " of 2");
    } else if (!v["censored"].get<bool>()) {
      EXPECT_NEAR(v["time_ratio"].get<double>(),
                  v["time_median_s"].get<double>() / a["ompl_best"]["time_median_s"].get<double>(),
                  1e-12);
    }
    // The summary's line: the best configuration, voxprm's row, the verdict.
    const std::string line = "| Easy | " + best + " default | ";
    EXPECT_NE(md.find(line), std::string::npos) << md;
    EXPECT_NE(md.find("voxprm-prm voxel t" + std::to_string(v["threads"].get<int>()) + " | "),
              std::string::npos)
        << md;
    EXPECT_NE(md.find(" | " + verdict.substr(0, 4)), std::string::npos) << verdict << "\n" << md;
  }
}

// --ompl and --ompl-planners together: OMPL's PRM with each --ompl sampler, and prm from
// --ompl-planners is OMPL's PRM with its default uniform sampler (one row with --ompl uniform).
// At a limit far too short for bugtrap, OMPL's best is unsolved and the summary says so.
TEST(BenchCli, OmplSamplersAndPlannersTogetherAndUnsolvedText) {
  const auto dir = testing::scratchDir() / "bench-unsolved";
  const testing::CliRun r = testing::runVoxprm(
      "bench " + testing::quoted(kData / "bugtrap.cfg") +
      " --runs 1 --time-limit 0.05 --threads 1 --ours uniform --ompl uniform gaussian "
      "--ompl-planners prm rrtconnect --out-dir " +
      testing::quoted(dir) + " --json -q");
  if (!ompl(r)) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& row : runsOf(dir)) names.push_back(row.at("planner") + " " + row.at("sampler"));
  EXPECT_EQ(names, (std::vector<std::string>{"ompl-prm uniform", "ompl-prm gaussian",
                                             "ompl-rrtconnect default", "voxprm-prm uniform"}));
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["against_ompl_best"].size(), 1u);
  const auto& best = j["against_ompl_best"][0]["ompl_best"];
  const std::string md = slurp(dir / "summary.md");
  if (best["solved"] == 0) {  // OMPL does not solve bugtrap in 50 ms
    EXPECT_EQ(j["against_ompl_best"][0]["voxprm"][0]["time_verdict"], "OMPL unsolved in 1 of 1");
    EXPECT_NE(md.find("| OMPL unsolved in 1 of 1 |"), std::string::npos) << md;
  }
}

}  // namespace
}  // namespace voxprm
