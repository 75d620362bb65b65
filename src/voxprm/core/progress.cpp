#include "voxprm/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace voxprm {

bool Progress::terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && terminal()) {}

Progress::~Progress() { finish(); }

void Progress::add(std::uint64_t units) {
  done_.fetch_add(units, std::memory_order_relaxed);
  if (!enabled_) return;
  const double now = watch_.seconds();
  double next = next_draw_.load(std::memory_order_relaxed);
  if (now < next || !next_draw_.compare_exchange_strong(next, now + 0.1)) return;
  draw(false);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  draw(true);
}

void Progress::draw(bool final) {
  std::lock_guard lock(draw_mutex_);
  const double t = watch_.seconds();
  const auto done = done_.load(std::memory_order_relaxed);
  const double rate = t > 0 ? static_cast<double>(done) / t : 0.0;
  char line[256];
  if (total_ > 0) {
    const double frac = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    const int filled = static_cast<int>(frac * kWidth);
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : 0;
    std::snprintf(line, sizeof line, "\r%-18s [%s] %5.1f%%  %.3g/s  ETA %.1fs   ", label_.c_str(),
                  bar, 100.0 * frac, rate, eta);
  } else {
    std::snprintf(line, sizeof line, "\r%-18s %llu  %.3g/s  %.1fs   ", label_.c_str(),
                  static_cast<unsigned long long>(done), rate, t);
  }
  std::fputs(line, stderr);
  if (final) std::fputs("\n", stderr);
  std::fflush(stderr);
}

}  // namespace voxprm
