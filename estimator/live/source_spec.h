#pragma once
// The `--source` strings of `handforge run`, opened as frame sources:
//   dir:PATH[:FPS]   a native dataset or a folder of 16-bit depth PNGs replayed at FPS (default 30)
//   pipe:PATH        raw uint16 little-endian W x H frames from a FIFO or file (size from the camera)
//   oni:FILE         an OpenNI2 recording (builds with OpenNI2 only)
//   openni2[:URI]    the first (or the named) OpenNI2 device (builds with OpenNI2 only)
#include <memory>
#include <optional>
#include <string>

#include "estimator/live/frame_source.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

struct SourceOptions {
  std::optional<render::CameraIntrinsics> camera;  // required for pipe: and PNG folders
  std::optional<DepthSource> depth;                // dataset replay: nullopt = noisy when present
};

// Throws Error naming the spec when it is malformed, names no usable source, or needs a camera.
std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, const SourceOptions& options);

}  // namespace handforge::estimator
