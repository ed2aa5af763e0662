#pragma once
// `pipe:PATH`: raw depth frames written by another process into a FIFO (mkfifo) or a file: each
// frame is W x H unsigned 16-bit little-endian millimetres, row-major, no header, 0 = missing;
// W x H come from the camera (--camera). Frames are taken as they arrive (the producer sets the
// pace). The stream ends when the writer closes the pipe (or at the end of a file); a partial last
// frame is discarded and reported by warning(). A FIFO without a writer yet is waited for.
#include <cstdint>
#include <string>
#include <vector>

#include "estimator/live/frame_source.h"

namespace handforge::estimator {

class PipeSource : public FrameSource {
 public:
  // Opens PATH without blocking; throws Error when it does not exist or cannot be opened.
  PipeSource(std::string path, const render::CameraIntrinsics& camera);
  ~PipeSource() override;
  PipeSource(const PipeSource&) = delete;
  PipeSource& operator=(const PipeSource&) = delete;

  bool next(SourceFrame& frame, const std::atomic<bool>& stop) override;
  render::CameraIntrinsics camera() const override { return camera_; }
  std::string describe() const override;
  std::string warning() const override { return warning_; }

 private:
  std::string path_;
  render::CameraIntrinsics camera_;
  int fd_ = -1;
  bool fifo_ = false;
  bool any_data_ = false;  // a FIFO reads as "end" until its first writer connects
  uint64_t next_ = 0;
  std::vector<uint8_t> buffer_;
  std::string warning_;
};

}  // namespace handforge::estimator
