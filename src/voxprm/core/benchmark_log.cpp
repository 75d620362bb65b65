#include "voxprm/core/benchmark_log.h"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string_view>

namespace voxprm {
namespace {

/// One line of the format: line breaks as spaces.
std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

/// A run's value: one line, without the separator's ';'.
std::string runValue(const std::string& s) {
  std::string v = oneLine(s);
  std::replace(v.begin(), v.end(), ';', ',');
  return v;
}

/// Free text between "<<<|" and "|>>>": whole lines, none of them ending it early.
void writeMultiline(std::ostream& out, const std::string& text) {
  out << "<<<|\n";
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("|>>>")) out << ' ';
    out << line << '\n';
  }
  out << "|>>>\n";
}

}  // namespace

std::string benchmarkLogText(const BenchmarkLog& log) {
  std::ostringstream out;
  out << oneLine(log.library) << " version " << oneLine(log.version) << '\n';
  out << "Experiment " << (log.experiment.empty() ? "NO_NAME" : oneLine(log.experiment)) << '\n';
  out << log.properties.size() << " experiment properties\n";
  for (const auto& [name, value] : log.properties)
    out << oneLine(name) << " = " << oneLine(value) << '\n';
  out << "Running on " << (log.host.empty() ? "UNKNOWN" : oneLine(log.host)) << '\n';
  out << "Starting at " << oneLine(log.start_time) << '\n';
  writeMultiline(out, log.setup);
  writeMultiline(out, log.cpu_info);
  out << oneLine(log.seed) << " is the random seed\n";
  out << log.time_limit_s << " seconds per run\n";
  out << log.memory_limit_mb << " MB per run\n";
  out << log.run_count << " runs per planner\n";
  out << log.total_time_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const char* name : kOmplPlannerStatusNames) out << '|' << name;
  out << '\n';
  out << log.planners.size() << " planners\n";
  for (const BenchmarkLogPlanner& p : log.planners) {
    out << oneLine(p.name) << '\n';
    out << p.common.size() << " common properties\n";
    for (const auto& [name, value] : p.common)
      out << oneLine(name) << " = " << oneLine(value) << '\n';
    std::set<std::string> properties;
    for (const auto& run : p.runs)
      for (const auto& entry : run) properties.insert(oneLine(entry.first));
    out << properties.size() << " properties for each run\n";
    for (const std::string& name : properties) out << name << '\n';
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      std::map<std::string, std::string> values;  // by the written (one-line) names
      for (const auto& [name, value] : run) values[oneLine(name)] = runValue(value);
      for (const std::string& name : properties) {
        if (const auto it = values.find(name); it != values.end()) out << it->second;
        out << "; ";
      }
      out << '\n';
    }
    out << ".\n";
  }
  return out.str();
}

std::string hostName() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return {};
  return name;
}

std::string cpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  static constexpr std::array<std::string_view, 6> kKeys = {
      "vendor_id", "model name", "cpu MHz", "cache size", "siblings", "cpu cores"};
  std::string text;
  int processors = 0;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    if (key == "processor") ++processors;
    // The first processor's entry: "model name\t: AMD EPYC" as "model name: AMD EPYC".
    if (processors == 1 && std::find(kKeys.begin(), kKeys.end(), key) != kKeys.end())
      text += key + ":" + line.substr(colon + 1) + '\n';
  }
  if (processors > 0) text += "processors: " + std::to_string(processors) + '\n';
  return text;
}

std::string localTimeString(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::localtime_r(&tt, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%F %T");
  return s.str();
}

}  // namespace voxprm
