#pragma once
// Subcommand registry: each cmd_<name>.cpp registers itself with a static Registrar, so the
// CLI grows without main.cpp changing.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace voxprm::cli {

/// Exit codes (documented in README and docs/errors.md).
inline constexpr int kExitSolved = 0;
inline constexpr int kExitNoSolution = 1;
inline constexpr int kExitBadInput = 2;

/// Adds the subcommand's options to `sub` and returns the action to run after parsing.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string summary;
  int order;  // position in --help
  CommandSetup setup;
};

std::vector<CommandInfo>& commandRegistry();

struct Registrar {
  Registrar(std::string name, std::string summary, int order, CommandSetup setup) {
    commandRegistry().push_back({std::move(name), std::move(summary), order, std::move(setup)});
  }
};

/// True when the user asked for no progress output (--quiet anywhere on the command line).
bool quiet();
void setQuiet(bool q);

/// Prints a command's report: printJson(report) with --json, else printText(report) (found by
/// argument-dependent lookup beside the report's type).
template <class Report>
void printReport(const Report& report, bool json) {
  if (json)
    printJson(report);
  else
    printText(report);
}

}  // namespace voxprm::cli
