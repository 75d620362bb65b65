#pragma once
// The ranks of one `voxprm bench` under mpirun (bench_mpi.cpp says how a sweep is shared and
// why its rows are one process's). Without MPI in the build, or without a launcher, one rank.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <utility>

namespace voxprm::cli {

class BenchRanks {
 public:
  /// Joins the launcher's ranks: MPI_Init when an MPI launcher started this process (an MPI
  /// build), one rank otherwise. @throws InputError when a build without MPI was started by a
  /// launcher with more than one rank (each would run the whole sweep into the same files).
  BenchRanks();
  ~BenchRanks();  // MPI_Finalize
  BenchRanks(const BenchRanks&) = delete;
  BenchRanks& operator=(const BenchRanks&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool root() const { return rank_ == 0; }

  /// The rank that runs planned run `run` of configuration `config`, `block` counting the
  /// (problem, run) pairs in planned order: (block + config) mod size.
  [[nodiscard]] int owner(std::size_t block, std::size_t config) const {
    return static_cast<int>((block + config) % static_cast<std::size_t>(size_));
  }

  /// Rank 0's `text`, on every rank (collective; waits without spinning a core).
  std::string broadcast(const std::string& text);

  /// A rank other than 0: hands `bytes` to rank 0's receiver.
  void sendToRoot(const std::string& bytes);

  /// A rank other than 0 that cannot go on: sends `line` (the error line, without its line
  /// break) and the exit status to rank 0, which prints it and ends every rank. Never returns.
  [[noreturn]] void failToRoot(int status, const std::string& line);

  /// Rank 0: receives `count` messages of sendToRoot on a thread of its own, handing each to
  /// `take` (on that thread). A failToRoot, or an exception out of `take`, ends every rank
  /// (abortAll) from that thread.
  void startReceiving(std::size_t count, std::function<void(std::string)> take);

  /// Rank 0: waits until the receiver has taken every message.
  void finishReceiving();

  /// Rank 0 mid-sweep: stops the receiver, removes partial outputs (as a signal does), prints
  /// `line` and ends every rank with `status` (MPI_Abort). Never returns.
  [[noreturn]] void abortAll(int status, const std::string& line);

 private:
  void receive(std::size_t count, const std::function<void(std::string)>& take);
  int rank_{0};
  int size_{1};
  bool mpi_{false};  // MPI_Init was called
  std::thread receiver_;
  std::atomic<bool> stop_{false};
};

/// Whether this voxprm was built with MPI (VOXPRM_MPI).
bool builtWithMpi();

/// The exit status and the one line main.cpp prints for the exception `e` (InputError: 2
/// "voxprm: error: ...", std::bad_alloc: 2 "... out of memory", others: 3 "voxprm: internal
/// error: ..."), `where` in front of the message ("rank 1: ").
std::pair<int, std::string> errorLine(std::exception_ptr e, const std::string& where = "");

}  // namespace voxprm::cli
