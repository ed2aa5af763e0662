#pragma once
// The single-slot hand-over between the live runner's source thread and its estimator thread. The
// source puts every frame; a frame still waiting when the next one arrives is replaced (dropped),
// so a slow estimator always works on the newest frame and nothing queues without bound: at most
// one frame waits, one is being estimated and one is being read.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "estimator/live/frame_source.h"

namespace handforge::estimator {

class FrameMailbox {
 public:
  // Puts a frame; returns true when it replaced one that was never taken (that frame is dropped).
  bool put(SourceFrame frame);
  // Waits for a frame; nullopt once close() was called and the slot is empty.
  std::optional<SourceFrame> take();
  // Waits at most `timeout`; nullopt on time-out or when closed and empty (see finished()).
  std::optional<SourceFrame> take_for(std::chrono::milliseconds timeout);
  // close() was called and the slot is empty: no frame will ever come.
  bool finished() const;
  // No more frames will be put: take() drains the slot, then returns nullopt.
  void close();
  uint64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<SourceFrame> slot_;
  bool closed_ = false;
  uint64_t dropped_ = 0;
};

}  // namespace handforge::estimator
