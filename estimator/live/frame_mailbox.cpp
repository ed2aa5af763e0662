#include "estimator/live/frame_mailbox.h"

namespace handforge::estimator {

bool FrameMailbox::put(SourceFrame frame) {
  bool replaced;
  {
    std::lock_guard lock(mutex_);
    replaced = slot_.has_value();
    if (replaced) ++dropped_;
    slot_ = std::move(frame);
  }
  ready_.notify_one();
  return replaced;
}

std::optional<SourceFrame> FrameMailbox::take() {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [&] { return slot_.has_value() || closed_; });
  std::optional<SourceFrame> out = std::move(slot_);
  slot_.reset();
  return out;
}

std::optional<SourceFrame> FrameMailbox::take_for(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return slot_.has_value() || closed_; });
  std::optional<SourceFrame> out = std::move(slot_);
  slot_.reset();
  return out;
}

bool FrameMailbox::finished() const {
  std::lock_guard lock(mutex_);
  return closed_ && !slot_.has_value();
}

void FrameMailbox::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

uint64_t FrameMailbox::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace handforge::estimator
