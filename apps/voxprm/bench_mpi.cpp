// How `voxprm bench` under `mpirun -n N` shares one sweep among N ranks, and why its output is
// one process's.
//
// Method. Every rank parses the same command line and plans the same run list: for each problem,
// for each run, for each configuration (cmd_bench.cpp's order). Rank 0 alone creates the output
// folder and, with --resume, reads runs.csv; it broadcasts which planned runs are still to do (or
// that the set-up failed: every rank then ends with status 2, rank 0 alone printing the line).
// The runs to do are dealt by position: the k-th (problem, run) pair's configuration j goes to
// rank (k + j) mod N. Each rank runs its share in planned order, so every rank still interleaves
// the configurations run by run, and over any N consecutive runs each configuration visits each
// rank once (a plain "k-th run to rank k mod N" would give rank 0 every configuration of even
// index when N divides their number). A rank other than 0 sends each finished run, whole and at
// full precision, to rank 0; a thread of rank 0 receives them while its main thread runs rank 0's
// share, and each finished run, its own or received, is appended to runs.csv at once, so a job
// that dies loses only the runs in flight. Rank 0 is the only writer: runs.csv, the paths,
// summary.md, the plot and the OMPL logs are written by the same code as one process's, into a
// folder the other ranks need not see (another host's disk).
//
// Why the rows are one process's. A voxprm run depends only on its problem, configuration,
// seed (--seed + run) and time limit, never on what ran before it in the process, so which rank
// runs it changes nothing but its timing, memory and start columns. OMPL's generator is seeded
// once per process (cmd_bench.cpp's help), so OMPL's rows differ from one process's, as after a
// --resume. runs.csv gets its rows in the order they finish; at the end rank 0 rewrites it (whole,
// through a temporary file) with the rows kept by --resume first, as they were, then this
// bench's in planned order: the file one process would have written. --resume reads it as it
// reads one process's, whatever N was.
//
// Stopping. Every rank handles SIGINT / SIGTERM / SIGHUP as one process does (main.cpp): only
// rank 0 writes files, each append is whole and a file is renamed into place only when complete,
// so a stopped job leaves whole files (runs.csv holding every run rank 0 took). A failure on any
// rank mid-sweep is printed once by rank 0, which then ends the job (MPI_Abort).
//
// Waiting. Open MPI's blocking calls spin a core; ranks share cores with planning runs, so every
// wait here polls (MPI_Test / MPI_Iprobe) with a 1 ms sleep. The receiver is rank 0's only thread
// making MPI calls while its main thread plans, so MPI_THREAD_SERIALIZED is enough.
#include "bench_mpi.h"

#include <unistd.h>

#include <chrono>
#include <climits>
#include <new>
#include <stdexcept>

#include "launch_env.h"
#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#ifdef VOXPRM_HAVE_MPI
#include <mpi.h>
#endif

namespace voxprm::cli {
namespace {

[[maybe_unused]] constexpr int kTagRun = 1;
[[maybe_unused]] constexpr int kTagFailed = 2;

/// Ends this process (and, through MPI_Abort, the job) after a failure: the partial outputs go
/// as a signal's do, then one line, then the status. A second caller waits for the end.
[[noreturn]] void endJob([[maybe_unused]] bool mpi, int status, const std::string& line) {
  static std::atomic_flag ending = ATOMIC_FLAG_INIT;
  if (ending.test_and_set())
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  removePartialOutputBeforeExit();
  const std::string text = line + "\n";
  (void)!::write(STDERR_FILENO, text.data(), text.size());
#ifdef VOXPRM_HAVE_MPI
  if (mpi) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  ::_exit(status);
}

#ifdef VOXPRM_HAVE_MPI
void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

void waitLazily(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done != 0) return;
    nap();
  }
}

int messageSize(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("bench: a message of " + std::to_string(bytes) +
                            " bytes is over MPI's count limit");
  return static_cast<int>(bytes);
}
#endif

}  // namespace

bool builtWithMpi() {
#ifdef VOXPRM_HAVE_MPI
  return true;
#else
  return false;
#endif
}

