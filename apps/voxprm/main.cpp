// voxprm command-line tool: dispatches to the registered subcommands and turns failures into
// one clear line on stderr and an exit code (0 solved / ok, 1 no solution, 2 bad input).
#include <algorithm>
#include <iostream>
#include <map>
#include <new>

#include "command.h"
#include "voxprm/core/error.h"

namespace voxprm::cli {

std::vector<CommandInfo>& commandRegistry() {
  static std::vector<CommandInfo> registry;
  return registry;
}

namespace {
bool g_quiet = false;
}
bool quiet() { return g_quiet; }
void setQuiet(bool q) { g_quiet = q; }

}  // namespace voxprm::cli

int main(int argc, char** argv) {
  using namespace voxprm;
  CLI::App app{
      "voxprm: voxel-guided PRM motion planning for rigid bodies (SE(3)) among triangle "
      "meshes.\nExit status: 0 success or solved, 1 no solution within the limits, 2 bad input "
      "or usage."};
  app.name("voxprm");
  app.require_subcommand(1);
  app.set_version_flag("--version", "voxprm 0.1.0");
  bool quiet_flag = false;
  app.add_flag("-q,--quiet", quiet_flag, "No progress bars on stderr")->configurable(false);

  auto& registry = cli::commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> actions;
  for (auto& cmd : registry) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.summary);
    sub->add_flag("-q,--quiet", quiet_flag, "No progress bars on stderr");
    actions[sub] = cmd.setup(*sub);
    // Nested subcommands (roadmap build/info) take --quiet too, wherever it is written.
    for (CLI::App* nested : sub->get_subcommands([](CLI::App*) { return true; }))
      nested->add_flag("-q,--quiet", quiet_flag, "No progress bars on stderr");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "voxprm: error: " << e.what() << " (see voxprm --help)\n";
    return cli::kExitBadInput;
  }
  cli::setQuiet(quiet_flag);

  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const InputError& e) {
      std::cerr << "voxprm: error: " << e.what() << "\n";
      return cli::kExitBadInput;
    } catch (const std::bad_alloc&) {
      std::cerr << "voxprm: error: out of memory\n";
      return cli::kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "voxprm: internal error: " << e.what() << "\n";
      return 3;
    }
  }
  return cli::kExitBadInput;
}
