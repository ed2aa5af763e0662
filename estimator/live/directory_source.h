#pragma once
// `dir:PATH[:FPS]`: replays a folder at a frame rate, as a camera would deliver it. PATH is either
// a native handforge dataset (dataset.json present: frames in frames.jsonl order, its own camera,
// clean or noisy depth, noisy by default when present) or a folder of 16-bit depth PNGs in millimetres (every *.png, in name
// order, with the camera given by the caller). Frame i is due at start + i / fps; a frame is read
// ahead of its time and released when due, so the timing does not include the file decoding.
#include <memory>
#include <string>
#include <vector>

#include <optional>

#include "estimator/eval/dataset_depth.h"
#include "estimator/live/frame_source.h"
#include "generator/dataset/dataset_reader.h"

namespace handforge::estimator {

class DirectorySource : public FrameSource {
 public:
  // fps > 0 (frames per second). camera: used for a PNG folder (a dataset has its own); every
  // image must have its size. Throws Error when PATH holds neither a dataset nor any PNG.
  DirectorySource(std::string path, double fps, const render::CameraIntrinsics& camera,
                  std::optional<DepthSource> depth = std::nullopt);

  bool next(SourceFrame& frame, const std::atomic<bool>& stop) override;
  render::CameraIntrinsics camera() const override { return camera_; }
  std::string describe() const override;
  uint64_t frame_count() const { return count_; }

 private:
  std::string path_;
  double fps_;
  render::CameraIntrinsics camera_;
  std::unique_ptr<generator::DatasetReader> dataset_;  // null for a PNG folder
  DepthSource depth_ = DepthSource::kClean;             // resolved, datasets only
  std::vector<std::string> files_;                      // PNG folder, sorted
  uint64_t count_ = 0, next_ = 0;
  LiveClock::time_point start_;
};

}  // namespace handforge::estimator
