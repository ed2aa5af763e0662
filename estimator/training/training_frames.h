#pragma once
// Streams the labelled frames of a native dataset (generator/dataset/dataset_reader.h) into the
// trainers: clean or noisy depth (files.depth / files.depth_noisy), the part-label map and the 21
// joints. Frames are decoded in parallel; the callback gets each frame with its 0-based position
// so that trainers fill per-frame slots and assemble them in frame order (deterministic at any
// thread count). Training needs labels and joints: a frame without them (an imported real capture
// that was never annotated) is refused with one line naming the frame.
// In-plane augmentation (the thesis' ICVL protocol, §4.1.1: 20K frames and their in-plane
// rotations, 180K in all) follows each frame with K copies of it rotated about the camera's optical axis
// (inplane_rotation.h), each by an angle drawn from (seed, frame, copy) alone.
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

struct InplaneAugmentation {
  double max_deg = 0;   // angles uniform in [-max_deg, max_deg]
  int copies = 0;       // rotated copies per frame, after the frame itself; 0 = off
  uint64_t seed = 0;    // the training seed
  bool on() const { return copies > 0; }
};

struct TrainingFrameOptions {
  DepthSource depth = DepthSource::kClean;
  size_t skip_frames = 0;  // frames of frames.jsonl skipped first
  size_t max_frames = 0;   // then at most N frames; 0 = all the rest
  bool progress = false;   // progress bar while decoding
  InplaneAugmentation augment;
  void validate() const;   // throws Error naming the augmentation option
};

struct LoadedFrame {
  const generator::DatasetFrame* record = nullptr;
  uint64_t copy = 0;   // 0: the frame as recorded; 1..K: its rotated copies
  cv::Mat1f depth_m;   // H x W, m, 0 = missing (unsegmented: hand, forearm, background as rendered)
  cv::Mat1b labels;    // H x W, part labels 0..18 (docs/formats.md)
  // The 21 joints, m, camera frame (TrainingFrames only admits frames that have them), rotated
  // with the image in a copy.
  std::array<Eigen::Vector3d, render::kJointCount> joints;
  const std::array<Eigen::Vector3d, render::kJointCount>& joints_xyz() const { return joints; }
  // Seed of a trainer's per-frame random stream: (run seed, frame index, stream, copy); a copy 0
  // draws exactly what the frame drew before augmentation existed.
  uint64_t seed(uint64_t run_seed, uint64_t stream) const;
};

// A dataset's frames selected for training: the records are read (and checked) up front, the
// images decoded on demand by for_each().
class TrainingFrames {
 public:
  // Throws Error naming the frame when a label map is missing, or the noisy depth is requested but
  // the dataset has none.
  TrainingFrames(std::string dir, const TrainingFrameOptions& options);

  // Frames the trainers see: each record, followed by its rotated copies when augmenting.
  size_t size() const { return records_.size() * (1 + static_cast<size_t>(options_.augment.copies)); }
  const std::string& dir() const { return dir_; }
  const render::CameraIntrinsics& camera() const { return camera_; }
  const std::vector<generator::DatasetFrame>& records() const { return records_; }
  DepthSource depth_source() const { return options_.depth; }

  const InplaneAugmentation& augmentation() const { return options_.augment; }

  // Calls fn(position, frame) for every frame, in parallel (in the caller's TBB arena).
  void for_each(const std::function<void(size_t, const LoadedFrame&)>& fn) const;
  // The same block by block: fn on frames [b, b + block) in parallel, then block_done(b, end) on
  // the calling thread, blocks in frame order — the caller consumes a block's results in order
  // and never holds more than one block of them.
  void for_each_block(size_t block, const std::function<void(size_t, const LoadedFrame&)>& fn,
                      const std::function<void(size_t, size_t)>& block_done) const;
  // Frame `position` decoded (and rotated, for a copy).
  LoadedFrame load(size_t position) const;

 private:
  std::string dir_;
  TrainingFrameOptions options_;
  render::CameraIntrinsics camera_;
  std::vector<generator::DatasetFrame> records_;
};

}  // namespace handforge::estimator
