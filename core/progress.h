#pragma once
// Progress of a long run (docs/design.md §3 "Progress"): a bar with rate and ETA redrawn in place when
// stderr is a terminal, plain lines every 10 s otherwise (logs, CI). Workers call add() from any
// thread; a reporter thread prints, so workers never block on the terminal.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace handforge {

class Progress {
 public:
  // total: work units of the run; done: units already complete before this run (resume); label
  // prefixes every line. enabled = false prints nothing.
  Progress(std::string label, uint64_t total, uint64_t done, bool enabled);
  ~Progress();  // calls finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void add(uint64_t n = 1) { done_.fetch_add(n, std::memory_order_relaxed); }
  // Stops the reporter and prints the final state once.
  void finish();

 private:
  void loop();
  void print(bool final);

  std::string label_;
  uint64_t total_, start_done_;
  std::atomic<uint64_t> done_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false, finished_ = false;
  std::thread thread_;
};

// "1:02:03" / "2:03" / "5 s".
std::string format_duration(double seconds);

}  // namespace handforge
