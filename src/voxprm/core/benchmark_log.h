#pragma once
// OMPL's benchmark log: the text file that ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5)
// writes, one experiment per file, which OMPL's ompl_benchmark_statistics.py reads into the
// SQLite database that Planner Arena opens. The writer only formats: what a planner or a run
// reports is the caller's.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace voxprm {

/// ompl::base::PlannerStatus::asString of each StatusType, in the enum's order, as OMPL 1.5.2
/// writes them into the log's "status" enum (ABORT's is "Unknown status" there): the values of a
/// run's "status ENUM" property are indices into it.
inline constexpr std::array<const char*, 9> kOmplPlannerStatusNames = {
    "Unknown status",       "Invalid start",  "Invalid goal", "Unrecognized goal type", "Timeout",
    "Approximate solution", "Exact solution", "Crash",        "Unknown status"};

/// One planner (configuration) of the experiment.
struct BenchmarkLogPlanner {
  std::string name;
  /// Its settings ("common properties"), written as "<name> = <value>", sorted by name.
  std::map<std::string, std::string> common{};
  /// One map per run, in run order: "<property> <TYPE>" (TYPE BOOLEAN, INTEGER, REAL, ENUM or
  /// STRING; the property may hold spaces) to the value. The planner's property list is the
  /// union over its runs, sorted; a run without a property leaves its field empty.
  std::vector<std::map<std::string, std::string>> runs{};
};

/// One experiment: OMPL's preamble, then the planners.
struct BenchmarkLog {
  std::string library{"voxprm"};  ///< "<library> version <version>", the log's first line
  std::string version{};
  std::string experiment{};  ///< "NO_NAME" when empty
  /// Experiment properties: "<name> <TYPE>" to the value (the name without spaces).
  std::map<std::string, std::string> properties{};
  std::string host{};        ///< "UNKNOWN" when empty
  std::string start_time{};  ///< localTimeString's "YYYY-MM-DD HH:MM:SS"
  std::string setup{};       ///< free text (SimpleSetup::print's place)
  std::string cpu_info{};    ///< free text
  std::string seed{};
  double time_limit_s{0};
  double memory_limit_mb{0};  ///< infinity when there is none
  std::uint64_t run_count{0};
  double total_time_s{0};
  std::vector<BenchmarkLogPlanner> planners{};
};

/// The log's text, line for line as OMPL 1.5 writes it: the version, "Experiment <name>", the
/// experiment properties, "Running on <host>", "Starting at <date>", the setup and the CPU
/// information each between "<<<|" and "|>>>" lines, "<seed> is the random seed", "<t> seconds
/// per run", "<m> MB per run", "<n> runs per planner", "<t> seconds spent to collect the data",
/// the status enum, "<k> planners", then per planner its name, "<c> common properties" and
/// those, "<p> properties for each run" and those, "<r> runs" and a line per run of its values
/// each followed by "; ", and a "." line. Numbers in the preamble as an ostream's defaults
/// print them. Line breaks in names and values become spaces (each is one line of the format),
/// ';' in a run's value ',' (it separates values), and a free-text line that starts with
/// "|>>>" gets a space in front (that line ends the text).
[[nodiscard]] std::string benchmarkLogText(const BenchmarkLog& log);

/// This machine's host name (gethostname); empty when unknown.
[[nodiscard]] std::string hostName();

/// The first processor's entry of /proc/cpuinfo ("model name : ...", ...), as lines; empty when
/// unreadable.
[[nodiscard]] std::string cpuInfo();

/// `t` in local time as "YYYY-MM-DD HH:MM:SS" (OMPL's time::as_string).
[[nodiscard]] std::string localTimeString(std::chrono::system_clock::time_point t);

}  // namespace voxprm
