#pragma once
// Streams the labelled frames of a native dataset (generator/dataset/dataset_reader.h) into the
// trainers: clean or noisy depth (files.depth / files.depth_noisy), the part-label map and the 21
// joints. Frames are decoded in parallel; the callback gets each frame with its 0-based position
// so that trainers fill per-frame slots and assemble them in frame order (deterministic at any
// thread count). Training needs labels and joints: a frame without them (an imported real capture
// that was never annotated) is refused with one line naming the frame.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "generator/dataset/dataset_frame.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

enum class DepthSource { kClean, kNoisy };
// "clean" / "noisy"; throws Error naming the value otherwise.
DepthSource parse_depth_source(const std::string& name);
const char* depth_source_name(DepthSource source);

struct TrainingFrameOptions {
  DepthSource depth = DepthSource::kClean;
  size_t skip_frames = 0;  // frames of frames.jsonl skipped first
  size_t max_frames = 0;   // then at most N frames; 0 = all the rest
  bool progress = false;   // progress bar while decoding
  void validate() const {}
};

struct LoadedFrame {
  const generator::DatasetFrame* record = nullptr;
  cv::Mat1f depth_m;   // H x W, m, 0 = missing (unsegmented: hand, forearm, background as rendered)
  cv::Mat1b labels;    // H x W, part labels 0..18 (docs/formats.md)
  // The 21 joints, m, camera frame (TrainingFrames only admits frames that have them).
  const std::array<Eigen::Vector3d, render::kJointCount>& joints_xyz() const { return record->joints->xyz_m; }
};

// A dataset's frames selected for training: the records are read (and checked) up front, the
// images decoded on demand by for_each().
class TrainingFrames {
 public:
  // Throws Error naming the frame when a label map is missing, or the noisy depth is requested but
  // the dataset has none.
  TrainingFrames(std::string dir, const TrainingFrameOptions& options);

  size_t size() const { return records_.size(); }
  const std::string& dir() const { return dir_; }
  const render::CameraIntrinsics& camera() const { return camera_; }
  const std::vector<generator::DatasetFrame>& records() const { return records_; }
  DepthSource depth_source() const { return options_.depth; }

  // Calls fn(position, frame) for every frame, in parallel (in the caller's TBB arena).
  void for_each(const std::function<void(size_t, const LoadedFrame&)>& fn) const;

 private:
  std::string dir_;
  TrainingFrameOptions options_;
  render::CameraIntrinsics camera_;
  std::vector<generator::DatasetFrame> records_;
};

}  // namespace handforge::estimator
