// `voxprm bench`: one run writes runs.csv (one RFC 4180 row per run, a sampler's settings
// quoted), summary.md (a row per configuration) and report.html, whose embedded data are the runs
// of runs.csv with summary.md's medians (or, built without the report's bundle, says why there is
// no report.html); two runs with the same seeds
// build the same roadmaps. With --ompl-planners, OMPL's planners get rows of their own, their
// simplified paths' 10x re-check flags agree with `voxprm validate`, and the summary names
// OMPL's best configuration. OMPL's own reader turns each problem's log into the database whose
// runs are runs.csv's; a bench that was stopped resumes without running its rows again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "../support/csv_reader.h"
#include "cli_runner.h"
#include "voxprm/scene/bench_report.h"

namespace voxprm {
namespace {

const std::filesystem::path kData = VOXPRM_DATA_DIR "/omplapp";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

using testing::readCsv;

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

TEST(BenchCli, WritesOneCsvRowPerRunASummaryAndAReport) {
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
    EXPECT_EQ(row.at("planner"), "voxprm-portfolio");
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
  EXPECT_NE(md.find("| Easy | voxprm-portfolio | uniform | 2 | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Easy | voxprm-portfolio | " + mixture + " | 2 | 2/2 |"), std::string::npos)
      << md;
  EXPECT_EQ(std::filesystem::exists(dir / "report.html"), benchReportAvailable());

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

// report.html's data, from between its data element's tags (the page escapes "</" as "<\/",
// which JSON reads back as the same text).
nlohmann::json reportData(const std::filesystem::path& file) {
  const std::string page = slurp(file);
  const std::string open = R"(<script id="voxprm-bench" type="application/json">)";
  const std::size_t at = page.find(open);
  if (at == std::string::npos) return nullptr;
  const std::size_t end = page.find("</script>", at);
  return nlohmann::json::parse(page.substr(at + open.size(), end - at - open.size()));
}

// The median as summary.md writes it (3 significant digits).
std::string md3(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

// Two configurations, three runs each. The report holds every run of runs.csv (the same problem,
// configuration, solved flag and time), and per problem and configuration the counts of runs and
// solved runs, time boxes whose median is summary.md's and whose values are runs.csv's times, and
// path length boxes over the solved runs only.
TEST(BenchCli, ReportHoldsTheRunsOfRunsCsvAndTheSummarysMedians) {
  const auto dir = testing::scratchDir() / "bench-report";
  const testing::CliRun r =
      testing::runVoxprm("bench " + testing::quoted(kData / "Easy.cfg") +
                         " --no-ompl --runs 3 --seed 9 --time-limit " + testing::scaledSeconds(20) +
                         " --ours uniform gaussian --out-dir " + testing::quoted(dir));
  ASSERT_EQ(r.status, 0) << r.err;
  if (!benchReportAvailable()) {
    EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
    EXPECT_NE(r.out.find("no report.html: voxprm was built without the bench report (npm not "
                         "found at build time); python3 -m voxprm.plot"),
              std::string::npos)
        << r.out;
    GTEST_SKIP() << "built without the report bundle";
  }
  EXPECT_NE(r.out.find("summary.md, report.html"), std::string::npos) << r.out;
  const auto runs = runsOf(dir);
  ASSERT_EQ(runs.size(), 6u);
  const nlohmann::json data = reportData(dir / "report.html");
  ASSERT_TRUE(data.is_object());
  ASSERT_EQ(data["runs"].size(), runs.size());
  ASSERT_EQ(data["problems"].size(), 1u);
  EXPECT_EQ(data["problems"][0]["name"], "Easy");
  const auto& configs = data["configs"];
  ASSERT_EQ(configs.size(), 2u);
  for (const auto& c : configs) EXPECT_EQ(c["family"], "voxprm");

  // Run by run, in runs.csv's order (the report's runs are the bench's, as written).
  using Key = std::tuple<std::string, std::string, std::string, std::string>;
  std::map<Key, std::vector<double>> times;
  std::map<Key, int> solved;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& row = runs[i];
    const auto& run = data["runs"][i];
    const auto& c = configs.at(run["config"].get<std::size_t>());
    EXPECT_EQ(run["problem"], row.at("problem"));
    EXPECT_EQ(c["planner"], row.at("planner"));
    EXPECT_EQ(c["sampler"], row.at("sampler"));
    EXPECT_EQ(std::to_string(c["threads"].get<int>()), row.at("threads"));
    EXPECT_EQ(run["solved"].get<bool>(), row.at("solved") == "1");
    EXPECT_EQ(run["run"].get<int>(), std::stoi(row.at("run")));
    const double t = std::stod(row.at("time_s"));  // 6 significant digits
    EXPECT_NEAR(run["time_s"].get<double>(), t, 1e-5 * t);
    const Key key{row.at("problem"), row.at("planner"), row.at("sampler"), row.at("threads")};
    times[key].push_back(t);
    solved[key] += row.at("solved") == "1";
  }
  ASSERT_EQ(times.size(), 2u);

  const std::string md = slurp(dir / "summary.md");
  ASSERT_EQ(data["summary"].size(), 2u);
  for (const auto& s : data["summary"]) {
    const auto& c = configs.at(s["config"].get<std::size_t>());
    const Key key{s["problem"], c["planner"], c["sampler"],
                  std::to_string(c["threads"].get<int>())};
    ASSERT_TRUE(times.contains(key)) << s.dump();
    std::vector<double> mine = times[key];
    EXPECT_EQ(s["runs"].get<std::size_t>(), mine.size());
    EXPECT_EQ(s["solved"].get<int>(), solved[key]);
    std::sort(mine.begin(), mine.end());
    const auto& box = s["time_s"];
    const double median = box["median"].get<double>();
    EXPECT_NEAR(median, mine[1], 1e-5 * mine[1]);  // three runs: the middle one
    EXPECT_NEAR(box["min"].get<double>(), mine.front(), 1e-5 * mine.front());
    EXPECT_NEAR(box["max"].get<double>(), mine.back(), 1e-5 * mine.back());
    EXPECT_LE(box["q1"].get<double>(), median);
    EXPECT_GE(box["q3"].get<double>(), median);
    EXPECT_EQ(box["values"].size(), mine.size());
    // summary.md's row of the configuration, with the same median.
    const std::string row_start = "| Easy | voxprm-portfolio | " + c["sampler"].get<std::string>() +
                                  " | " + std::to_string(c["threads"].get<int>()) + " | " +
                                  std::to_string(solved[key]) + "/3 | " + md3(median) + " [";
    EXPECT_NE(md.find(row_start), std::string::npos) << row_start << "\n" << md;
    if (solved[key] > 0)
      EXPECT_EQ(s["path_length"]["values"].size(), static_cast<std::size_t>(solved[key]));
    else
      EXPECT_TRUE(s["path_length"].is_null());
  }

  // --json names the report among the files.
  const testing::CliRun j =
      testing::runVoxprm("bench " + testing::quoted(kData / "Easy.cfg") +
                         " --no-ompl --runs 1 --seed 9 --time-limit " + testing::scaledSeconds(20) +
                         " --ours uniform --out-dir " + testing::quoted(dir) + " --json -q");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto out = nlohmann::json::parse(j.out);
  EXPECT_EQ(out["report_html"], (dir / "report.html").string());
  EXPECT_NE(std::find(out["files"].begin(), out["files"].end(), out["report_html"]),
            out["files"].end());
  EXPECT_EQ(reportData(dir / "report.html")["runs"].size(), 1u);  // the new bench's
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
  EXPECT_EQ(s["planner"], "voxprm-portfolio");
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

// --planners: a row of each of voxprm's planners per sampler, each run the same plan as
// `voxprm plan --planner P --sampler S --seed <the row's seed> --threads 1` makes (planning is
// deterministic per seed): the same path length and vertex count.
TEST(BenchCli, PlannersRowsAreTheSamePlansAsPlanMakes) {
  const auto dir = testing::scratchDir() / "bench-planners";
  const std::string cfg = testing::quoted(kData / "Easy.cfg");
  const testing::CliRun r =
      testing::runVoxprm("bench " + cfg + " --no-ompl --runs 2 --seed 3 --threads 1 --time-limit " +
                         testing::scaledSeconds(20) +
                         " --planners prm rrtconnect portfolio --ours uniform voxel --out-dir " +
                         testing::quoted(dir) + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto runs = runsOf(dir);
  ASSERT_EQ(runs.size(), 12u);
  std::map<std::string, int> rows;
  for (const auto& row : runs) {
    ++rows[row.at("planner") + " " + row.at("sampler")];
    ASSERT_EQ(row.at("solved"), "1");
    if (row.at("planner") == "voxprm-prm" && row.at("sampler") == "uniform") continue;  // slow
    const std::string planner = row.at("planner").substr(7);
    const testing::CliRun p = testing::runVoxprm(
        "plan " + cfg + " --planner " + planner + " --sampler " + row.at("sampler") + " --seed " +
        row.at("seed") + " --threads 1 --json -q --time-limit " + testing::scaledSeconds(20));
    ASSERT_EQ(p.status, 0) << p.err;
    const auto j = nlohmann::json::parse(p.out);
    EXPECT_EQ(std::to_string(j["roadmap_vertices"].get<std::uint64_t>()),
              row.at("roadmap_vertices"))
        << row.at("planner") << " " << row.at("sampler") << " seed " << row.at("seed");
    EXPECT_NEAR(j["path_length"].get<double>(), std::stod(row.at("path_length")),
                1e-5 * j["path_length"].get<double>());
  }
  const std::map<std::string, int> want{
      {"voxprm-prm uniform", 2},        {"voxprm-prm voxel", 2},
      {"voxprm-rrtconnect uniform", 2}, {"voxprm-rrtconnect voxel", 2},
      {"voxprm-portfolio uniform", 2},  {"voxprm-portfolio voxel", 2}};
  EXPECT_EQ(rows, want);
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
    const bool ours = row.at("planner") == "voxprm-portfolio";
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
  EXPECT_EQ(rows["voxprm-portfolio voxel t1"], 2);
  EXPECT_EQ(rows["voxprm-portfolio voxel t2"], 2);
  EXPECT_EQ(rows.size(), 4u);  // no ompl-prm rows: --ompl's defaults stay off
  ASSERT_GT(ompl_checked, 0) << "no OMPL run solved Easy in 20 s";

  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["summary"].size(), 4u);
  for (const auto& s : j["summary"]) {
    if (s["planner"] == "voxprm-portfolio") {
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
    EXPECT_NE(md.find("voxprm-portfolio voxel t" + std::to_string(v["threads"].get<int>()) + " | "),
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
  EXPECT_EQ(names,
            (std::vector<std::string>{"ompl-prm uniform", "ompl-prm gaussian",
                                      "ompl-rrtconnect default", "voxprm-portfolio uniform"}));
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["against_ompl_best"].size(), 1u);
  const auto& best = j["against_ompl_best"][0]["ompl_best"];
  const std::string md = slurp(dir / "summary.md");
  if (best["solved"] == 0) {  // OMPL does not solve bugtrap in 50 ms
    EXPECT_EQ(j["against_ompl_best"][0]["voxprm"][0]["time_verdict"], "OMPL unsolved in 1 of 1");
    EXPECT_NE(md.find("| OMPL unsolved in 1 of 1 |"), std::string::npos) << md;
  }
}

// ---- OMPL's benchmark log, read by OMPL's own ompl_benchmark_statistics.py -----------------

// OMPL 1.5.2's script (../shared/tools/ompl-benchmark/ beside the repository, or
// VOXPRM_OMPL_BENCHMARK_STATISTICS); empty when absent.
std::filesystem::path omplStatisticsScript() {
  if (const char* env = std::getenv("VOXPRM_OMPL_BENCHMARK_STATISTICS"))
    return std::filesystem::exists(env) ? env : "";
  const std::filesystem::path p = std::filesystem::path(VOXPRM_DATA_DIR) / ".." / ".." / "shared" /
                                  "tools" / "ompl-benchmark" / "ompl_benchmark_statistics.py";
  return std::filesystem::exists(p) ? p : "";
}

bool havePython() { return std::system("command -v python3 > /dev/null 2>&1") == 0; }

// Runs `shell` (a command line), its stdout.
std::string runShell(const std::string& shell, int& status) {
  const auto out = testing::scratchDir() / "shell_out.txt";
  const int raw = std::system((shell + " > " + testing::quoted(out).append(" 2>&1")).c_str());
  status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return slurp(out);
}

// The database's experiments, plannerConfigs, enums and runs tables, as JSON, by Python's
// sqlite3 module.
nlohmann::json tablesOf(const std::filesystem::path& db) {
  const auto script = testing::scratchDir() / "dump_db.py";
  // JSON has no infinity (the memory limit when there is none): as text.
  std::ofstream(script) << "import json, math, sqlite3, sys\n"
                           "c = sqlite3.connect(sys.argv[1])\n"
                           "c.row_factory = sqlite3.Row\n"
                           "def value(v):\n"
                           "    return str(v) if isinstance(v, float) and not math.isfinite(v) "
                           "else v\n"
                           "out = {}\n"
                           "for t in ('experiments', 'plannerConfigs', 'enums', 'runs'):\n"
                           "    out[t] = [{k: value(r[k]) for k in r.keys()}\n"
                           "              for r in c.execute('SELECT * FROM ' + t)]\n"
                           "print(json.dumps(out))\n";
  int status = 0;
  const std::string out =
      runShell("python3 " + testing::quoted(script) + " " + testing::quoted(db), status);
  EXPECT_EQ(status, 0) << out;
  return nlohmann::json::parse(out);
}

TEST(BenchCli, OmplLogReadsIntoOmplsDatabaseAsRunsCsv) {
  const std::filesystem::path script = omplStatisticsScript();
  if (script.empty())
    GTEST_SKIP() << "OMPL's ompl_benchmark_statistics.py is not at "
                    "../shared/tools/ompl-benchmark/ (nor VOXPRM_OMPL_BENCHMARK_STATISTICS)";
  if (!havePython()) GTEST_SKIP() << "python3 is not installed";
  const auto dir = testing::scratchDir() / "bench-ompl-log";
  const std::string common = "bench " + testing::quoted(kData / "Easy.cfg") +
                             " --runs 2 --seed 3 --time-limit " + testing::scaledSeconds(20) +
                             " --threads 1 --ours uniform --out-dir " + testing::quoted(dir) +
                             " --json -q";
  testing::CliRun r = testing::runVoxprm(common + " --ompl-planners rrtconnect");
  const bool with_ompl = ompl(r);
  if (!with_ompl) r = testing::runVoxprm(common + " --no-ompl");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string log = (dir / "Easy.log").string();
  EXPECT_NE(std::find(j["files"].begin(), j["files"].end(), log), j["files"].end()) << j["files"];

  int status = 0;
  const std::string said = runShell("cd " + testing::quoted(dir) + " && python3 " +
                                        testing::quoted(script) + " Easy.log -d bench.db",
                                    status);
  ASSERT_EQ(status, 0) << said << "\n" << slurp(log);
  const nlohmann::json db = tablesOf(dir / "bench.db");

  ASSERT_EQ(db["experiments"].size(), 1u) << db;
  const auto& e = db["experiments"][0];
  EXPECT_EQ(e["name"], "Easy");
  EXPECT_EQ(e["runcount"], 2);
  EXPECT_DOUBLE_EQ(e["timelimit"].get<double>(), 20 * testing::timeScale());
  EXPECT_EQ(e["seed"], "3");
  EXPECT_TRUE(e["version"].get<std::string>().starts_with("voxprm ")) << e["version"];
  EXPECT_FALSE(e["setup"].get<std::string>().empty());
  // OMPL's status enum, in OMPL's order.
  std::map<int, std::string> status_names;
  for (const auto& en : db["enums"])
    if (en["name"] == "status") status_names[en["value"].get<int>()] = en["description"];
  EXPECT_EQ(status_names[4], "Timeout");
  EXPECT_EQ(status_names[6], "Exact solution");

  // A planner per configuration, named as in summary.md.
  std::map<int, std::string> planner_of;
  std::map<std::string, std::string> settings_of;
  for (const auto& p : db["plannerConfigs"]) {
    planner_of[p["id"].get<int>()] = p["name"];
    settings_of[p["name"]] = p["settings"];
  }
  std::set<std::string> names;
  for (const auto& [id, name] : planner_of) names.insert(name);
  std::set<std::string> expected_names{"voxprm-portfolio uniform t1"};
  if (with_ompl) expected_names.insert("ompl-rrtconnect default");
  EXPECT_EQ(names, expected_names);
  if (with_ompl) {  // OMPL's settings of RRTConnect, as OMPL's Benchmark logs them
    EXPECT_NE(settings_of["ompl-rrtconnect default"].find("range = "), std::string::npos)
        << settings_of["ompl-rrtconnect default"];
    EXPECT_NE(settings_of["ompl-rrtconnect default"].find("name = RRTConnect"), std::string::npos);
  }
  EXPECT_NE(settings_of["voxprm-portfolio uniform t1"].find("sampler = uniform"),
            std::string::npos);

  // Each database run is the runs.csv row of its planner and run.
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::string>> csv;
  for (const auto& row : runsOf(dir)) {
    const std::string name =
        row.at("planner") + " " + row.at("sampler") +
        (row.at("planner") == "voxprm-portfolio" ? " t" + row.at("threads") : "");
    csv[{name, row.at("run")}] = row;
  }
  ASSERT_EQ(csv.size(), 2 * expected_names.size());
  std::map<std::string, int> runs_per_planner;
  std::set<std::pair<std::string, std::string>> matched;
  for (const auto& run : db["runs"]) {
    const std::string name = planner_of.at(run["plannerid"].get<int>());
    ++runs_per_planner[name];
    const std::string run_index = std::to_string(run["run"].get<int>());
    ASSERT_TRUE(csv.contains({name, run_index})) << name << " run " << run_index;
    matched.insert({name, run_index});
    const auto& row = csv.at({name, run_index});
    SCOPED_TRACE(name + " run " + run_index);
    EXPECT_EQ(run["solved"].get<int>(), std::stoi(row.at("solved")));
    EXPECT_DOUBLE_EQ(run["time"].get<double>(), std::stod(row.at("time_s")));
    EXPECT_EQ(run["seed"].get<std::uint64_t>(), std::stoull(row.at("seed")));
    EXPECT_EQ(run["state_checks"].get<std::uint64_t>(), std::stoull(row.at("state_checks")));
    EXPECT_EQ(run["graph_states"].get<std::uint64_t>(), std::stoull(row.at("roadmap_vertices")));
    EXPECT_EQ(run["status"].get<int>(), row.at("solved") == "1" ? 6 : 4);
    EXPECT_GE(run["memory"].get<double>(), 0.0);
    if (row.at("solved") != "1") {
      EXPECT_TRUE(run["solution_length"].is_null());
      continue;
    }
    const bool ours = row.at("planner") == "voxprm-portfolio";
    // The planner's own path; OMPL's simplified one beside it, with the simplification's time.
    EXPECT_DOUBLE_EQ(run["solution_length"].get<double>(),
                     std::stod(row.at(ours ? "path_length" : "raw_path_length")));
    if (ours) {
      EXPECT_TRUE(run["simplification_time"].is_null());
      EXPECT_EQ(run["solution_segments"].get<int>() + 1, std::stoi(row.at("path_states")));
    } else {
      EXPECT_DOUBLE_EQ(run["simplification_time"].get<double>(), std::stod(row.at("simplify_s")));
      EXPECT_DOUBLE_EQ(run["simplified_solution_length"].get<double>(),
                       std::stod(row.at("path_length")));
    }
  }
  EXPECT_EQ(matched.size(), csv.size());
  for (const std::string& name : expected_names) EXPECT_EQ(runs_per_planner[name], 2) << name;
}

// ---- Rows as they finish, and --resume -----------------------------------------------------

// The columns that differ between two runs of the same seeds: the clock's, and memory.
bool timing(const std::string& column) {
  return (column.ends_with("_s") && column != "time_limit_s") || column == "memory_mb" ||
         column == "started_at";
}

std::string linesOf(const std::string& text, std::size_t n) {
  std::size_t end = 0;
  for (std::size_t i = 0; i < n; ++i) end = text.find('\n', end) + 1;
  return text.substr(0, end);
}

TEST(BenchCli, ResumeRunsOnlyTheMissingRows) {
  const std::string args = "bench " + testing::quoted(kData / "Easy.cfg") +
                           " --no-ompl --runs 3 --seed 5 --time-limit " +
                           testing::scaledSeconds(20) + " --ours uniform voxel --json -q";
  const auto full = testing::scratchDir() / "bench-full";
  ASSERT_EQ(testing::runVoxprm(args + " --out-dir " + testing::quoted(full)).status, 0);
  const auto full_rows = runsOf(full);
  ASSERT_EQ(full_rows.size(), 6u);

  // A bench stopped after three runs, in the fourth's row.
  const auto part = testing::scratchDir() / "bench-part";
  ASSERT_EQ(testing::runVoxprm(args + " --out-dir " + testing::quoted(part)).status, 0);
  const std::string kept = linesOf(slurp(part / "runs.csv"), 4);  // the header and 3 rows
  std::ofstream(part / "runs.csv", std::ios::binary | std::ios::trunc) << kept << "Easy,voxprm-p";
  std::filesystem::remove(part / "summary.md");

  const testing::CliRun r =
      testing::runVoxprm(args + " --resume --out-dir " + testing::quoted(part));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 6);
  EXPECT_EQ(j["runs_resumed"], 3);
  // The kept rows are as they were, byte for byte (their times and starts too: not run again),
  // the cut row is gone, and the rest are the full bench's, but for the clock.
  const std::string now = slurp(part / "runs.csv");
  EXPECT_TRUE(now.starts_with(kept)) << now;
  const auto rows = runsOf(part);
  ASSERT_EQ(rows.size(), full_rows.size()) << now;
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const auto& [column, value] : full_rows[i])
      if (!timing(column)) {
        EXPECT_EQ(rows[i].at(column), value) << column << " in row " << i;
      }
  // The summary and the log count every run.
  const std::string md = slurp(part / "summary.md");
  EXPECT_NE(md.find("| Easy | voxprm-portfolio | uniform | 2 | 3/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Easy | voxprm-portfolio | voxel | 2 | 3/3 |"), std::string::npos) << md;
  const std::string log = slurp(part / "Easy.log");
  EXPECT_NE(log.find("\nvoxprm-portfolio uniform t2\n"), std::string::npos) << log;
  std::size_t three = 0;
  for (std::size_t at = 0; (at = log.find("\n3 runs\n", at)) != std::string::npos; ++at) ++three;
  EXPECT_EQ(three, 2u) << log;

  // Resuming a whole bench runs nothing and leaves runs.csv as it is; a larger --runs adds runs.
  const testing::CliRun again =
      testing::runVoxprm(args + " --resume --out-dir " + testing::quoted(part));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["runs_resumed"], 6);
  EXPECT_EQ(slurp(part / "runs.csv"), now);
  std::string more = args;
  more.replace(more.find("--runs 3"), 8, "--runs 4");
  const testing::CliRun four =
      testing::runVoxprm(more + " --resume --out-dir " + testing::quoted(part));
  ASSERT_EQ(four.status, 0) << four.err;
  EXPECT_EQ(nlohmann::json::parse(four.out)["runs_resumed"], 6);
  EXPECT_EQ(runsOf(part).size(), 8u);
  EXPECT_TRUE(slurp(part / "runs.csv").starts_with(now));

  // Without runs.csv, --resume starts afresh.
  const auto none = testing::scratchDir() / "bench-resume-none";
  const testing::CliRun fresh =
      testing::runVoxprm(args + " --resume --out-dir " + testing::quoted(none));
  ASSERT_EQ(fresh.status, 0) << fresh.err;
  EXPECT_EQ(nlohmann::json::parse(fresh.out)["runs_resumed"], 0);
  EXPECT_EQ(runsOf(none).size(), 6u);
}

// runs.csv that is not this bench's: one line naming the file, the line and the value; exit 2;
// the file as it was.
TEST(BenchCli, ResumeRefusesAnotherBenchsRows) {
  const auto dir = testing::scratchDir() / "bench-resume-bad";
  const std::string args = "bench " + testing::quoted(kData / "Easy.cfg") +
                           " --no-ompl --runs 1 --ours uniform -q --out-dir " +
                           testing::quoted(dir);
  const std::string seed_and_limit = " --seed 5 --time-limit " + testing::scaledSeconds(20);
  ASSERT_EQ(testing::runVoxprm(args + seed_and_limit).status, 0);
  const std::filesystem::path csv = dir / "runs.csv";
  const std::string good = slurp(csv);
  const std::string where = "voxprm: error: --resume: '" + csv.string() + "' line ";
  auto refused = [&](const std::string& extra, const std::string& message) {
    const testing::CliRun r = testing::runVoxprm(args + " --resume " + extra);
    EXPECT_EQ(r.out, "") << extra;
    EXPECT_EQ(r.status, 2) << extra;
    EXPECT_EQ(r.err, where + message + "\n") << extra;
  };
  // Another seed, another time limit: not this bench's runs.
  refused("--seed 6 --time-limit " + testing::scaledSeconds(20),
          "2: run 0 (seed 5) of voxprm-portfolio uniform t2 on Easy is not a run of this "
          "bench; resume with the options that wrote it");
  refused("--seed 5 --time-limit 7",
          "2: run 0 (seed 5) of voxprm-portfolio uniform t2 on Easy ran with a time "
          "limit of " +
              testing::scaledSeconds(20) +
              " s, this bench's is 7 s; "
              "resume with the --time-limit that wrote it");
  EXPECT_EQ(slurp(csv), good);
  // Another header.
  std::string renamed = good;
  renamed.replace(renamed.find("time_s"), 6, "secs");
  std::ofstream(csv, std::ios::binary | std::ios::trunc) << renamed;
  refused(seed_and_limit,
          "1: column 7 is 'secs', this voxprm writes 'time_s' there; bench into another "
          "--out-dir, or drop --resume to start afresh");
  EXPECT_EQ(slurp(csv), renamed);
  // A row twice, and a value that is not a number.
  const std::string row = good.substr(good.find('\n') + 1);
  std::ofstream(csv, std::ios::binary | std::ios::trunc) << good << row;
  refused(seed_and_limit, "3: run 0 (seed 5) of voxprm-portfolio uniform t2 on Easy appears twice");
  std::string bad = good;
  bad.replace(bad.find(",5,"), 3, ",x5,");
  std::ofstream(csv, std::ios::binary | std::ios::trunc) << bad;
  refused(seed_and_limit, "2: seed 'x5' is not a whole number");
}

}  // namespace
}  // namespace voxprm
