#pragma once
// A progress bar on stderr with rate and ETA, drawn only when stderr is a terminal and not
// silenced. Thread-safe: add() may be called from worker threads.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "voxprm/core/timer.h"

namespace voxprm {

class Progress {
 public:
  /// @param label   what is progressing ("distance field")
  /// @param total   units of work (0 = unknown: a counter without ETA)
  /// @param enabled draw at all (false for --quiet); also off when stderr is no terminal
  Progress(std::string label, std::uint64_t total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void add(std::uint64_t units = 1);
  void finish();
  /// Whether progress bars may be drawn at all in this process (stderr is a tty).
  static bool terminal();

 private:
  void draw(bool final);
  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<double> next_draw_{0.0};
  std::mutex draw_mutex_;
  Stopwatch watch_;
  bool finished_{false};
};

}  // namespace voxprm
