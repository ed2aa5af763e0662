#pragma once
// A stream of depth frames for the live runner (docs/design.md §8 "Live"): a frame folder replayed at a
// frame rate, raw frames on a pipe, an OpenNI2 device or recording. The runner calls next() from
// its source thread only; next() blocks until the next frame is due or has arrived.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"

namespace handforge::estimator {

using LiveClock = std::chrono::steady_clock;

struct SourceFrame {
  cv::Mat1f depth_m;              // H x W, m, 0 = missing
  uint64_t index = 0;             // 0-based position in the stream
  LiveClock::time_point captured; // when the frame became available (latency is measured from here)
  std::string name;               // file name or stream position, for overlays and logs
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Next frame, or false at the end of the stream. Returns false soon (within ~0.1 s) once `stop`
  // is set, so Ctrl-C ends a run promptly. Throws Error on a bad frame (wrong size, bad file).
  virtual bool next(SourceFrame& frame, const std::atomic<bool>& stop) = 0;
  // Intrinsics of every frame of the stream.
  virtual render::CameraIntrinsics camera() const = 0;
  // e.g. "dir:out/test (200 frames at 30 fps)"
  virtual std::string describe() const = 0;
  // Stream problems that did not stop the run (e.g. a truncated last frame), empty if none.
  virtual std::string warning() const { return {}; }
};

}  // namespace handforge::estimator