BenchRanks::BenchRanks() {
  const LaunchedRanks env = launchedRanks();
#ifdef VOXPRM_HAVE_MPI
  if (!env.launched) return;  // alone: exactly as a build without MPI
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_SERIALIZED && size_ > 1)
    throw InputError(
        "bench: this MPI library gives no MPI_THREAD_SERIALIZED, which rank 0's receiver "
        "needs; run bench without mpirun");
#else
  if (env.size > 1)
    throw InputError("bench: " + std::string(env.size_variable) + "=" + std::to_string(env.size) +
                     ": this voxprm was built without MPI (VOXPRM_MPI=OFF), so each rank would "
                     "run the whole sweep; rebuild with libopenmpi-dev, or run without mpirun");
#endif
}

BenchRanks::~BenchRanks() {
  stop_ = true;
  if (receiver_.joinable()) receiver_.join();
#ifdef VOXPRM_HAVE_MPI
  if (mpi_) MPI_Finalize();
#endif
}

std::string BenchRanks::broadcast(const std::string& text) {
  if (size_ == 1) return text;
#ifdef VOXPRM_HAVE_MPI
  std::uint64_t n = text.size();
  MPI_Request request;
  MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request);
  waitLazily(request);
  std::string out = root() ? text : std::string(n, '\0');
  MPI_Ibcast(out.data(), messageSize(n), MPI_CHAR, 0, MPI_COMM_WORLD, &request);
  waitLazily(request);
  return out;
#else
  return text;
#endif
}

void BenchRanks::sendToRoot([[maybe_unused]] const std::string& bytes) {
#ifdef VOXPRM_HAVE_MPI
  MPI_Request request;
  MPI_Isend(bytes.data(), messageSize(bytes.size()), MPI_BYTE, 0, kTagRun, MPI_COMM_WORLD,
            &request);
  waitLazily(request);
#endif
}

void BenchRanks::failToRoot(int status, const std::string& line) {
#ifdef VOXPRM_HAVE_MPI
  if (mpi_ && !root()) {
    const std::string bytes = std::string(1, static_cast<char>(status)) + line;
    MPI_Request request;
    MPI_Isend(bytes.data(), messageSize(bytes.size()), MPI_BYTE, 0, kTagFailed, MPI_COMM_WORLD,
              &request);
    waitLazily(request);
    // Rank 0 prints the line and ends the job, this rank with it.
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
#endif
  endJob(mpi_, status, line);
}

void BenchRanks::startReceiving(std::size_t count, std::function<void(std::string)> take) {
  if (size_ == 1 || count == 0) return;
  receiver_ = std::thread([this, count, take = std::move(take)] { receive(count, take); });
}

void BenchRanks::finishReceiving() {
  if (receiver_.joinable()) receiver_.join();
}

void BenchRanks::abortAll(int status, const std::string& line) {
  stop_ = true;
  if (receiver_.joinable() && receiver_.get_id() != std::this_thread::get_id()) receiver_.join();
  endJob(mpi_, status, line);
}

void BenchRanks::receive([[maybe_unused]] std::size_t count,
                         [[maybe_unused]] const std::function<void(std::string)>& take) {
#ifdef VOXPRM_HAVE_MPI
  for (std::size_t got = 0; got < count && !stop_;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag == 0) {
      nap();
      continue;
    }
    int n = 0;
    MPI_Get_count(&status, MPI_BYTE, &n);
    std::string bytes(static_cast<std::size_t>(n), '\0');
    MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (status.MPI_TAG == kTagFailed) {
      const int code = bytes.empty() ? 3 : static_cast<unsigned char>(bytes[0]);
      endJob(mpi_, code, bytes.empty() ? "voxprm: internal error: a rank failed" : bytes.substr(1));
    }
    try {
      take(std::move(bytes));
    } catch (...) {
      const auto [code, line] = errorLine(std::current_exception());
      endJob(mpi_, code, line);
    }
    ++got;
  }
#endif
}

std::pair<int, std::string> errorLine(std::exception_ptr e, const std::string& where) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    return {2, "voxprm: error: " + where + x.what()};
  } catch (const std::bad_alloc&) {
    return {2, "voxprm: error: " + where + "out of memory"};
  } catch (const std::exception& x) {
    return {3, "voxprm: internal error: " + where + x.what()};
  } catch (...) {
    return {3, "voxprm: internal error: " + where + "unknown exception"};
  }
}

}  // namespace voxprm::cli
