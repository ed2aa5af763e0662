#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace handforge {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buffer[32];
  if (t < 60) std::snprintf(buffer, sizeof buffer, "%ld s", t);
  else if (t < 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld", t / 60, t % 60);
  else std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buffer;
}

Progress::Progress(std::string label, uint64_t total, uint64_t done, bool enabled)
    : label_(std::move(label)), total_(total), start_done_(done), done_(done), enabled_(enabled),
      tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {
  if (enabled_) thread_ = std::thread([this] { loop(); });
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (enabled_) print(true);
}

void Progress::loop() {
  const auto period = tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(10000);
  std::unique_lock lock(mutex_);
  while (!cv_.wait_for(lock, period, [this] { return stop_; })) print(false);
}

void Progress::print(bool final) {
  const uint64_t done = done_.load(std::memory_order_relaxed);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : NAN;
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar += std::string(kWidth - filled, '.');
    std::fprintf(stderr, "\r%s [%s] %5.1f%% %llu/%llu  %.1f/s  ETA %s   %s", label_.c_str(), bar.c_str(),
                 100.0 * fraction, static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total_), rate, format_duration(eta).c_str(),
                 final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %llu/%llu (%.1f%%), %.1f/s, %s %s\n", label_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                 100.0 * fraction, rate, final ? "elapsed" : "ETA",
                 format_duration(final ? elapsed : eta).c_str());
  }
  std::fflush(stderr);
}

}  // namespace handforge
