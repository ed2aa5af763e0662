#include "estimator/live/pipe_source.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "core/error.h"

namespace handforge::estimator {

PipeSource::PipeSource(std::string path, const render::CameraIntrinsics& camera)
    : path_(std::move(path)), camera_(camera) {
  camera_.validate();
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) throw Error("pipe:" + path_ + ": no such file or FIFO");
  fifo_ = S_ISFIFO(st.st_mode);
  // Non-blocking open: opening a FIFO for reading would otherwise wait for a writer, unstoppable.
  fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw Error("pipe:" + path_ + ": cannot open (" + std::strerror(errno) + ")");
  buffer_.resize(static_cast<size_t>(camera_.width) * camera_.height * 2);
}

PipeSource::~PipeSource() {
  if (fd_ >= 0) ::close(fd_);
}

bool PipeSource::next(SourceFrame& frame, const std::atomic<bool>& stop) {
  size_t have = 0;
  while (have < buffer_.size()) {
    if (stop.load()) return false;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);  // wake every 0.1 s to look at `stop`
    if (ready < 0 && errno != EINTR) throw Error("pipe:" + path_ + ": poll failed (" + std::strerror(errno) + ")");
    if (ready <= 0) continue;
    const ssize_t n = ::read(fd_, buffer_.data() + have, buffer_.size() - have);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw Error("pipe:" + path_ + ": read failed (" + std::strerror(errno) + ")");
    }
    if (n == 0) {
      // No writer: before any data a FIFO's writer may simply not have connected yet.
      if (fifo_ && !any_data_ && have == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (have > 0)
        warning_ = "pipe:" + path_ + ": stream ended inside frame " + std::to_string(next_) + " (" +
                   std::to_string(have) + " of " + std::to_string(buffer_.size()) + " bytes); frame discarded";
      return false;
    }
    any_data_ = true;
    have += static_cast<size_t>(n);
  }
  frame.depth_m.create(camera_.height, camera_.width);
  const uint8_t* b = buffer_.data();
  for (int v = 0; v < camera_.height; ++v) {
    float* row = frame.depth_m[v];
    for (int u = 0; u < camera_.width; ++u, b += 2)
      row[u] = static_cast<float>(static_cast<uint16_t>(b[0] | (b[1] << 8)) * 0.001);  // little endian mm -> m
  }
  frame.captured = LiveClock::now();
  frame.index = next_++;
  frame.name = "frame " + std::to_string(frame.index);
  return true;
}

std::string PipeSource::describe() const {
  return "pipe:" + path_ + " (" + (fifo_ ? "FIFO" : "file") + ", " + std::to_string(camera_.width) + "x" +
         std::to_string(camera_.height) + " uint16 little-endian mm frames)";
}

}  // namespace handforge::estimator
