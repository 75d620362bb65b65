// voxprm command-line tool: dispatches to the registered subcommands and turns failures into
// one clear line on stderr and an exit code (0 solved / ok, 1 no solution, 2 bad input, 130 /
// 143 / 129 stopped by SIGINT / SIGTERM / SIGHUP).
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <new>
#include <thread>

#include "command.h"
#include "launch_env.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"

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

namespace {

/// SIGINT, SIGTERM and SIGHUP stop a run at once, whatever it is doing, and leave no partial
/// output. The three are blocked in every thread (threads inherit the mask, so this runs before
/// any is started) and one watcher thread waits for them with sigwait. On one, it removes the
/// temporary files of writes in flight and the output folders this run made that are still
/// empty, prints one line and ends the process with 128 + the signal's number, the shell's
/// convention. Every finished output file is whole (writeFileAtomic renames only complete
/// files), so a file that a stopped `roadmap build --out` would have replaced stays as it was.
/// A signal the parent set to be ignored (a background job of a script ignores SIGINT) stays
/// ignored: an ignored signal is discarded, never pending.
/// Under an MPI launcher every rank stops alike and only rank 0 prints the line.
/// SIGPIPE keeps its default action: when the reader of stdout goes away (`| head -c 10`) the
/// process ends quietly. SIGXFSZ is ignored. Reports go to stdout only after the output files are
/// written, so those are whole too.
void stopOnSignals() {
  const bool speaks = voxprm::cli::launchedRanks().rank == 0;
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::signal(SIGPIPE, SIG_DFL);
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which the writer reports
  // in one line and cleans up after, instead of the process dying with its temporary file.
  std::signal(SIGXFSZ, SIG_IGN);
  std::thread([set, speaks] {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    voxprm::removePartialOutputBeforeExit();
    const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    char line[64];
    const int n = std::snprintf(line, sizeof line, "voxprm: stopped by %s\n", name);
    if (speaks) (void)!::write(STDERR_FILENO, line, static_cast<std::size_t>(n));
    ::_exit(128 + sig);
  }).detach();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace voxprm;
  stopOnSignals();
  // Under an MPI launcher the ranks meet the same bad input alike: rank 0 alone says so.
  const bool speaks = cli::launchedRanks().rank == 0;
  CLI::App app{
      "voxprm: voxel-guided PRM motion planning for rigid bodies (SE(3)) among triangle "
      "meshes.\nExit status: 0 success or solved, 1 no solution within the limits, 2 bad input "
      "or usage, 130 / 143 / 129 stopped by SIGINT / SIGTERM / SIGHUP (no partial output)."};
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
    if (speaks) std::cerr << "voxprm: error: " << e.what() << " (see voxprm --help)\n";
    return cli::kExitBadInput;
  }
  cli::setQuiet(quiet_flag);

  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const InputError& e) {
      if (speaks) std::cerr << "voxprm: error: " << e.what() << "\n";
      return cli::kExitBadInput;
    } catch (const std::bad_alloc&) {
      if (speaks) std::cerr << "voxprm: error: out of memory\n";
      return cli::kExitBadInput;
    } catch (const std::exception& e) {
      if (speaks) std::cerr << "voxprm: internal error: " << e.what() << "\n";
      return 3;
    }
  }
  return cli::kExitBadInput;
}
