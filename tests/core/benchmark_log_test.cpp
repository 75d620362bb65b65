// OMPL's benchmark log, line for line as ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5)
// writes it: the preamble, the status enum, the planners with their sorted settings and
// property lists, a run's missing property as an empty field, "; " after every value, a "."
// after each planner; and what cannot be written as it is (line breaks, ';', a "|>>>" line).
#include "voxprm/core/benchmark_log.h"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <regex>
#include <string>

namespace voxprm {
namespace {

BenchmarkLog twoPlanners() {
  BenchmarkLog log;
  log.version = "0.1.0";
  log.experiment = "Easy";
  log.properties = {{"ompl_version STRING", "1.5.2"}};
  log.host = "box";
  log.start_time = "2024-05-01 12:34:56";
  log.setup = "cfg: Easy.cfg\nbounds: 0 0 0 to 1 1 1\n";
  log.cpu_info = "model name: AMD EPYC\n";
  log.seed = "5";
  log.time_limit_s = 2.5;
  log.memory_limit_mb = std::numeric_limits<double>::infinity();
  log.run_count = 2;
  log.total_time_s = 0.125;
  BenchmarkLogPlanner ompl{.name = "ompl-rrtconnect default"};
  ompl.common = {{"range", "0"}, {"intermediate_states", "0"}};
  ompl.runs = {{{"time REAL", "0.01"}, {"solved BOOLEAN", "1"}, {"status ENUM", "6"}},
               {{"time REAL", "2.5"}, {"solved BOOLEAN", "0"}}};
  BenchmarkLogPlanner ours{.name = "voxprm-prm voxel t1"};
  ours.runs = {{{"time REAL", "0.02"}, {"state_checks INTEGER", "120"}}};
  log.planners = {ompl, ours};
  return log;
}

TEST(BenchmarkLog, WritesOmplsFormatLineForLine) {
  const std::string expected =
      "voxprm version 0.1.0\n"
      "Experiment Easy\n"
      "1 experiment properties\n"
      "ompl_version STRING = 1.5.2\n"
      "Running on box\n"
      "Starting at 2024-05-01 12:34:56\n"
      "<<<|\n"
      "cfg: Easy.cfg\n"
      "bounds: 0 0 0 to 1 1 1\n"
      "|>>>\n"
      "<<<|\n"
      "model name: AMD EPYC\n"
      "|>>>\n"
      "5 is the random seed\n"
      "2.5 seconds per run\n"
      "inf MB per run\n"
      "2 runs per planner\n"
      "0.125 seconds spent to collect the data\n"
      "1 enum type\n"
      "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
      "Approximate solution|Exact solution|Crash|Unknown status\n"
      "2 planners\n"
      "ompl-rrtconnect default\n"
      "2 common properties\n"
      "intermediate_states = 0\n"
      "range = 0\n"
      "3 properties for each run\n"
      "solved BOOLEAN\n"
      "status ENUM\n"
      "time REAL\n"
      "2 runs\n"
      "1; 6; 0.01; \n"
      "0; ; 2.5; \n"
      ".\n"
      "voxprm-prm voxel t1\n"
      "0 common properties\n"
      "2 properties for each run\n"
      "state_checks INTEGER\n"
      "time REAL\n"
      "1 runs\n"
      "120; 0.02; \n"
      ".\n";
  EXPECT_EQ(benchmarkLogText(twoPlanners()), expected);
}

TEST(BenchmarkLog, EmptyNamesAreOmplsPlaceholders) {
  BenchmarkLog log;
  log.version = "1";
  const std::string text = benchmarkLogText(log);
  EXPECT_NE(text.find("\nExperiment NO_NAME\n0 experiment properties\nRunning on UNKNOWN\n"),
            std::string::npos)
      << text;
  // Empty free text is still a block of its own; no planners, nothing after the count.
  EXPECT_NE(text.find("\n<<<|\n|>>>\n<<<|\n|>>>\n"), std::string::npos) << text;
  EXPECT_TRUE(text.ends_with("\n0 planners\n")) << text;
}

TEST(BenchmarkLog, KeepsEachItemOnItsLine) {
  BenchmarkLog log = twoPlanners();
  log.setup = "first\n|>>> not the end\nlast";  // no final line break
  log.planners[1].name = "two\nlines";
  log.planners[1].runs = {{{"note STRING", "a; b\nc"}}};
  const std::string text = benchmarkLogText(log);
  EXPECT_NE(text.find("<<<|\nfirst\n |>>> not the end\nlast\n|>>>\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\ntwo lines\n0 common properties\n1 properties for each run\n"
                      "note STRING\n1 runs\na, b c; \n.\n"),
            std::string::npos)
      << text;
}

TEST(BenchmarkLog, LocalTimeAsOmplWritesIt) {
  const std::string t = localTimeString(std::chrono::system_clock::now());
  EXPECT_TRUE(std::regex_match(t, std::regex(R"(\d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2})"))) << t;
  // Epoch 0 in any time zone is 1969-12-31 or 1970-01-01.
  const std::string epoch = localTimeString(std::chrono::system_clock::time_point{});
  EXPECT_TRUE(epoch.starts_with("1970-01-01") || epoch.starts_with("1969-12-31")) << epoch;
}

}  // namespace
}  // namespace voxprm
